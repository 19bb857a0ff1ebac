//! Computed torque (feedback linearisation through the inverse dynamics).

use hand_dynamics::{add_passive_torques, rnea, DynamicsData};
use hand_kinematics::{forward_kinematics, Model};

use crate::controller::{check_call, Controller, State};
use crate::error::{check_non_negative_entries, Result};
use crate::reference::Reference;
use crate::tip_forces::TipForceMap;

/// Computed torque:
///
/// τ = M(q) (q̈_d + K_d (q̇_d − q̇) + K_p (q_d − q)) + C(q, q̇) q̇ + G(q)
///     + Sᵀ (b θ̇ + τ_f sgn θ̇) + Σ_f J_fᵀ F_d,f,
///
/// evaluated as one RNEA at q̈_des = q̈_d + K_d ė + K_p e (no M formed; M
/// includes the rotor armature), the model's passive joint torques (viscous
/// damping b and Coulomb friction τ_f of each joint at its rate θ̇ = S q̇,
/// as `hand_dynamics::add_passive_torques` has them) cancelled, plus the
/// fingertip force set-points of the reference (skipped when zero). On the
/// exact model without contact and joint stops the error obeys
/// ë + K_d ė + K_p e = 0 for every reference (K_p in 1/s², K_d in 1/s:
/// critically damped at ω when K_p = ω², K_d = 2ω). Under an integrator
/// implicit in the joint damping D = Sᵀ diag(b) S at step h
/// (`hand_dynamics::IntegratorKind::ImplicitVelocity`, which solves
/// (M + h D) Δq̇ = h (τ − …)), [`ComputedTorque::set_implicit_damping_step`]
/// adds h D q̈_des, so that the step still gives Δq̇ = h q̈_des (without it
/// the commanded acceleration is scaled by about M / (M + h D), far below 1
/// on light links with URDF damping). Cost: one RNEA and one
/// pass over the joints, plus forward kinematics and one fingertip Jacobian
/// per finger with a force.
#[derive(Debug, Clone)]
pub struct ComputedTorque {
    kp: Vec<f64>,
    kd: Vec<f64>,
    qdd_des: Vec<f64>,
    passive: Vec<f64>,
    implicit_step: f64,
    tip_forces: TipForceMap,
}

impl ComputedTorque {
    /// Per-coordinate gains K_p (1/s²) and K_d (1/s), finite ≥ 0; errors
    /// name a gain of the wrong length, NaN, infinite or negative.
    pub fn new(model: &Model, kp: &[f64], kd: &[f64]) -> Result<Self> {
        let n = model.nq();
        check_non_negative_entries("computed-torque gain kp", n, kp)?;
        check_non_negative_entries("computed-torque gain kd", n, kd)?;
        Ok(Self {
            kp: kp.to_vec(),
            kd: kd.to_vec(),
            qdd_des: vec![0.0; n],
            passive: vec![0.0; n],
            implicit_step: 0.0,
            tip_forces: TipForceMap::new(model),
        })
    }

    /// Critically damped error dynamics at the natural frequency ω (rad/s)
    /// on every coordinate: K_p = ω², K_d = 2ω.
    pub fn critically_damped(model: &Model, omega: f64) -> Result<Self> {
        let n = model.nq();
        Self::new(model, &vec![omega * omega; n], &vec![2.0 * omega; n])
    }

    /// Replaces K_p and K_d (same checks as [`ComputedTorque::new`])
    /// without allocating.
    pub fn set_gains(&mut self, kp: &[f64], kd: &[f64]) -> Result<()> {
        let n = self.kp.len();
        check_non_negative_entries("computed-torque gain kp", n, kp)?;
        check_non_negative_entries("computed-torque gain kd", n, kd)?;
        self.kp.copy_from_slice(kp);
        self.kd.copy_from_slice(kd);
        Ok(())
    }

    /// The step h (s) of an integrator implicit in the joint damping, for
    /// the term h D q̈_des (0, the default: an explicit integrator). Errors
    /// when h is not finite or negative.
    pub fn set_implicit_damping_step(&mut self, h: f64) -> Result<()> {
        crate::error::check_non_negative("computed-torque implicit damping step", h)?;
        self.implicit_step = h;
        Ok(())
    }

    /// The commanded acceleration q̈_des of the last call.
    pub fn commanded_acceleration(&self) -> &[f64] {
        &self.qdd_des
    }
}

impl Controller for ComputedTorque {
    fn torque(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        state: &State<'_>,
        reference: &Reference,
        tau: &mut [f64],
    ) -> Result<()> {
        check_call(
            "computed-torque",
            self.kp.len(),
            model,
            state,
            reference,
            tau,
        )?;
        for i in 0..self.qdd_des.len() {
            self.qdd_des[i] = reference.qdd[i]
                + self.kd[i] * (reference.qd[i] - state.qd[i])
                + self.kp[i] * (reference.q[i] - state.q[i]);
        }
        tau.copy_from_slice(rnea(model, data, state.q, state.qd, &self.qdd_des)?);
        self.passive.fill(0.0);
        add_passive_torques(model, state.qd, &mut self.passive)?;
        for (t, p) in tau.iter_mut().zip(&self.passive) {
            *t -= p;
        }
        if self.implicit_step > 0.0 {
            for joint in model.joints() {
                let (c, r) = (joint.coupling.coordinate, joint.coupling.ratio);
                tau[c] += self.implicit_step * r * r * joint.dynamics.damping * self.qdd_des[c];
            }
        }
        if reference
            .tips
            .iter()
            .any(|t| t.force != nalgebra::Vector3::zeros())
        {
            forward_kinematics(model, &mut data.kinematics, state.q)?;
            self.tip_forces
                .add_reference_forces(model, &data.kinematics, &reference.tips, tau)?;
        }
        Ok(())
    }

    fn name(&self) -> &'static str {
        "computed-torque"
    }
}
