//! Directional derivatives of the state derivatives (FMI
//! GetDirectionalDerivative) for model exchange.
//!
//! With ẋ = (q̇, q̈), q̈ = FD(q, q̇, τ_c(q, q̇, u) + τ_ext(q, u)) and the
//! seed (δq, δq̇, δu) on the knowns (states `c.q`, `c.qd` and inputs):
//!
//! δ(der q) = δq̇,
//! δ(der q̇) = ∂q̈/∂q δq + ∂q̈/∂q̇ δq̇ + M⁻¹ δτ,
//!
//! the three matrices analytic, from [`hand_dynamics::forward_dynamics_derivatives`]
//! at the current state and torque (∂q̈/∂τ = M⁻¹), and δτ the controller's
//! (and the external forces') change along the seed:
//! - no controller, or PD, with every fingertip force set-point and
//!   external force 0 and no seed on them: closed form, δτ = δτ_in (no
//!   controller) or δτᵢ = k_p,ᵢ (δq_ref,ᵢ − δqᵢ) − k_d,ᵢ δq̇ᵢ (PD);
//! - otherwise (computed torque, or a force term J(q)ᵀ F): the central
//!   difference of the law along the seed,
//!   δτ ≈ (τ(k + h s) − τ(k − h s)) / 2h with k the knowns, s the seed and
//!   h = 10⁻⁶ (1 + ‖k‖∞) / ‖s‖∞; the law is smooth in the knowns, so the
//!   error is O(h²) relative plus rounding ≈ 10⁻¹⁰ relative.
//!
//! While a joint stop holds a coordinate (q̈ᵢ = 0 in GetDerivatives), the
//! three matrices are those of the held dynamics
//! ([`hand_dynamics::JointLimitStop::acceleration_derivatives`]): its row
//! of δ(der q̇) is 0 and the free coordinates move with M_FF⁻¹; where a
//! seed would take a held coordinate off its stop they are the derivative
//! on the side that keeps it (the release itself is an event).

use crate::engine::{FmuState, Instance, Mode, Quantity};
use crate::error::{invalid, FmuError, Result};
use crate::settings::Controller;

/// Relative step of the controller's central difference.
const CONTROLLER_DIFFERENCE_STEP: f64 = 1e-6;

/// The buffers of [`Instance::directional_derivative`] and of the event
/// update, sized once from the instance's state.
#[derive(Debug, Clone)]
pub(crate) struct DirectionalBuffers {
    /// The seed laid out as a state: δq, δq̇ and the inputs' seeds.
    seed: FmuState,
    /// The state before a perturbation of the controller's difference.
    saved: FmuState,
    /// δτ.
    dtau: Vec<f64>,
    /// δq̈.
    dqdd: Vec<f64>,
    /// x before an event update.
    pub(crate) x_before: Vec<f64>,
}

impl DirectionalBuffers {
    pub(crate) fn new(state: &FmuState) -> Self {
        let n = state.q.len();
        Self {
            seed: state.clone(),
            saved: state.clone(),
            dtau: vec![0.0; n],
            dqdd: vec![0.0; n],
            x_before: vec![0.0; 2 * n],
        }
    }
}

/// The entries of `state` the seed of a known of `quantity` moves, `None`
/// for a quantity that is not a known (a state or an input).
fn known_slot(state: &mut FmuState, quantity: Quantity) -> Option<&mut f64> {
    Some(match quantity {
        Quantity::Position(i) => &mut state.q[i],
        Quantity::Velocity(i) => &mut state.qd[i],
        Quantity::Torque(i) | Quantity::Setpoint(i) => &mut state.inputs[i],
        Quantity::SetpointVelocity(i) => &mut state.qd_ref[i],
        Quantity::SetpointAcceleration(i) => &mut state.qdd_ref[i],
        Quantity::ExternalForce { finger, axis } => &mut state.f_ext[3 * finger + axis],
        Quantity::ForceSetpoint { finger, axis } => &mut state.f_ref[3 * finger + axis],
        _ => return None,
    })
}

/// Every seeded vector of a state, paired with the instance's: (seed, value).
fn seeded_vectors<'a>(
    seed: &'a FmuState,
    state: &'a mut FmuState,
) -> [(&'a [f64], &'a mut Vec<f64>); 7] {
    [
        (&seed.q, &mut state.q),
        (&seed.qd, &mut state.qd),
        (&seed.inputs, &mut state.inputs),
        (&seed.qd_ref, &mut state.qd_ref),
        (&seed.qdd_ref, &mut state.qdd_ref),
        (&seed.f_ext, &mut state.f_ext),
        (&seed.f_ref, &mut state.f_ref),
    ]
}

fn zero(v: &[f64]) -> bool {
    v.iter().all(|x| *x == 0.0)
}

impl Instance {
    /// FMI GetDirectionalDerivative (EventMode, ContinuousTimeMode, model
    /// exchange): `out[k] = Σ_j ∂ unknowns[k] / ∂ knowns[j] · seed[j]` (see
    /// the module) for unknowns among the state derivatives `der(c.q)`,
    /// `der(c.qd)` and knowns among the states `c.q`, `c.qd` and the inputs.
    /// Errors name a value reference that is neither, or mismatched
    /// lengths; a known named twice adds its seeds. Allocates nothing.
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        let result = self.directional_checked(unknowns, knowns, seed, out);
        self.guard(result)
    }

    fn directional_checked(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        if self.interface != crate::Interface::ModelExchange {
            return Err(invalid(
                "GetDirectionalDerivative",
                "provided by model exchange only (this instance is co-simulation)",
            )
            .into());
        }
        self.require(
            "GetDirectionalDerivative",
            &[Mode::EventMode, Mode::ContinuousTimeMode],
        )?;
        if knowns.len() != seed.len() {
            return Err(invalid(
                "seed",
                format!("{} values for {} knowns", seed.len(), knowns.len()),
            )
            .into());
        }
        if unknowns.len() != out.len() {
            return Err(invalid(
                "sensitivity",
                format!("{} values for {} unknowns", out.len(), unknowns.len()),
            )
            .into());
        }
        for &vr in unknowns {
            let v = self
                .table
                .get(vr)
                .ok_or(FmuError::UnknownValueReference(vr))?;
            if !matches!(
                v.quantity,
                Quantity::PositionDerivative(_) | Quantity::VelocityDerivative(_)
            ) {
                return Err(invalid(
                    format!("unknown {vr} ({})", v.name),
                    "not a state derivative der(c.q) or der(c.qd)",
                )
                .into());
            }
        }
        // The seed laid out as a state.
        let buffers = &mut self.directional;
        clear_seed(&mut buffers.seed);
        for (&vr, &value) in knowns.iter().zip(seed) {
            let v = self
                .table
                .get(vr)
                .ok_or(FmuError::UnknownValueReference(vr))?;
            if !value.is_finite() {
                return Err(invalid(
                    format!("seed of {}", v.name),
                    format!("{value} is not finite"),
                )
                .into());
            }
            let slot = known_slot(&mut buffers.seed, v.quantity).ok_or_else(|| {
                invalid(
                    format!("known {vr} ({})", v.name),
                    "not a continuous state or an input",
                )
            })?;
            *slot += value;
        }
        self.seeded_torque_change()?;
        // The torque at the state itself, then the dynamics' derivatives.
        self.actuation.reset();
        self.compute_torque(0.0)?;
        let (dq, dqd, dtau_matrix) = self.stops.acceleration_derivatives(
            &self.model,
            &mut self.data,
            &self.state.q,
            &self.state.qd,
            &self.total,
        )?;
        let b = &mut self.directional;
        let n = b.dqdd.len();
        for i in 0..n {
            let mut sum = 0.0;
            for j in 0..n {
                sum += dq[(i, j)] * b.seed.q[j]
                    + dqd[(i, j)] * b.seed.qd[j]
                    + dtau_matrix[(i, j)] * b.dtau[j];
            }
            b.dqdd[i] = sum;
        }
        for (value, &vr) in out.iter_mut().zip(unknowns) {
            *value = match self.table.variables()[vr as usize].quantity {
                Quantity::PositionDerivative(i) => b.seed.qd[i],
                Quantity::VelocityDerivative(i) => b.dqdd[i],
                _ => 0.0,
            };
        }
        self.outputs_current = false;
        Ok(())
    }

    /// δτ along the seed into `self.directional.dtau` (see the module).
    fn seeded_torque_change(&mut self) -> Result<()> {
        let s = &self.state;
        let seed = &self.directional.seed;
        let forces_off = zero(&s.f_ext) && zero(&seed.f_ext);
        let dtau = &mut self.directional.dtau;
        match self.package.settings.controller {
            Controller::None if forces_off => {
                dtau.copy_from_slice(&seed.inputs);
                return Ok(());
            }
            Controller::Pd if forces_off && zero(&s.f_ref) && zero(&seed.f_ref) => {
                for (i, d) in dtau.iter_mut().enumerate() {
                    *d = s.kp[i] * (seed.inputs[i] - seed.q[i]) - s.kd[i] * seed.qd[i];
                }
                return Ok(());
            }
            _ => {}
        }
        // Central difference of the law along the seed.
        let mut size = 0.0_f64;
        let mut scale = 0.0_f64;
        for (sv, xv) in seeded_vectors(&self.directional.seed, &mut self.state) {
            for (d, x) in sv.iter().zip(xv.iter()) {
                if *d != 0.0 {
                    size = size.max(d.abs());
                    scale = scale.max(x.abs());
                }
            }
        }
        if size == 0.0 {
            self.directional.dtau.fill(0.0);
            return Ok(());
        }
        let h = CONTROLLER_DIFFERENCE_STEP * (1.0 + scale) / size;
        self.state.copy_into(&mut self.directional.saved);
        let mut outcome = Ok(());
        for (sign, first) in [(1.0, true), (-1.0, false)] {
            for (sv, xv) in seeded_vectors(&self.directional.seed, &mut self.state) {
                for (x, d) in xv.iter_mut().zip(sv) {
                    *x += sign * h * d;
                }
            }
            self.actuation.reset();
            outcome = self.compute_torque(0.0);
            self.directional.saved.copy_into(&mut self.state);
            if outcome.is_err() {
                break;
            }
            let dtau = &mut self.directional.dtau;
            for (d, total) in dtau.iter_mut().zip(&self.total) {
                if first {
                    *d = *total;
                } else {
                    *d = (*d - total) / (2.0 * h);
                }
            }
        }
        outcome
    }
}

/// Zeroes every seeded vector of `seed`.
fn clear_seed(seed: &mut FmuState) {
    for v in [
        &mut seed.q,
        &mut seed.qd,
        &mut seed.inputs,
        &mut seed.qd_ref,
        &mut seed.qdd_ref,
        &mut seed.f_ext,
        &mut seed.f_ref,
    ] {
        v.fill(0.0);
    }
}
