//! Khatib's operational-space control of fingertip positions, on the
//! dynamically consistent task dynamics of `hand_dynamics::TaskDynamics`.

use hand_dynamics::{gravity, DynamicsData, TaskDynamics, TaskSpace};
use hand_kinematics::Model;
use nalgebra::Vector3;

use crate::controller::{check_call, Controller, State};
use crate::error::{check_non_negative_entries, invalid, Result};
use crate::pid::Pid;
use crate::reference::Reference;

/// Gains of an [`OperationalSpaceControl`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct OperationalSpaceConfig {
    /// Fingers under task control (names); the other coordinates follow
    /// the posture term alone.
    pub fingers: Vec<String>,
    /// Task stiffness K_p (1/s²) of the commanded acceleration.
    pub kp: f64,
    /// Task damping K_d (1/s).
    pub kd: f64,
    /// Posture stiffness K_n per coordinate (N·m/rad).
    pub null_stiffness: Vec<f64>,
    /// Posture damping D_n per coordinate (N·m·s/rad).
    pub null_damping: Vec<f64>,
}

impl OperationalSpaceConfig {
    /// Every finger with at least three coordinates, task error dynamics
    /// critically damped at ω (K_p = ω², K_d = 2ω), posture gains k_n, d_n.
    pub fn for_model(model: &Model, omega: f64, kn: f64, dn: f64) -> Self {
        Self {
            fingers: model
                .fingers()
                .iter()
                .filter(|f| f.coordinates.len() >= 3)
                .map(|f| f.name.clone())
                .collect(),
            kp: omega * omega,
            kd: 2.0 * omega,
            null_stiffness: vec![kn; model.nq()],
            null_damping: vec![dn; model.nq()],
        }
    }
}

/// Operational-space control of the fingertip positions x_f:
///
/// ẍ*_f = ẍ_d,f + K_d (ẋ_d,f − ẋ_f) + K_p (x_d,f − x_f),
/// F_f = Λ_f ẍ*_f + μ_f + F_d,f,
/// τ = G(q) + Σ_f (J_fᵀ F_f + N_fᵀ τ₀ − τ₀) + τ₀,
/// τ₀ = K_n (q_d − q) + D_n (q̇_d − q̇),
///
/// with Λ_f, μ_f, J̄_f and N_f = 1 − J̄_f J_f of [`TaskDynamics`] on the
/// finger's coordinates. Since J_fᵀ J̄_fᵀ + N_fᵀ = 1, the gravity term
/// equals J_fᵀ p_f + N_fᵀ G_f: the task force p = J̄ᵀ G plus gravity
/// compensation in the null space. On the exact model without contacts the
/// fingertip error obeys ë + K_d ė + K_p e = 0 whatever τ₀ does, because
/// J_f D_f⁻¹ N_fᵀ = 0 (fingers with disjoint coordinates, as on every
/// built-in hand). Cost: per finger one CRBA, Coriolis matrix, gravity and
/// Jacobian pair (the task dynamics), so several RNEAs; no allocation.
#[derive(Debug, Clone)]
pub struct OperationalSpaceControl {
    kp: f64,
    kd: f64,
    /// τ₀ = K_n (q_d − q) + D_n (q̇_d − q̇), the PD law.
    posture_law: Pid,
    tasks: Vec<(usize, TaskDynamics)>,
    posture: Vec<f64>,
    zeros: Vec<f64>,
}

impl OperationalSpaceControl {
    /// Errors name an unknown finger, a finger with fewer than three
    /// coordinates (no 3-D task inertia), or a bad gain.
    pub fn new(model: &Model, config: OperationalSpaceConfig) -> Result<Self> {
        let n = model.nq();
        check_non_negative_entries("operational-space gain kp", 1, &[config.kp])?;
        check_non_negative_entries("operational-space gain kd", 1, &[config.kd])?;
        check_non_negative_entries(
            "operational-space null_stiffness",
            n,
            &config.null_stiffness,
        )?;
        check_non_negative_entries("operational-space null_damping", n, &config.null_damping)?;
        check_non_negative_entries(
            "operational-space null_stiffness",
            n,
            &config.null_stiffness,
        )?;
        check_non_negative_entries("operational-space null_damping", n, &config.null_damping)?;
        let mut tasks = Vec::with_capacity(config.fingers.len());
        for name in &config.fingers {
            let Some(index) = model.fingers().iter().position(|f| &f.name == name) else {
                return Err(invalid(
                    format!("operational-space finger `{name}`"),
                    format!("model `{}` has no such finger", model.name),
                )
                .into());
            };
            tasks.push((
                index,
                TaskDynamics::new(model, name, TaskSpace::Translation)?,
            ));
        }
        Ok(Self {
            kp: config.kp,
            kd: config.kd,
            posture_law: Pid::pd(model, &config.null_stiffness, &config.null_damping)?,
            tasks,
            posture: vec![0.0; n],
            zeros: vec![0.0; n],
        })
    }
}

impl Controller for OperationalSpaceControl {
    fn torque(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        state: &State<'_>,
        reference: &Reference,
        tau: &mut [f64],
    ) -> Result<()> {
        let n = self.posture.len();
        check_call("operational-space", n, model, state, reference, tau)?;
        self.posture_law
            .torque(model, data, state, reference, &mut self.posture)?;
        tau.copy_from_slice(gravity(model, data, state.q)?);
        for (t, p) in tau.iter_mut().zip(&self.posture) {
            *t += p;
        }
        for (finger, task) in &mut self.tasks {
            task.compute(model, data, state.q, state.qd, &self.zeros)?;
            let tip = &reference.tips[*finger];
            let frame = model.fingers()[*finger].tip_frame;
            let x = data.kinematics.frame_poses[frame].translation.vector;
            let (j, coords) = (task.jacobian(), task.coordinates());
            let mut xd = Vector3::zeros();
            for (c, &coordinate) in coords.iter().enumerate() {
                for r in 0..3 {
                    xd[r] += j[(r, c)] * state.qd[coordinate];
                }
            }
            let command =
                tip.acceleration + (tip.velocity - xd) * self.kd + (tip.position - x) * self.kp;
            let (lambda, mu, null) = (task.mass(), task.bias(), task.null_space_projector());
            let mut force = tip.force;
            for r in 0..3 {
                force[r] += mu[r];
                for c in 0..3 {
                    force[r] += lambda[(r, c)] * command[c];
                }
            }
            for (a, &ca) in coords.iter().enumerate() {
                // (Jᵀ F)_a + (Nᵀ τ₀)_a − τ₀_a.
                let mut value = -self.posture[ca];
                for r in 0..3 {
                    value += j[(r, a)] * force[r];
                }
                for (b, &cb) in coords.iter().enumerate() {
                    value += null[(b, a)] * self.posture[cb];
                }
                tau[ca] += value;
            }
        }
        Ok(())
    }

    fn reset(&mut self) {
        self.posture_law.reset();
    }

    fn name(&self) -> &'static str {
        "operational-space"
    }
}
