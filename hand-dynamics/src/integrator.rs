//! Fixed-step integrators of M(q) q̈ + C(q, q̇) q̇ + G(q) = τ + τ_p over the
//! state (q, q̇), with the joint limits enforced after every step.

use hand_kinematics::Model;
use serde::{Deserialize, Serialize};

use nalgebra::DMatrix;

use crate::crba::crba;
use crate::data::DynamicsData;
use crate::error::Result;
use crate::forward_dynamics::{
    accumulate_passive_torques, factor_spd, forward_dynamics, solve_factored,
};
use crate::gravity::nonlinear_effects;
use crate::joint_limits::JointLimitStop;
use hand_check::{check_positive, check_slice, invalid};

/// Which fixed-step scheme [`Integrator::step`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum IntegratorKind {
    /// Semi-implicit (symplectic) Euler, first order, one dynamics call:
    /// q̇ₙ₊₁ = q̇ₙ + h q̈(qₙ, q̇ₙ), qₙ₊₁ = qₙ + h q̇ₙ₊₁.
    SemiImplicitEuler,
    /// Classical Runge–Kutta, fourth order, four dynamics calls:
    /// xₙ₊₁ = xₙ + h/6 (k₁ + 2k₂ + 2k₃ + k₄) on x = (q, q̇).
    Rk4,
    /// Implicit in the velocity for the joint damping and the linear
    /// feedback (see [`Integrator`]), first order, one
    /// CRBA + Cholesky per step:
    /// (M + h D + h² K) Δq̇ = h (τ + τ_p − C q̇ − G − h K q̇),
    /// q̇ₙ₊₁ = q̇ₙ + Δq̇, qₙ₊₁ = qₙ + h q̇ₙ₊₁.
    ImplicitVelocity,
}

impl IntegratorKind {
    /// A short name for messages and documents: "implicit-in-velocity
    /// Euler", "RK4" or "semi-implicit Euler".
    pub fn label(self) -> &'static str {
        match self {
            Self::SemiImplicitEuler => "semi-implicit Euler",
            Self::Rk4 => "RK4",
            Self::ImplicitVelocity => "implicit-in-velocity Euler",
        }
    }
}

/// A fixed-step integrator with its stage buffers preallocated for one
/// model: [`Integrator::step`] allocates nothing.
///
/// Joint limits are unilateral stops ([`JointLimitStop`]). RK4 holds the
/// coordinates pushed against a stop in every acceleration evaluation
/// (q̈ᵢ = 0 while the stop pushes back; its stage states are not clamped).
/// Semi-implicit Euler and the implicit step are velocity-level: their
/// velocity change Δq̇ is projected so that no coordinate on a stop ends
/// the step moving outward, with the stop impulses acting in the same step
/// as the torques (the metric M, or M + h D + h² K for the implicit step;
/// a coordinate pressed on its stop rests there). After every step q is
/// clamped into [lower, upper] and the outward velocities on the stops are
/// removed by the stop impulses (an inelastic impact that never adds
/// kinetic energy, [`Integrator::apply_stops`]).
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
///
/// The explicit schemes take their accelerations from
/// [`crate::forward_dynamics()`] (ABA, or CRBA + Cholesky for coupled
/// models, passive damping and friction included), with the coordinates
/// pushed against a joint stop held ([`JointLimitStop::acceleration`]). The
/// torque τ is held constant over the step (zero-order hold).
///
/// [`IntegratorKind::ImplicitVelocity`] is implicit in the velocity for the
/// linear velocity and position feedback of the step, in the manner of
/// MuJoCo's `implicitfast`: with D = Sᵀ diag(b) S the viscous joint damping
/// (diagonal in the coordinates, a joint drives one coordinate) plus the
/// derivative gains K_d of a [linear feedback](Integrator::set_linear_feedback),
/// and K its proportional gains K_p, one step of size h solves
///
/// (M + h D + h² K) Δq̇ = h (τ + τ_p(q̇ₙ) − C(qₙ, q̇ₙ) q̇ₙ − G(qₙ) − h K q̇ₙ),
///
/// M = M(qₙ) (armature included, [`crate::crba()`]) and τ_p(q̇ₙ) the passive
/// torques at the start (their damping part is linearised by h D Δq̇), then
/// q̇ₙ₊₁ = q̇ₙ + Δq̇ and qₙ₊₁ = qₙ + h q̇ₙ₊₁. On the linear terms this is the
/// backward Euler step of M q̈ = −D q̇ − K q (the feedback
/// τ = τₙ − K_p (q − qₙ) − K_d (q̇ − q̇ₙ) evaluated at the end of the step),
/// unconditionally stable and dissipative whatever b / M, K_d / M or K_p / M;
/// Coriolis, gravity and friction stay explicit. The scheme is first order
/// in h. One CRBA, one RNEA and one Cholesky factorisation per step.
///
/// Accuracy (`hand-dynamics/tests/suite/implicit_integrator.rs`; BENCHMARKS.md):
/// max over the coordinates and over samples every 1 ms of |q − q_ref|
/// against RK4 at a tiny step, the error halves with h (first order):
///
/// | run | reference | h = 1 ms | 0.5 ms | 0.25 ms |
/// | --- | --- | ---: | ---: | ---: |
/// | seed_hand free under gravity, 0.05 s | RK4 10⁻⁵ s | 5.4e-3 rad | 2.7e-3 | 1.3e-3 |
/// | seed_hand PD (k_p = 1, k_d = 0.01) + G, 0.2 s | RK4 2·10⁻⁶ s | 1.2e-2 rad | 6.2e-3 | 3.2e-3 |
/// | stiff_light_hand free under gravity, 0.2 s | RK4 5·10⁻⁷ s | 6.8e-9 rad | 3.4e-9 | 1.7e-9 |
/// | stiff_light_hand PD (k_p = 0.5, k_d = 0.01), 0.2 s | RK4 5·10⁻⁷ s | 1.7e-4 rad | 8.3e-5 | 4.2e-5 |
///
/// RK4 is not stable at 1 ms on the stiff light hand (its bound is a few
/// µs); the implicit step is, and it dissipates energy at every step of
/// the passive hand.
#[derive(Debug, Clone)]
pub struct Integrator {
    kind: IntegratorKind,
    stops: JointLimitStop,
    /// Stage configuration of RK4.
    q_stage: Vec<f64>,
    /// Stage velocities v₂, v₃, v₄ of RK4.
    v_stages: [Vec<f64>; 3],
    /// Stage accelerations a₁ … a₄ (a₁ only for semi-implicit Euler; Δq̇
    /// and the right-hand side in a₁, a₂ for the implicit step).
    a_stages: [Vec<f64>; 4],
    /// Viscous damping per coordinate, Dᵢᵢ = Σ_{joints j on i} r_j² b_j,
    /// read from the model at every implicit step (an FMU may change the
    /// damping between steps).
    damping: Vec<f64>,
    /// Linear feedback K_p, K_d per coordinate (zero without feedback).
    feedback_kp: Vec<f64>,
    feedback_kd: Vec<f64>,
    /// M + h D + h² K and its Cholesky factor (implicit step).
    step_matrix: DMatrix<f64>,
    step_factor: DMatrix<f64>,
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
            damping: vec![0.0; n],
            feedback_kp: vec![0.0; n],
            feedback_kd: vec![0.0; n],
            step_matrix: DMatrix::zeros(n, n),
            step_factor: DMatrix::zeros(n, n),
        }
    }

    /// Declares that the torque passed to [`Integrator::step`] comes from a
    /// joint-space PD law τ = … + K_p (q_ref − q) − K_d q̇ with the diagonal
    /// gains `kp` (N·m/rad) and `kd` (N·m·s/rad) per coordinate, evaluated
    /// at the start of the step. [`IntegratorKind::ImplicitVelocity`] then
    /// treats that feedback implicitly (K = K_p, D += K_d); the explicit
    /// schemes ignore it (their torque stays held). Errors name the
    /// coordinate of a gain that is negative or not finite, or a wrong
    /// length (the feedback is then unchanged).
    pub fn set_linear_feedback(&mut self, kp: &[f64], kd: &[f64]) -> Result<()> {
        let n = self.stops.len();
        hand_check::check_len("linear feedback k_p", n, kp.len())?;
        hand_check::check_len("linear feedback k_d", n, kd.len())?;
        for (what, gains) in [("k_p", kp), ("k_d", kd)] {
            if let Some(i) = gains.iter().position(|g| !(g.is_finite() && *g >= 0.0)) {
                return Err(invalid(
                    format!("linear feedback {what} of coordinate {i}"),
                    format!("{} is not a finite value ≥ 0", gains[i]),
                )
                .into());
            }
        }
        self.feedback_kp.copy_from_slice(kp);
        self.feedback_kd.copy_from_slice(kd);
        Ok(())
    }

    /// Removes the linear feedback (K_p = K_d = 0).
    pub fn clear_linear_feedback(&mut self) {
        self.feedback_kp.fill(0.0);
        self.feedback_kd.fill(0.0);
    }

    /// The linear feedback (K_p, K_d) per coordinate.
    pub fn linear_feedback(&self) -> (&[f64], &[f64]) {
        (&self.feedback_kp, &self.feedback_kd)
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
        hand_check::check_len("model coordinates of the integrator", n, model.nq())?;
        check_slice("q", n, q)?;
        check_slice("qd", n, qd)?;
        check_slice("tau", n, tau)?;
        match self.kind {
            IntegratorKind::SemiImplicitEuler => {
                self.semi_implicit_euler(model, data, q, qd, tau, dt)?
            }
            IntegratorKind::Rk4 => self.rk4(model, data, q, qd, tau, dt)?,
            IntegratorKind::ImplicitVelocity => {
                self.implicit_velocity(model, data, q, qd, tau, dt)?
            }
        }
        self.stops.impact(model, data, q, qd)
    }

    /// One semi-implicit Euler step, velocity-level at the stops: Δq̇ =
    /// h q̈(qₙ, q̇ₙ) of the free dynamics, constrained by
    /// [`JointLimitStop::constrain_velocity`] with A = M where a coordinate
    /// on a stop would end the step moving outward; q and q̇ are written
    /// only once the solves succeeded.
    fn semi_implicit_euler(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        q: &mut [f64],
        qd: &mut [f64],
        tau: &[f64],
        dt: f64,
    ) -> Result<()> {
        let dv = &mut self.a_stages[0];
        dv.copy_from_slice(forward_dynamics(model, data, q, qd, tau)?);
        dv.iter_mut().for_each(|a| *a *= dt);
        if self.stops.velocity_violated(q, qd, dv) {
            crba(model, data, q)?;
            self.stops
                .constrain_velocity(model, &data.mass_matrix, q, qd, dv)?;
        }
        for i in 0..q.len() {
            qd[i] += dv[i];
            q[i] += dt * qd[i];
        }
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

    /// One implicit-in-velocity step (see [`Integrator`]);
    /// q and q̇ are written only once the solve succeeded.
    fn implicit_velocity(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        q: &mut [f64],
        qd: &mut [f64],
        tau: &[f64],
        dt: f64,
    ) -> Result<()> {
        let n = q.len();
        let [dv, rhs, _, _] = &mut self.a_stages;
        let (kp, kd) = (&self.feedback_kp, &self.feedback_kd);
        // rhs = h (τ + τ_p − C q̇ − G − h K_p q̇).
        rhs.copy_from_slice(tau);
        accumulate_passive_torques(model, qd, rhs);
        let bias = nonlinear_effects(model, data, q, qd)?;
        for i in 0..n {
            rhs[i] = dt * (rhs[i] - bias[i] - dt * kp[i] * qd[i]);
        }
        // A = M + h (D + K_d) + h² K_p, factorised once.
        crba(model, data, q)?;
        coordinate_damping(model, &mut self.damping);
        let a = &mut self.step_matrix;
        a.copy_from(&data.mass_matrix);
        for i in 0..n {
            a[(i, i)] += dt * (self.damping[i] + kd[i]) + dt * dt * kp[i];
        }
        factor_spd(
            model,
            "implicit step matrix M + h D + h² K",
            a,
            &mut self.step_factor,
        )?;
        dv.copy_from_slice(rhs);
        solve_factored(&self.step_factor, dv);
        if self.stops.velocity_violated(q, qd, dv) {
            self.stops.constrain_velocity(model, a, q, qd, dv)?;
        }
        for i in 0..n {
            qd[i] += dv[i];
            q[i] += dt * qd[i];
        }
        Ok(())
    }

    /// The inelastic impact of the joint stops after a step
    /// ([`JointLimitStop::impact`]): q ← clamp(q, lower, upper), and the
    /// outward velocities on the stops removed by the stop impulses (the
    /// kinetic-energy projection, which never adds energy).
    pub fn apply_stops(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        q: &mut [f64],
        qd: &mut [f64],
    ) -> Result<()> {
        self.stops.impact(model, data, q, qd)
    }
}

/// The viscous joint damping in coordinates, D = Sᵀ diag(b) S: diagonal,
/// Dᵢᵢ = Σ r_j² b_j over the joints j driven by coordinate i with ratio r_j,
/// written into `d` (length nq).
fn coordinate_damping(model: &Model, d: &mut [f64]) {
    d.fill(0.0);
    for joint in model.joints() {
        let r = joint.coupling.ratio;
        d[joint.coupling.coordinate] += r * r * joint.dynamics.damping;
    }
}
