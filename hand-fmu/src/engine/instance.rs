//! One FMU instance: the version-neutral engine behind the FMI 2 and 3
//! ABI layers (variable access with checks, the state machine, fixed-step
//! integration, FMU state save/restore and reset).

use hand_dynamics::{kinetic_energy, DynamicsData, Integrator, IntegratorKind, JointLimitStop};
use hand_kinematics::Model;

use crate::engine::actuation::Actuation;
use crate::engine::directional::DirectionalBuffers;
use crate::engine::state::another_fmu;
use crate::engine::{Causality, FmuState, Mode, Quantity, Variability, VariableTable};
use crate::error::{invalid, FmuError, Result};
use crate::settings::{Controller, Interface, Package};

/// Relative tolerance on communication points: |t − t_FMU| ≤ 1e-9 · max(1, |t_FMU|).
const TIME_TOLERANCE: f64 = 1e-9;

/// An FMU instance of one packaged model.
///
/// The plant is M(q) q̈ + C q̇ + G = τ + τ_ext + τ_p (passive joint
/// damping included) integrated by the scheme of the settings
/// ([`Integrator`]; by default implicit in the velocity for the joint
/// damping and the PD gains) with joint stops;
/// a communication step h is split into n = ⌈h / step⌉ sub-steps of h / n,
/// the torques held over each sub-step and evaluated at its start:
/// - τ_ext = Σ_f J_f(q)ᵀ F_ext,f, the external fingertip forces through the
///   linear rows of the fingertip Jacobians (world axes, force at the
///   fingertip frame origin: the `−Jᵀ F` term of an RNEA external wrench);
/// - the actuator torque τ (output `tau_applied`) of the controller
///   ([`Controller`]), the laws of `hand-control`: the input (none),
///   `HybridPostureForce` k_p (q_ref − q) − k_d q̇ + Σ_f J_fᵀ F_d,f (PD), or
///   `ComputedTorque` M q̈_des + C q̇ + G + Σ_f J_fᵀ F_d,f with
///   q̈_des = q̈_ref + k_p (q_ref − q) + k_d (q̇_ref − q̇) (computed torque).
///
/// [`Instance::do_step`] allocates nothing.
///
/// An instance of model exchange ([`Instance::new_model_exchange`]) does
/// not step: the importer integrates x = (q, q̇) from
/// [`Instance::derivatives`], with the joint stops as state events
/// (`crate::engine::continuous`).
///
/// ```
/// use hand_fmu::{Instance, Package, Settings};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let model = hand_kinematics::builtin::seed_finger()?;
/// let mut fmu = Instance::new(Package::new(model, Settings::default())?)?;
/// fmu.enter_initialization_mode()?;
/// fmu.exit_initialization_mode()?;
/// let tau = fmu.table().by_name("j2.tau").ok_or("no j2.tau")?.value_reference;
/// fmu.set_real(&[tau], &[0.05])?;
/// fmu.do_step(0.0, 0.01)?; // 10 implicit steps of 1 ms
/// let q = fmu.table().by_name("j2.q").ok_or("no j2.q")?.value_reference;
/// let mut value = [0.0];
/// fmu.get_real(&[q], &mut value)?;
/// assert!(value[0] > 0.0); // the torque lifted the finger
/// # Ok(())
/// # }
/// ```
#[derive(Debug, Clone)]
pub struct Instance {
    pub(crate) package: Package,
    /// The interface this instance runs: co-simulation or model exchange.
    pub(crate) interface: Interface,
    pub(crate) table: VariableTable,
    /// The model the integrator runs: the packaged one with the gravity
    /// and damping parameters applied at ExitInitializationMode.
    pub(crate) model: Model,
    pub(crate) data: DynamicsData,
    integrator: Integrator,
    pub(crate) state: FmuState,
    /// Actuator torque applied over the current sub-step (output
    /// `tau_applied`).
    pub(crate) tau: Vec<f64>,
    /// Σ_f J_fᵀ F_ext,f over the current sub-step (output `tau_ext`).
    pub(crate) tau_ext: Vec<f64>,
    /// τ + τ_ext, what the integrator holds over the sub-step.
    pub(crate) total: Vec<f64>,
    /// The controller law and the external-force map.
    pub(crate) actuation: Actuation,
    /// Fingertip positions, recomputed with the outputs.
    tips: Vec<[f64; 3]>,
    kinetic: f64,
    pub(crate) outputs_current: bool,
    /// The joint stops of model exchange's derivatives and event update.
    pub(crate) stops: JointLimitStop,
    /// q̈ of the last derivative evaluation (model exchange).
    pub(crate) qdd: Vec<f64>,
    /// Buffers of the directional derivatives and of the event update.
    pub(crate) directional: DirectionalBuffers,
}

impl Instance {
    /// A new co-simulation instance in mode [`Mode::Instantiated`] with the
    /// start values of the table. Errors when the package does not offer
    /// co-simulation.
    pub fn new(package: Package) -> Result<Self> {
        Self::with_interface(package, Interface::CoSimulation)
    }

    /// A new model-exchange instance in mode [`Mode::Instantiated`]. Errors
    /// when the package does not offer model exchange.
    pub fn new_model_exchange(package: Package) -> Result<Self> {
        Self::with_interface(package, Interface::ModelExchange)
    }

    fn with_interface(package: Package, interface: Interface) -> Result<Self> {
        package.settings.check_for(&package.model)?;
        let offered = package.settings.interface;
        let ok = match interface {
            Interface::ModelExchange => offered.model_exchange(),
            _ => offered.co_simulation(),
        };
        if !ok {
            return Err(invalid(
                "fmuType",
                format!("this FMU was built for {offered:?}, not {interface:?}"),
            )
            .into());
        }
        let table = VariableTable::new(&package.model, &package.settings);
        let model = package.model.clone();
        let n = model.nq();
        let state = Self::start_state(&package, package.identity()?);
        Ok(Self {
            table,
            data: DynamicsData::new(&model),
            integrator: Integrator::new(&model, package.settings.integrator),
            tau: vec![0.0; n],
            tau_ext: vec![0.0; n],
            total: vec![0.0; n],
            actuation: Actuation::new(&model, package.settings.controller, &state.kp, &state.kd)?,
            tips: vec![[0.0; 3]; model.fingers().len()],
            kinetic: 0.0,
            outputs_current: false,
            stops: JointLimitStop::new(&model),
            qdd: vec![0.0; n],
            directional: DirectionalBuffers::new(&state),
            interface,
            state,
            model,
            package,
        })
    }

    /// The state right after instantiation: t = 0, q = q₀ =
    /// [`crate::engine::start_posture`] (inside the joint limits, away from
    /// the stops), q̇ = 0, inputs and parameters at their start values,
    /// saved by the FMU of identity `fmu`.
    fn start_state(package: &Package, fmu: u64) -> FmuState {
        let model = &package.model;
        let neutral = crate::engine::start_posture(model);
        let inputs = match package.settings.controller {
            Controller::None => vec![0.0; model.nq()],
            Controller::Pd | Controller::ComputedTorque => neutral.clone(),
        };
        let forces = vec![0.0; 3 * model.fingers().len()];
        FmuState {
            fmu,
            mode: Mode::Instantiated,
            time: 0.0,
            stop_time: None,
            q: neutral.clone(),
            qd: vec![0.0; model.nq()],
            inputs,
            qd_ref: vec![0.0; model.nq()],
            qdd_ref: vec![0.0; model.nq()],
            f_ext: forces.clone(),
            f_ref: forces,
            gravity_z: model.gravity().z,
            damping: model
                .coordinates()
                .iter()
                .map(|c| model.joints()[c.joint].dynamics.damping)
                .collect(),
            q0: neutral,
            kp: package.settings.kp.per_coordinate(model.nq()),
            kd: package.settings.kd.per_coordinate(model.nq()),
            step: package.settings.step,
        }
    }

    /// The variable table (value reference k = entry k).
    pub fn table(&self) -> &VariableTable {
        &self.table
    }

    /// The packaged model and settings.
    pub fn package(&self) -> &Package {
        &self.package
    }

    /// The model being integrated (parameters applied).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The identity of this FMU's package ([`Package::identity`]), which its
    /// saved states carry.
    pub fn identity(&self) -> u64 {
        self.state.fmu
    }

    /// The interface this instance runs ([`Interface::CoSimulation`] or
    /// [`Interface::ModelExchange`]).
    pub fn interface(&self) -> Interface {
        self.interface
    }

    /// The state-machine mode.
    pub fn mode(&self) -> Mode {
        self.state.mode
    }

    /// The current time (s).
    pub fn time(&self) -> f64 {
        self.state.time
    }

    /// Moves to [`Mode::Error`] when `result` failed.
    pub(crate) fn guard<T>(&mut self, result: Result<T>) -> Result<T> {
        if result.is_err() {
            self.state.mode = Mode::Error;
        }
        result
    }

    /// Errors unless the mode is one of `allowed`.
    pub(crate) fn require(&self, function: &'static str, allowed: &[Mode]) -> Result<()> {
        if allowed.contains(&self.state.mode) {
            Ok(())
        } else {
            Err(FmuError::CallOrder {
                function,
                mode: self.state.mode,
            })
        }
    }

    /// FMI SetupExperiment (Instantiated only): start time t₀ (finite) and
    /// an optional stop time ≥ t₀; the tolerance is ignored (fixed step).
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<()> {
        let result = self
            .require("SetupExperiment", &[Mode::Instantiated])
            .and_then(|_| {
                if !start_time.is_finite() {
                    return Err(invalid("startTime", format!("{start_time} is not finite")).into());
                }
                if let Some(stop) = stop_time {
                    if !(stop.is_finite() && stop >= start_time) {
                        return Err(invalid(
                            "stopTime",
                            format!("{stop} is not a finite time ≥ startTime {start_time}"),
                        )
                        .into());
                    }
                }
                self.state.time = start_time;
                self.state.stop_time = stop_time;
                Ok(())
            });
        self.guard(result)
    }

    /// FMI EnterInitializationMode (Instantiated only).
    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        let result = self.require("EnterInitializationMode", &[Mode::Instantiated]);
        let result = self.guard(result);
        if result.is_ok() {
            self.state.mode = Mode::InitializationMode;
        }
        result
    }

    /// FMI ExitInitializationMode (InitializationMode only): applies the
    /// gravity and damping parameters to the model, sets q = q₀, q̇ = 0 and
    /// enters [`Mode::StepMode`] (co-simulation) or [`Mode::EventMode`]
    /// (model exchange).
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        let result = self
            .require("ExitInitializationMode", &[Mode::InitializationMode])
            .and_then(|_| self.apply_parameters());
        let result = self.guard(result);
        if result.is_ok() {
            self.state.q.copy_from_slice(&self.state.q0);
            self.state.qd.iter_mut().for_each(|v| *v = 0.0);
            self.state.mode = match self.interface {
                Interface::ModelExchange => Mode::EventMode,
                _ => Mode::StepMode,
            };
            self.outputs_current = false;
        }
        result
    }

    /// Rebuilds `self.model` from the package with gravity (0, 0, g_z)
    /// replaced in z and the leader joints' damping set, when they differ
    /// from the model's.
    fn apply_parameters(&mut self) -> Result<()> {
        let s = &self.state;
        let unchanged = self.model.gravity().z == s.gravity_z
            && self
                .model
                .coordinates()
                .iter()
                .zip(&s.damping)
                .all(|(c, &d)| self.model.joints()[c.joint].dynamics.damping == d);
        if unchanged {
            return Ok(());
        }
        let mut model = self.package.model.clone();
        let g = model.gravity();
        model.set_gravity(nalgebra::Vector3::new(g.x, g.y, s.gravity_z))?;
        for (c, &damping) in self.package.model.coordinates().iter().zip(&s.damping) {
            let mut dynamics = model.joints()[c.joint].dynamics;
            dynamics.damping = damping;
            model.set_joint_dynamics(c.joint, dynamics)?;
        }
        self.model = model;
        Ok(())
    }

    /// FMI Terminate (StepMode, EventMode, ContinuousTimeMode or
    /// InitializationMode).
    pub fn terminate(&mut self) -> Result<()> {
        let result = self.require(
            "Terminate",
            &[
                Mode::StepMode,
                Mode::InitializationMode,
                Mode::EventMode,
                Mode::ContinuousTimeMode,
            ],
        );
        let result = self.guard(result);
        if result.is_ok() {
            self.state.mode = Mode::Terminated;
        }
        result
    }

    /// FMI Reset (any mode): back to [`Mode::Instantiated`] with the start
    /// values, the packaged model restored.
    pub fn reset(&mut self) {
        self.state = Self::start_state(&self.package, self.state.fmu);
        if self.model != self.package.model {
            self.model = self.package.model.clone();
        }
        self.tau.iter_mut().for_each(|v| *v = 0.0);
        self.tau_ext.iter_mut().for_each(|v| *v = 0.0);
        self.actuation.reset();
        self.outputs_current = false;
    }

    /// FMI GetReal: `out[k]` = value of `vrs[k]`. Allowed in every mode but
    /// Instantiated; outputs are recomputed from the state when stale.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        let result = self.get_real_checked(vrs, out);
        self.guard(result)
    }

    fn get_real_checked(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        if !self.state.mode.can_get() {
            return Err(FmuError::CallOrder {
                function: "GetReal",
                mode: self.state.mode,
            });
        }
        if vrs.len() != out.len() {
            return Err(invalid(
                "GetReal",
                format!("{} value references, {} values", vrs.len(), out.len()),
            )
            .into());
        }
        for &vr in vrs {
            self.table
                .get(vr)
                .ok_or(FmuError::UnknownValueReference(vr))?;
        }
        if !self.outputs_current {
            self.update_outputs()?;
        }
        for (&vr, value) in vrs.iter().zip(out.iter_mut()) {
            let quantity = self.table.variables()[vr as usize].quantity;
            *value = self.value(quantity);
        }
        Ok(())
    }

    /// The current value of `quantity` (outputs as last computed).
    fn value(&self, quantity: Quantity) -> f64 {
        let s = &self.state;
        match quantity {
            Quantity::Torque(i) | Quantity::Setpoint(i) => s.inputs[i],
            Quantity::SetpointVelocity(i) => s.qd_ref[i],
            Quantity::SetpointAcceleration(i) => s.qdd_ref[i],
            Quantity::ExternalForce { finger, axis } => s.f_ext[3 * finger + axis],
            Quantity::ForceSetpoint { finger, axis } => s.f_ref[3 * finger + axis],
            Quantity::Position(i) => s.q[i],
            Quantity::Velocity(i) => s.qd[i],
            Quantity::AppliedTorque(i) => self.tau[i],
            Quantity::ExternalTorque(i) => self.tau_ext[i],
            Quantity::Tip { finger, axis } => self.tips[finger][axis],
            Quantity::KineticEnergy => self.kinetic,
            Quantity::GravityZ => s.gravity_z,
            Quantity::Damping(i) => s.damping[i],
            Quantity::Kp(i) => s.kp[i.unwrap_or(0)],
            Quantity::Kd(i) => s.kd[i.unwrap_or(0)],
            Quantity::InitialPosition(i) => s.q0[i],
            Quantity::Step => s.step,
            Quantity::Time => s.time,
            Quantity::PositionDerivative(i) => s.qd[i],
            Quantity::VelocityDerivative(i) => self.qdd[i],
            Quantity::StopDistance { coordinate, upper } => {
                let limits = &self.model.coordinates()[coordinate].limits;
                if upper {
                    limits.upper - s.q[coordinate]
                } else {
                    s.q[coordinate] - limits.lower
                }
            }
        }
    }

    /// The actuator torque τ (the controller law), the external-force
    /// torque τ_ext and their sum at the current state; see [`Instance`].
    /// Model exchange evaluates the laws in continuous time: no implicit
    /// step.
    pub(crate) fn compute_torque(&mut self, dt: f64) -> Result<()> {
        let implicit = self.interface != Interface::ModelExchange
            && self.integrator.kind() == IntegratorKind::ImplicitVelocity;
        let implicit_step = if implicit { dt } else { 0.0 };
        self.actuation.compute(
            &self.model,
            &mut self.data,
            &self.state,
            implicit_step,
            &mut self.tau,
            &mut self.tau_ext,
        )?;
        for ((total, tau), ext) in self.total.iter_mut().zip(&self.tau).zip(&self.tau_ext) {
            *total = tau + ext;
        }
        if implicit {
            if let Some((kp, kd)) = self.actuation.linear_feedback() {
                if self.integrator.linear_feedback() != (kp, kd) {
                    self.integrator
                        .set_linear_feedback(kp, kd)
                        .map_err(|e| invalid("kp/kd", e.to_string()))?;
                }
            }
        }
        Ok(())
    }

    /// Applied torque, fingertip positions (forward kinematics), kinetic
    /// energy and, with model exchange, the accelerations at the current
    /// state.
    fn update_outputs(&mut self) -> Result<()> {
        if self.package.settings.interface.model_exchange() {
            self.compute_derivatives()?;
        } else {
            self.compute_torque(self.state.step)?;
        }
        self.kinetic = kinetic_energy(&self.model, &mut self.data, &self.state.q, &self.state.qd)?;
        // kinetic_energy placed the bodies at q; place the named frames too.
        hand_kinematics::update_frame_poses(&self.model, &mut self.data.kinematics);
        let frames = &self.data.kinematics.frame_poses;
        for (tip, finger) in self.tips.iter_mut().zip(self.model.fingers()) {
            let p = frames[finger.tip_frame].translation.vector;
            *tip = [p.x, p.y, p.z];
        }
        self.outputs_current = true;
        Ok(())
    }

    /// FMI SetReal: sets every `vrs[k]` to `values[k]`, or none of them.
    /// Instantiated / InitializationMode: inputs and parameters; StepMode:
    /// inputs and tunable parameters. Values must be finite; damping and
    /// gains ≥ 0, the step > 0, q₀ inside the joint limits.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        let result = self.set_real_checked(vrs, values);
        self.guard(result)
    }

    fn set_real_checked(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        let mode = self.state.mode;
        let before_step = matches!(mode, Mode::Instantiated | Mode::InitializationMode);
        let running = matches!(
            mode,
            Mode::StepMode | Mode::EventMode | Mode::ContinuousTimeMode
        );
        if !before_step && !running {
            return Err(FmuError::CallOrder {
                function: "SetReal",
                mode,
            });
        }
        if vrs.len() != values.len() {
            return Err(invalid(
                "SetReal",
                format!("{} value references, {} values", vrs.len(), values.len()),
            )
            .into());
        }
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = self
                .table
                .get(vr)
                .ok_or(FmuError::UnknownValueReference(vr))?;
            let settable = match v.causality {
                Causality::Input => true,
                Causality::Parameter => {
                    before_step
                        || (v.variability == Variability::Tunable
                            && mode != Mode::ContinuousTimeMode)
                }
                Causality::Output | Causality::Independent | Causality::Local => false,
            };
            if !settable {
                return Err(invalid(
                    &v.name,
                    format!(
                        "a {:?} {:?} variable cannot be set in mode {mode:?}",
                        v.variability, v.causality
                    ),
                )
                .into());
            }
            if !value.is_finite() {
                return Err(invalid(&v.name, format!("{value} is not finite")).into());
            }
            let bad = |reason: String| invalid(&v.name, format!("{value}: {reason}"));
            match v.quantity {
                Quantity::Damping(_) | Quantity::Kp(_) | Quantity::Kd(_) if value < 0.0 => {
                    return Err(bad("must be ≥ 0".into()).into())
                }
                Quantity::Step if value <= 0.0 => return Err(bad("must be > 0".into()).into()),
                Quantity::InitialPosition(i) => {
                    let limits = self.model.coordinates()[i].limits;
                    if value < limits.lower || value > limits.upper {
                        return Err(bad(format!(
                            "outside the joint limits [{}, {}]",
                            limits.lower, limits.upper
                        ))
                        .into());
                    }
                }
                _ => {}
            }
        }
        for (&vr, &value) in vrs.iter().zip(values) {
            let s = &mut self.state;
            match self.table.variables()[vr as usize].quantity {
                Quantity::Torque(i) | Quantity::Setpoint(i) => s.inputs[i] = value,
                Quantity::SetpointVelocity(i) => s.qd_ref[i] = value,
                Quantity::SetpointAcceleration(i) => s.qdd_ref[i] = value,
                Quantity::ExternalForce { finger, axis } => s.f_ext[3 * finger + axis] = value,
                Quantity::ForceSetpoint { finger, axis } => s.f_ref[3 * finger + axis] = value,
                Quantity::GravityZ => s.gravity_z = value,
                Quantity::Damping(i) => s.damping[i] = value,
                Quantity::Kp(Some(i)) => s.kp[i] = value,
                Quantity::Kd(Some(i)) => s.kd[i] = value,
                Quantity::Kp(None) => s.kp.fill(value),
                Quantity::Kd(None) => s.kd.fill(value),
                Quantity::InitialPosition(i) => {
                    s.q0[i] = value;
                    s.q[i] = value;
                }
                Quantity::Step => s.step = value,
                Quantity::Position(_)
                | Quantity::Time
                | Quantity::Velocity(_)
                | Quantity::AppliedTorque(_)
                | Quantity::ExternalTorque(_)
                | Quantity::Tip { .. }
                | Quantity::KineticEnergy
                | Quantity::PositionDerivative(_)
                | Quantity::VelocityDerivative(_)
                | Quantity::StopDistance { .. } => {}
            }
        }
        self.outputs_current = false;
        Ok(())
    }

    /// FMI DoStep (StepMode only): integrates from `current_time` (must
    /// equal the FMU time within 1e-9·max(1, |t|)) over `h` (finite, > 0,
    /// not past a defined stop time) in ⌈h / step⌉ sub-steps, then
    /// t ← current_time + h. On error the instance is in [`Mode::Error`].
    pub fn do_step(&mut self, current_time: f64, h: f64) -> Result<()> {
        let result = self.do_step_checked(current_time, h);
        self.guard(result)
    }

    fn do_step_checked(&mut self, current_time: f64, h: f64) -> Result<()> {
        self.require("DoStep", &[Mode::StepMode])?;
        let t = self.state.time;
        let tolerance = TIME_TOLERANCE * t.abs().max(1.0);
        if !(current_time.is_finite() && (current_time - t).abs() <= tolerance) {
            return Err(invalid(
                "currentCommunicationPoint",
                format!("{current_time} differs from the FMU time {t}"),
            )
            .into());
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(invalid(
                "communicationStepSize",
                format!("{h} is not a finite value > 0"),
            )
            .into());
        }
        if let Some(stop) = self.state.stop_time {
            if current_time + h > stop + TIME_TOLERANCE * stop.abs().max(1.0) {
                return Err(invalid(
                    "communicationStepSize",
                    format!("a step of {h} from {current_time} passes the stop time {stop}"),
                )
                .into());
            }
        }
        for v in self.table.variables() {
            if v.causality == Causality::Input {
                let value = self.value(v.quantity);
                if !value.is_finite() {
                    return Err(invalid(&v.name, format!("input {value} is not finite")).into());
                }
            }
        }
        let substeps = (h / self.state.step - 1e-9).ceil().max(1.0);
        let dt = h / substeps;
        for _ in 0..substeps as u64 {
            self.compute_torque(dt)?;
            self.integrator.step(
                &self.model,
                &mut self.data,
                &mut self.state.q,
                &mut self.state.qd,
                &self.total,
                dt,
            )?;
        }
        if let Some(i) = (0..self.state.q.len())
            .find(|&i| !(self.state.q[i].is_finite() && self.state.qd[i].is_finite()))
        {
            return Err(invalid(
                &self.model.coordinates()[i].name,
                "the state diverged (not finite)",
            )
            .into());
        }
        self.state.time = current_time + h;
        self.outputs_current = false;
        Ok(())
    }

    /// A copy of the evolving state (FMI GetFMUstate); any mode.
    pub fn save_state(&self) -> FmuState {
        self.state.clone()
    }

    /// Writes the evolving state into `target` (FMI GetFMUstate into an
    /// existing state); reuses its buffers, so no allocation for a state
    /// of this model.
    pub fn save_state_into(&self, target: &mut FmuState) {
        self.state.copy_into(target);
    }

    /// Restores a saved state, mode included (FMI SetFMUstate); allowed in
    /// every mode. Errors for a state another FMU saved (another model or
    /// settings), of another model size or with values
    /// no `SetReal` could have produced (non-finite time or state, step ≤ 0,
    /// negative gains or damping).
    pub fn restore_state(&mut self, saved: &FmuState) -> Result<()> {
        let result = self.restore_checked(saved);
        self.guard(result)
    }

    fn restore_checked(&mut self, saved: &FmuState) -> Result<()> {
        if saved.fmu != self.state.fmu {
            return Err(another_fmu("FMU state", saved.fmu, self.state.fmu));
        }
        let n = self.model.nq();
        let nf = self.model.fingers().len();
        let lengths = [
            saved.q.len(),
            saved.qd.len(),
            saved.inputs.len(),
            saved.qd_ref.len(),
            saved.qdd_ref.len(),
            saved.damping.len(),
            saved.q0.len(),
            saved.kp.len(),
            saved.kd.len(),
        ];
        let force_lengths = [saved.f_ext.len(), saved.f_ref.len()];
        if lengths.iter().any(|&l| l != n) || force_lengths.iter().any(|&l| l != 3 * nf) {
            return Err(invalid(
                "FMU state",
                format!(
                    "saved for another model (lengths {lengths:?}, {force_lengths:?}; nq = {n}, {nf} fingers)"
                ),
            ).into());
        }
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let scalars_ok = saved.time.is_finite()
            && saved.stop_time.is_none_or(f64::is_finite)
            && saved.gravity_z.is_finite()
            && saved.step.is_finite()
            && saved.step > 0.0
            && saved
                .kp
                .iter()
                .chain(&saved.kd)
                .all(|g| g.is_finite() && *g >= 0.0);
        let vectors_ok = finite(&saved.q)
            && finite(&saved.qd)
            && finite(&saved.inputs)
            && finite(&saved.qd_ref)
            && finite(&saved.qdd_ref)
            && finite(&saved.f_ext)
            && finite(&saved.f_ref)
            && finite(&saved.q0)
            && saved.damping.iter().all(|d| d.is_finite() && *d >= 0.0);
        if !(scalars_ok && vectors_ok) {
            return Err(invalid(
                "FMU state",
                "holds a non-finite value, a step ≤ 0 or a negative gain or damping",
            )
            .into());
        }
        let other_interface = match self.interface {
            Interface::ModelExchange => saved.mode == Mode::StepMode,
            _ => matches!(saved.mode, Mode::EventMode | Mode::ContinuousTimeMode),
        };
        if other_interface {
            return Err(invalid(
                "FMU state",
                format!(
                    "saved in mode {:?}, which a {:?} instance does not have",
                    saved.mode, self.interface
                ),
            )
            .into());
        }
        self.state = saved.clone();
        self.actuation.reset();
        if matches!(
            saved.mode,
            Mode::StepMode | Mode::Terminated | Mode::EventMode | Mode::ContinuousTimeMode
        ) {
            self.apply_parameters()?;
        }
        self.outputs_current = false;
        Ok(())
    }
}
