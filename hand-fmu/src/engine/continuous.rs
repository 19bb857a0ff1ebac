//! Model exchange: the continuous states x = (q, q̇), their derivatives,
//! the joint stops as state events and the event update.
//!
//! - **States** x = (q₁ … q_n, q̇₁ … q̇_n), the variables `c.q` then `c.qd`
//!   ([`VariableTable::states`](crate::VariableTable::states)), nominal 1.
//! - **Derivatives** ẋ = (q̇, q̈) with q̈ from
//!   [`JointLimitStop::acceleration`](hand_dynamics::JointLimitStop::acceleration)
//!   at τ + τ_ext: the forward dynamics ([`hand_dynamics::forward_dynamics()`],
//!   ABA or CRBA + Cholesky for coupled models, joint damping, friction and
//!   armature included) with the coordinates pushed against a stop held,
//!   the acceleration function the co-simulation RK4 calls at every stage;
//!   τ is the same controller law ([`crate::Controller`]) through the same
//!   code as co-simulation, evaluated at the state itself (no zero-order
//!   hold, no implicit step). The laws are stateless (PD without integral
//!   or rate filter, computed torque): every evaluation starts them afresh,
//!   because an importer evaluates at any time, forwards and back. A law
//!   with internal state (a PID's integral) is not offered by the FMU.
//! - **Event indicators**, one per finite joint stop side: qᵢ − lowerᵢ
//!   (`c.to_lower`) and upperᵢ − qᵢ (`c.to_upper`), in coordinate order,
//!   lower before upper. A coordinate that reaches its stop makes one cross
//!   zero: a state event.
//! - **Event update** (NewDiscreteStates / UpdateDiscreteStates): the
//!   inelastic impact of the stops
//!   ([`JointLimitStop::impact`](hand_dynamics::JointLimitStop::impact)):
//!   q clamped into its limits and the velocities into the stops removed
//!   (restitution 0; the kinetic-energy projection, so the rest of the
//!   finger keeps what the stop does not take); `valuesOfContinuousStatesChanged`
//!   says whether x changed. Between events a coordinate resting on its
//!   stop is held by the derivatives (q̈ᵢ = 0 while the stop pushes), its
//!   indicator 0 until the law pulls it off.

use crate::engine::{Instance, Mode, Quantity};
use crate::error::{invalid, Result};
use crate::settings::Interface;
use hand_check::check_count;

/// What an event update did (FMI `fmi2EventInfo` / the outputs of
/// `fmi3UpdateDiscreteStates`; the other flags are constant: no discrete
/// states to iterate, no termination, nominals unchanged, no time event).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EventUpdate {
    /// The impact changed x (a coordinate was clamped or a velocity into a
    /// stop removed).
    pub values_of_continuous_states_changed: bool,
}

impl Instance {
    /// Number of continuous states, 2 nq.
    pub fn number_of_continuous_states(&self) -> usize {
        2 * self.model.nq()
    }

    /// Number of event indicators: the finite joint stop sides.
    pub fn number_of_event_indicators(&self) -> usize {
        self.table.event_indicators().count()
    }

    /// Errors unless this is a model-exchange instance in one of `allowed`.
    fn require_model_exchange(&self, function: &'static str, allowed: &[Mode]) -> Result<()> {
        if self.interface != Interface::ModelExchange {
            return Err(invalid(
                function,
                "a model-exchange function called on a co-simulation instance",
            )
            .into());
        }
        self.require(function, allowed)
    }

    /// FMI SetTime (EventMode, ContinuousTimeMode): t finite.
    pub fn set_time(&mut self, time: f64) -> Result<()> {
        let result = self
            .require_model_exchange("SetTime", &[Mode::EventMode, Mode::ContinuousTimeMode])
            .and_then(|_| {
                if !time.is_finite() {
                    return Err(invalid("time", format!("{time} is not finite")).into());
                }
                self.state.time = time;
                self.outputs_current = false;
                Ok(())
            });
        self.guard(result)
    }

    /// FMI SetContinuousStates (ContinuousTimeMode, EventMode): x = (q, q̇)
    /// of length 2 nq, every value finite (nothing is set otherwise).
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<()> {
        let result = self
            .require_model_exchange(
                "SetContinuousStates",
                &[Mode::ContinuousTimeMode, Mode::EventMode],
            )
            .and_then(|_| {
                let n = self.model.nq();
                check_count("nx", "continuous states", 2 * n, x.len())?;
                if let Some(k) = x.iter().position(|v| !v.is_finite()) {
                    let name = &self.table.states().nth(k).map_or("", |v| v.name.as_str());
                    return Err(invalid(
                        format!("continuous state {k} ({name})"),
                        format!("{} is not finite", x[k]),
                    )
                    .into());
                }
                self.state.q.copy_from_slice(&x[..n]);
                self.state.qd.copy_from_slice(&x[n..]);
                self.outputs_current = false;
                Ok(())
            });
        self.guard(result)
    }

    /// The modes in which the model-exchange getters are allowed.
    const GETTER_MODES: [Mode; 4] = [
        Mode::InitializationMode,
        Mode::EventMode,
        Mode::ContinuousTimeMode,
        Mode::Terminated,
    ];

    /// FMI GetContinuousStates: x = (q, q̇) into `out` (length 2 nq).
    pub fn continuous_states(&mut self, out: &mut [f64]) -> Result<()> {
        let result = self
            .require_model_exchange("GetContinuousStates", &Self::GETTER_MODES)
            .and_then(|_| {
                let n = self.model.nq();
                check_count("nx", "continuous states", 2 * n, out.len())?;
                out[..n].copy_from_slice(&self.state.q);
                out[n..].copy_from_slice(&self.state.qd);
                Ok(())
            });
        self.guard(result)
    }

    /// FMI GetNominalsOfContinuousStates: 1 for every state (rad, rad/s).
    pub fn nominals_of_continuous_states(&mut self, out: &mut [f64]) -> Result<()> {
        let result = self
            .require_model_exchange("GetNominalsOfContinuousStates", &Self::GETTER_MODES)
            .and_then(|_| {
                check_count("nx", "continuous states", 2 * self.model.nq(), out.len())?;
                out.fill(1.0);
                Ok(())
            });
        self.guard(result)
    }

    /// FMI GetDerivatives / GetContinuousStateDerivatives: ẋ = (q̇, q̈) at
    /// the current time, state and inputs (see the module). Allocates
    /// nothing.
    pub fn derivatives(&mut self, out: &mut [f64]) -> Result<()> {
        let result = self
            .require_model_exchange("GetDerivatives", &Self::GETTER_MODES)
            .and_then(|_| {
                let n = self.model.nq();
                check_count("nx", "state derivatives", 2 * n, out.len())?;
                self.compute_derivatives()?;
                out[..n].copy_from_slice(&self.state.qd);
                out[n..].copy_from_slice(&self.qdd);
                Ok(())
            });
        self.guard(result)
    }

    /// τ, τ_ext (the controller law at the current state) and q̈ with the
    /// joint stops into `self.qdd`.
    pub(crate) fn compute_derivatives(&mut self) -> Result<()> {
        if self.interface == Interface::ModelExchange {
            // Stateless laws: only their clock is reset (time may go back).
            self.actuation.reset();
        }
        self.compute_torque(self.state.step)?;
        self.stops.acceleration(
            &self.model,
            &mut self.data,
            &self.state.q,
            &self.state.qd,
            &self.total,
            &mut self.qdd,
        )?;
        if let Some(i) = self.qdd.iter().position(|a| !a.is_finite()) {
            return Err(invalid(
                &self.model.coordinates()[i].name,
                "the acceleration is not finite",
            )
            .into());
        }
        Ok(())
    }

    /// FMI GetEventIndicators: qᵢ − lowerᵢ and upperᵢ − qᵢ of every finite
    /// stop side, in the table's order (length
    /// [`Instance::number_of_event_indicators`]).
    pub fn event_indicators(&mut self, out: &mut [f64]) -> Result<()> {
        let result = self
            .require_model_exchange("GetEventIndicators", &Self::GETTER_MODES)
            .and_then(|_| {
                let expected = self.number_of_event_indicators();
                check_count("ni", "event indicators", expected, out.len())?;
                let table = &self.table;
                for (value, v) in out.iter_mut().zip(table.event_indicators()) {
                    if let Quantity::StopDistance { coordinate, upper } = v.quantity {
                        let limits = &self.model.coordinates()[coordinate].limits;
                        let q = self.state.q[coordinate];
                        *value = if upper {
                            limits.upper - q
                        } else {
                            q - limits.lower
                        };
                    }
                }
                Ok(())
            });
        self.guard(result)
    }

    /// FMI EnterEventMode (ContinuousTimeMode).
    pub fn enter_event_mode(&mut self) -> Result<()> {
        let result = self.require_model_exchange("EnterEventMode", &[Mode::ContinuousTimeMode]);
        let result = self.guard(result);
        if result.is_ok() {
            self.state.mode = Mode::EventMode;
        }
        result
    }

    /// FMI EnterContinuousTimeMode (EventMode).
    pub fn enter_continuous_time_mode(&mut self) -> Result<()> {
        let result = self.require_model_exchange("EnterContinuousTimeMode", &[Mode::EventMode]);
        let result = self.guard(result);
        if result.is_ok() {
            self.state.mode = Mode::ContinuousTimeMode;
        }
        result
    }

    /// FMI CompletedIntegratorStep (ContinuousTimeMode): never asks for an
    /// event (the stops are state events) nor for termination.
    pub fn completed_integrator_step(&mut self) -> Result<()> {
        let result =
            self.require_model_exchange("CompletedIntegratorStep", &[Mode::ContinuousTimeMode]);
        self.guard(result)
    }

    /// FMI NewDiscreteStates / UpdateDiscreteStates (EventMode): the impact
    /// of the joint stops (see the module). Allocates nothing.
    pub fn update_discrete_states(&mut self) -> Result<EventUpdate> {
        let result = self
            .require_model_exchange("UpdateDiscreteStates", &[Mode::EventMode])
            .and_then(|_| {
                let n = self.model.nq();
                let before = &mut self.directional.x_before;
                before[..n].copy_from_slice(&self.state.q);
                before[n..].copy_from_slice(&self.state.qd);
                self.stops.impact(
                    &self.model,
                    &mut self.data,
                    &mut self.state.q,
                    &mut self.state.qd,
                )?;
                let before = &self.directional.x_before;
                let changed = before[..n] != self.state.q[..] || before[n..] != self.state.qd[..];
                self.outputs_current = false;
                Ok(EventUpdate {
                    values_of_continuous_states_changed: changed,
                })
            });
        self.guard(result)
    }
}
