//! Fixed-step integrators of M(q) q̈ + C(q, q̇) q̇ + G(q) = τ + τ_p over the
//! state (q, q̇), with the joint limits enforced after every step.
//!
//! The accelerations come from [`crate::forward_dynamics()`] (ABA, or CRBA +
//! Cholesky for coupled models, passive damping and friction included),
//! with the coordinates pushed against a joint stop held
//! ([`JointLimitStop::acceleration`]). The torque τ is held constant over
//! the step (zero-order hold).

use hand_kinematics::Model;
use serde::{Deserialize, Serialize};

use crate::data::DynamicsData;
use crate::error::Result;
use crate::joint_limits::JointLimitStop;
use crate::parameter_checks::{check_positive, check_slice};

/// Which fixed-step scheme [`Integrator::step`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum IntegratorKind {
    /// Semi-implicit (symplectic) Euler, first order, one dynamics call:
    /// q̇ₙ₊₁ = q̇ₙ + h q̈(qₙ, q̇ₙ), qₙ₊₁ = qₙ + h q̇ₙ₊₁.
    SemiImplicitEuler,
    /// Classical Runge–Kutta, fourth order, four dynamics calls:
    /// xₙ₊₁ = xₙ + h/6 (k₁ + 2k₂ + 2k₃ + k₄) on x = (q, q̇).
    Rk4,
}

/// A fixed-step integrator with its stage buffers preallocated for one
/// model: [`Integrator::step`] allocates nothing.
///
/// Joint limits are unilateral stops ([`JointLimitStop`]): every
/// acceleration evaluation holds the coordinates pushed against a stop
/// (q̈ᵢ = 0 while the stop pushes back), and after the step q is clamped
/// into [lower, upper] with an outward velocity on a stop set to zero (an
/// inelastic impact). RK4's stage states are not clamped.
///
/// ```
/// use hand_dynamics::{DynamicsData, Integrator, IntegratorKind};
/// let model = hand_kinematics::builtin::seed_finger().unwrap();
/// let mut data = DynamicsData::new(&model);
/// let mut rk4 = Integrator::new(&model, IntegratorKind::Rk4);
/// let (mut q, mut qd) = (vec![0.0, 0.3, 0.3, 0.2], vec![0.0; 4]);
/// rk4.step(&model, &mut data, &mut q, &mut qd, &[0.0; 4], 1e-3).unwrap();
/// assert!(qd.iter().any(|v| *v != 0.0)); // gravity moved the finger
/// ```
#[derive(Debug, Clone)]
pub struct Integrator {
    kind: IntegratorKind,
    stops: JointLimitStop,
    /// Stage configuration of RK4.
    q_stage: Vec<f64>,
    /// Stage velocities v₂, v₃, v₄ of RK4.
    v_stages: [Vec<f64>; 3],
    /// Stage accelerations a₁ … a₄ (a₁ only for semi-implicit Euler).
    a_stages: [Vec<f64>; 4],
}

impl Integrator {
    /// Buffers and joint limits for `model`.
    pub fn new(model: &Model, kind: IntegratorKind) -> Self {
        let n = model.nq();
        Self {
            kind,
            stops: JointLimitStop::new(model),
            q_stage: vec![0.0; n],
            v_stages: std::array::from_fn(|_| vec![0.0; n]),
            a_stages: std::array::from_fn(|_| vec![0.0; n]),
        }
    }

    /// The scheme.
    pub fn kind(&self) -> IntegratorKind {
        self.kind
    }

    /// Advances (q, q̇) by `dt` under the torque `tau`, then enforces the
    /// joint limits. Errors (state unchanged) name the bad input: dt ≤ 0 or
    /// not finite, q/q̇/τ of the wrong length or not finite, a model other
    /// than the one the integrator was built for, or a singular mass matrix.
    pub fn step(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        q: &mut [f64],
        qd: &mut [f64],
        tau: &[f64],
        dt: f64,
    ) -> Result<()> {
        check_positive("integrator time step dt", dt)?;
        let n = self.stops.len();
        hand_kinematics::error::check_len("model coordinates of the integrator", n, model.nq())?;
        check_slice("q", n, q)?;
        check_slice("qd", n, qd)?;
        check_slice("tau", n, tau)?;
        match self.kind {
            IntegratorKind::SemiImplicitEuler => {
                let a = &mut self.a_stages[0];
                self.stops.acceleration(model, data, q, qd, tau, a)?;
                for i in 0..n {
                    qd[i] += dt * a[i];
                    q[i] += dt * qd[i];
                }
            }
            IntegratorKind::Rk4 => self.rk4(model, data, q, qd, tau, dt)?,
        }
        self.enforce_limits(q, qd);
        Ok(())
    }

    /// One RK4 step; q and q̇ are written only once every stage succeeded.
    fn rk4(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        q: &mut [f64],
        qd: &mut [f64],
        tau: &[f64],
        dt: f64,
    ) -> Result<()> {
        let n = q.len();
        let [a1, a2, a3, a4] = &mut self.a_stages;
        let [v2, v3, v4] = &mut self.v_stages;
        let qs = &mut self.q_stage;
        let stops = &mut self.stops;
        // k₁ = (q̇, a(q, q̇)).
        stops.acceleration(model, data, q, qd, tau, a1)?;
        // k₂ at x + h/2 k₁.
        for i in 0..n {
            qs[i] = q[i] + 0.5 * dt * qd[i];
            v2[i] = qd[i] + 0.5 * dt * a1[i];
        }
        stops.acceleration(model, data, qs, v2, tau, a2)?;
        // k₃ at x + h/2 k₂.
        for i in 0..n {
            qs[i] = q[i] + 0.5 * dt * v2[i];
            v3[i] = qd[i] + 0.5 * dt * a2[i];
        }
        stops.acceleration(model, data, qs, v3, tau, a3)?;
        // k₄ at x + h k₃.
        for i in 0..n {
            qs[i] = q[i] + dt * v3[i];
            v4[i] = qd[i] + dt * a3[i];
        }
        stops.acceleration(model, data, qs, v4, tau, a4)?;
        let sixth = dt / 6.0;
        for i in 0..n {
            q[i] += sixth * (qd[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
            qd[i] += sixth * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
        }
        Ok(())
    }

    /// The inelastic stop after a step ([`JointLimitStop::enforce`]):
    /// q ← clamp(q, lower, upper), outward velocity on a stop ← 0.
    pub fn enforce_limits(&self, q: &mut [f64], qd: &mut [f64]) {
        self.stops.enforce(q, qd);
    }
}
