//! The largest fixed step at which a PD-controlled hand stays stable, from
//! the linearised one-step map of the integrator.

use hand_kinematics::Model;
use nalgebra::{Complex, DMatrix, Schur};

use crate::error::{check_vector, DynamicsError, Result};
use crate::{crba, gravity, DynamicsData, IntegratorKind};
use hand_check::{check_non_negative, check_positive};

/// Slack of the stability test: a step h is stable when
/// ρ(Φ(h)) ≤ exp(`GROWTH_TOLERANCE` · r h), r the fastest closed-loop rate.
pub(crate) const GROWTH_TOLERANCE: f64 = 1e-6;

/// Finite-difference step (rad or m) of K_g = ∂G/∂q.
const GRAVITY_STEP: f64 = 1e-6;

/// The linearised PD-controlled plant at one rest posture, and its one-step
/// map Φ(h) for an integrator; its one-step maps and the stability test are below.
///
/// Not a hot path: [`PdStepStability::new`] and every
/// [`PdStepStability::spectral_radius`] allocate 2nq × 2nq matrices and
/// run a real Schur decomposition.
///
/// ```
/// use hand_dynamics::{DynamicsData, IntegratorKind, PdStepStability};
/// let model = hand_kinematics::builtin::seed_finger().unwrap();
/// let mut data = DynamicsData::new(&model);
/// let q = [0.0, 0.5, 0.5, 0.5];
/// let pd = PdStepStability::new(&model, &mut data, &q, 1.0, 0.01, IntegratorKind::Rk4).unwrap();
/// let h = pd.stable_step().unwrap();
/// assert!(pd.spectral_radius(0.9 * h).unwrap() < 1.0);
/// assert!(pd.spectral_radius(1.1 * h).unwrap() > 1.0);
/// ```
///
/// The controller is the one of [`crate::Simulator::run`] and the FMUs:
/// τₙ = k_p (q_ref − qₙ) − k_d q̇ₙ (+ a constant), evaluated once per step
/// and held over it (zero-order hold), with [`crate::Integrator::step`]
/// integrating the plant. (A gravity compensation G(qₙ), held as well, moves
/// K_g below from the plant into the held input; for gains well above
/// ‖K_g‖ the bound barely changes.) About a rest posture q (q̇ = 0) the plant is
///
/// M δq̈ = −K_g δq − B δq̇ + δτ,
///
/// M = M(q) the reduced mass matrix (armature included), K_g = ∂G/∂q the
/// gravity stiffness (central differences of [`crate::gravity()`], step
/// 10⁻⁶), B = Sᵀ diag(b) S the passive viscous damping; Coriolis terms vanish
/// at rest and Coulomb friction and the joint stops are left out (the
/// analysis holds away from the limits). With x = (δq, δq̇),
/// A = [[0, 1], [−M⁻¹K_g, −M⁻¹B]], E = [0; M⁻¹] and the held input
/// δτ = −K xₙ, K = [K_p, K_d] (diag(k_p), diag(k_d) for PD; the
/// linearised computed torque of [`HeldLaw::ComputedTorque`]), one step of
/// size h is xₙ₊₁ = Φ(h) xₙ (k_p 1, k_d 1 below stand for K_p, K_d):
///
/// - RK4 with τ held: Φ = R(hA) − h S(hA) E K, R(Z) = 1 + Z + Z²/2 + Z³/6 + Z⁴/24,
///   S(Z) = 1 + Z/2 + Z²/6 + Z³/24 (RK4 on ẋ = A x + E u with u constant);
/// - semi-implicit Euler, with P = M⁻¹(K_g + k_p 1), Q = M⁻¹(B + k_d 1):
///   Φ = [[1 − h² P, h (1 − h Q)], [−h P, 1 − h Q]].
/// - [`IntegratorKind::ImplicitVelocity`], with the gains passed to the
///   integrator as its linear feedback ([`crate::Integrator::set_linear_feedback`];
///   B, k_d and k_p implicit, K_g explicit): W = (1 + h Q + h² M⁻¹ k_p)⁻¹,
///   X = −h W P, Y = −h W (Q + h M⁻¹ k_p),
///   Φ = [[1 + h X, h (1 + Y)], [X, 1 + Y]] (backward Euler on the linear
///   loop: stable at every step when K_g = 0, so [`PdStepStability::stable_step`]
///   is then ∞).
///
/// The step is stable when the spectral radius ρ(Φ(h)) ≤ exp(ε r h), a
/// growth rate ln ρ / h of at most ε = 10⁻⁶ times the
/// closed loop's fastest rate r (see [`PdStepStability::rate`]); the
/// slack absorbs the eigensolver's rounding on eigenvalues of modulus 1
/// (k_p = 0 leaves one per coordinate). The eigenvalues are those of
/// T Φ T⁻¹ with T = diag(1, h 1), which has the same spectrum and entries of
/// order one.
///
/// Closed form without gravity and damping: M⁻¹ k_p and M⁻¹ k_d share
/// eigenvectors, and a mode of μ = 1/λ(M) has a = k_p μ, b = k_d μ. RK4
/// integrates the double integrator exactly, so the Jury conditions of the
/// sampled PD give h < 2 / (k_d μ_max) and h < 2 k_d / k_p: RK4 with the torque
/// held is stable for h < min(2 λ_min(M) / k_d, 2 k_d / k_p): the derivative
/// action must not over-correct the lightest mode within one step (rotor
/// armature raises λ_min(M)), and the step must stay below twice the PD's own
/// time constant k_d / k_p whatever the inertia. For semi-implicit Euler,
/// h b < 2 and a h² + 2 b h < 4 at μ_max. Both bounds
/// concern the held torque; the familiar |λ h| < 2.8 of RK4 applies to a
/// controller evaluated at every stage, which the library does not do.
#[derive(Debug, Clone)]
pub struct PdStepStability {
    kind: IntegratorKind,
    /// The loop, named in errors.
    subject: String,
    /// Whether the held torque has no feedback (K = 0).
    passive: bool,
    /// Whether the law is computed torque.
    computed_torque: bool,
    /// Gain matrices K_p, K_d of the held input δτ = −K_p δq − K_d δq̇ (n × n).
    kp: DMatrix<f64>,
    kd: DMatrix<f64>,
    /// A = [[0, 1], [−M⁻¹K_g, −M⁻¹B]] (2n × 2n).
    a: DMatrix<f64>,
    /// M⁻¹ (n × n).
    m_inv: DMatrix<f64>,
    /// M⁻¹ K_g and M⁻¹ B (n × n).
    m_inv_kg: DMatrix<f64>,
    m_inv_b: DMatrix<f64>,
}

/// The law whose held torque [`PdStepStability`] and [`check_explicit_step`]
/// linearise, with per-coordinate gains (length nq).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HeldLaw<'a> {
    /// No feedback: K_p = K_d = 0.
    Passive,
    /// PD τ = k_p (q_ref − q) − k_d q̇: K_p = diag(k_p), K_d = diag(k_d)
    /// (N·m/rad, N·m·s/rad).
    Pd {
        /// k_p per coordinate.
        kp: &'a [f64],
        /// k_d per coordinate.
        kd: &'a [f64],
    },
    /// Computed torque τ = M (k_p e + k_d ė) + C q̇ + G + B q̇ with G and the
    /// damping held as well: K_p = M diag(k_p) − K_g, K_d = M diag(k_d) − B
    /// (k_p in 1/s², k_d in 1/s), so that the continuous error obeys
    /// ë + k_d ė + k_p e = 0 and only the hold can destabilise it. For the
    /// explicit kinds (the implicit one does not take computed torque as its
    /// linear feedback).
    ComputedTorque {
        /// k_p per coordinate.
        kp: &'a [f64],
        /// k_d per coordinate.
        kd: &'a [f64],
    },
}

impl PdStepStability {
    /// Linearises `model` at the rest posture `q` under the PD gains `kp`
    /// (N·m/rad, same for every coordinate) and `kd` (N·m·s/rad) for the
    /// integrator `kind`: [`PdStepStability::for_law`] with [`HeldLaw::Pd`].
    ///
    /// Errors: q of wrong length or not finite; k_p or k_d negative or not
    /// finite; M not positive definite (`Singular`).
    pub fn new(
        model: &Model,
        data: &mut DynamicsData,
        q: &[f64],
        kp: f64,
        kd: f64,
        kind: IntegratorKind,
    ) -> Result<Self> {
        check_non_negative("proportional gain k_p", kp)?;
        check_non_negative("derivative gain k_d", kd)?;
        let n = model.nq();
        let (kp, kd) = (vec![kp; n], vec![kd; n]);
        Self::for_law(model, data, q, HeldLaw::Pd { kp: &kp, kd: &kd }, kind)
    }

    /// Linearises `model` at the rest posture `q` under the held torque of
    /// `law` for the integrator `kind`.
    ///
    /// Errors: q or a gain of wrong length or not finite, a gain negative;
    /// M not positive definite (`Singular`).
    pub fn for_law(
        model: &Model,
        data: &mut DynamicsData,
        q: &[f64],
        law: HeldLaw<'_>,
        kind: IntegratorKind,
    ) -> Result<Self> {
        check_vector(model, "q", q)?;
        let n = model.nq();
        for gains in match law {
            HeldLaw::Passive => vec![],
            HeldLaw::Pd { kp, kd } | HeldLaw::ComputedTorque { kp, kd } => vec![kp, kd],
        } {
            check_vector(model, "gain", gains)?;
            for g in gains {
                check_non_negative("gain", *g)?;
            }
        }
        let m = crba(model, data, q)?.clone();
        let m_inv = m
            .clone()
            .cholesky()
            .ok_or_else(|| {
                DynamicsError::Singular(format!("the mass matrix of `{}` at q", model.name))
            })?
            .inverse();
        let mut kg = DMatrix::zeros(n, n);
        let mut shifted = q.to_vec();
        for i in 0..n {
            shifted[i] = q[i] + GRAVITY_STEP;
            let plus = gravity(model, data, &shifted)?.to_vec();
            shifted[i] = q[i] - GRAVITY_STEP;
            let minus = gravity(model, data, &shifted)?;
            for r in 0..n {
                kg[(r, i)] = (plus[r] - minus[r]) / (2.0 * GRAVITY_STEP);
            }
            shifted[i] = q[i];
        }
        let mut b = DMatrix::zeros(n, n);
        for joint in model.joints() {
            let c = joint.coupling.coordinate;
            b[(c, c)] += joint.coupling.ratio * joint.coupling.ratio * joint.dynamics.damping;
        }
        let diag = |v: &[f64]| DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(v));
        let (kp_m, kd_m, subject, passive) = match law {
            HeldLaw::Passive => (
                DMatrix::zeros(n, n),
                DMatrix::zeros(n, n),
                "the hand without feedback (its torque held over each step)".to_string(),
                true,
            ),
            HeldLaw::Pd { kp, kd } => (
                diag(kp),
                diag(kd),
                format!(
                    "PD with k_p = {} and k_d = {}",
                    gains_text(kp),
                    gains_text(kd)
                ),
                kp.iter().chain(kd).all(|g| *g == 0.0),
            ),
            HeldLaw::ComputedTorque { kp, kd } => (
                &m * diag(kp) - &kg,
                &m * diag(kd) - &b,
                format!(
                    "computed torque with k_p = {} 1/s² and k_d = {} 1/s (its error dynamics \
                     under the torque held over each step)",
                    gains_text(kp),
                    gains_text(kd)
                ),
                false,
            ),
        };
        let m_inv_kg = &m_inv * kg;
        let m_inv_b = &m_inv * b;
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
        }
        a.view_mut((n, 0), (n, n)).copy_from(&(-&m_inv_kg));
        a.view_mut((n, n), (n, n)).copy_from(&(-&m_inv_b));
        Ok(Self {
            kind,
            subject,
            passive,
            computed_torque: matches!(law, HeldLaw::ComputedTorque { .. }),
            kp: kp_m,
            kd: kd_m,
            a,
            m_inv,
            m_inv_kg,
            m_inv_b,
        })
    }

    /// The largest real part of the eigenvalues of the continuous closed
    /// loop A − E K (1/s): > 0 when no step can be stable.
    fn continuous_growth(&self) -> Result<f64> {
        let n = self.m_inv.nrows();
        let mut closed = self.a.clone();
        let mut lower_left = closed.view_mut((n, 0), (n, n));
        lower_left -= &self.m_inv * &self.kp;
        let mut lower_right = closed.view_mut((n, n), (n, n));
        lower_right -= &self.m_inv * &self.kd;
        Ok(eigenvalues(closed, "the closed loop A − E K")?
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max))
    }

    /// The one-step map Φ(h) (2nq × 2nq) of the type documentation.
    pub fn step_map(&self, h: f64) -> DMatrix<f64> {
        let n = self.m_inv.nrows();
        let eye = DMatrix::<f64>::identity(n, n);
        let p = &self.m_inv_kg + &self.m_inv * &self.kp;
        let q = &self.m_inv_b + &self.m_inv * &self.kd;
        match self.kind {
            IntegratorKind::ImplicitVelocity => {
                // With the gains passed as the integrator's linear feedback:
                // W = (1 + h Q + h² M⁻¹ k_p)⁻¹, X = −h W P,
                // Y = −h W (Q + h M⁻¹ k_p); q̇' = X q + (1 + Y) q̇, q' = q + h q̇'.
                let mkp = &self.m_inv * &self.kp;
                let w = (&eye + &q * h + &mkp * (h * h))
                    .try_inverse()
                    .unwrap_or_else(|| DMatrix::from_element(n, n, f64::NAN));
                let x = &w * &p * -h;
                let y = &w * (&q + &mkp * h) * -h;
                let mut phi = DMatrix::zeros(2 * n, 2 * n);
                phi.view_mut((0, 0), (n, n)).copy_from(&(&eye + &x * h));
                phi.view_mut((0, n), (n, n)).copy_from(&((&eye + &y) * h));
                phi.view_mut((n, 0), (n, n)).copy_from(&x);
                phi.view_mut((n, n), (n, n)).copy_from(&(&eye + &y));
                phi
            }
            IntegratorKind::SemiImplicitEuler => {
                let mut phi = DMatrix::zeros(2 * n, 2 * n);
                let damped = &eye - &q * h;
                phi.view_mut((0, 0), (n, n))
                    .copy_from(&(&eye - &p * (h * h)));
                phi.view_mut((0, n), (n, n)).copy_from(&(&damped * h));
                phi.view_mut((n, 0), (n, n)).copy_from(&(&p * -h));
                phi.view_mut((n, n), (n, n)).copy_from(&damped);
                phi
            }
            IntegratorKind::Rk4 => {
                let z = &self.a * h;
                let eye2 = DMatrix::<f64>::identity(2 * n, 2 * n);
                // Horner: R = 1 + Z (1 + Z/2 (1 + Z/3 (1 + Z/4))),
                // S = 1 + Z/2 (1 + Z/3 (1 + Z/4)).
                let s3 = &eye2 + &z * 0.25;
                let s2 = &eye2 + &z * &s3 * (1.0 / 3.0);
                let s = &eye2 + &z * &s2 * 0.5;
                let r = &eye2 + &z * &s;
                // E K = [0, 0; M⁻¹ k_p, M⁻¹ k_d].
                let mut ek = DMatrix::zeros(2 * n, 2 * n);
                ek.view_mut((n, 0), (n, n))
                    .copy_from(&(&self.m_inv * &self.kp));
                ek.view_mut((n, n), (n, n))
                    .copy_from(&(&self.m_inv * &self.kd));
                r - s * ek * h
            }
        }
    }

    /// ρ(Φ(h)), the largest modulus of the eigenvalues of the one-step map.
    /// Errors: h not finite and > 0; the Schur iteration not converging.
    pub fn spectral_radius(&self, h: f64) -> Result<f64> {
        check_positive("step h", h)?;
        let n = self.m_inv.nrows();
        let mut phi = self.step_map(h);
        // T Φ T⁻¹, T = diag(1, h 1): same eigenvalues, entries of order one.
        phi.view_mut((0, n), (n, n)).scale_mut(1.0 / h);
        phi.view_mut((n, 0), (n, n)).scale_mut(h);
        spectral_radius(phi, "the one-step map Φ(h)")
    }

    /// The fastest rate r = max(√ρ(M⁻¹(k_p + K_g)), ρ(M⁻¹(k_d + B))) of the
    /// linearised closed loop (1/s), the scale of [`PdStepStability::stable_step`].
    pub fn rate(&self) -> Result<f64> {
        let stiffness =
            spectral_radius(&self.m_inv_kg + &self.m_inv * &self.kp, "M⁻¹ (K_g + K_p)")?;
        let damping = spectral_radius(&self.m_inv_b + &self.m_inv * &self.kd, "M⁻¹ (B + K_d)")?;
        Ok(stiffness.sqrt().max(damping))
    }

    /// The largest step h* such that every h ∈ (0, h*] is stable
    /// (ρ(Φ(h)) ≤ exp(10⁻⁶ · r h)), to a relative 10⁻⁶.
    ///
    /// Search: with the rate r of [`PdStepStability::rate`], h grows by 2 % from 10⁻³/r until the first unstable step (an
    /// unstable window narrower than 2 % could be missed), then bisection.
    /// `f64::INFINITY` when r = 0 (free double integrator, which RK4 and
    /// Euler keep marginally stable at any step) or no step up to 10⁴/r is
    /// unstable.
    ///
    /// Errors (`Unsupported`, naming the gains and the reason) when even
    /// h = 10⁻³/r is unstable: the continuous closed loop A − E K has an
    /// eigenvalue of positive real part (gravity stiffer than k_p), or the
    /// held torque is (k_d = 0 < k_p: a held P controller on a double
    /// integrator is unstable at every step).
    pub fn stable_step(&self) -> Result<f64> {
        let rate = self.rate()?;
        if rate == 0.0 {
            return Ok(f64::INFINITY);
        }
        let stable = |h: f64| -> Result<bool> {
            Ok(self.spectral_radius(h)? <= (GROWTH_TOLERANCE * rate * h).exp())
        };
        let mut low = 1e-3 / rate;
        if !stable(low)? {
            let passive = self.passive;
            let why = match (self.continuous_growth()? > GROWTH_TOLERANCE * rate, passive) {
                (true, true) => {
                    "the hand's own dynamics are unstable at q (gravity turns it away \
                     from q: ∂G/∂q is not positive semi-definite)"
                }
                (true, false) => {
                    "the continuous closed loop itself is unstable at q (the gravity \
                     stiffness ∂G/∂q overcomes k_p)"
                }
                (false, true) => "the torque held over each step destabilises the hand",
                (false, false) if self.computed_torque => {
                    "the torque held over each step destabilises the loop (k_d too small for \
                     the step, or its cancellation of the joint damping b q̇, held while the \
                     damping acts within the step: b h / M too large on a light link)"
                }
                (false, false) => {
                    "the torque held over each step destabilises the loop (k_d too small \
                     for the step, or the lightest mode too light for k_d)"
                }
            };
            let subject = if passive {
                "the hand without feedback (its torque held over each step)"
            } else {
                &self.subject
            };
            return Err(DynamicsError::Unsupported(format!(
                "{subject} under {:?}: unstable at every step \
                 (ρ(Φ) > 1 already at h = {low:e} s): {why}",
                self.kind
            )));
        }
        let mut high = low * 1.02;
        while stable(high)? {
            if high > 1e4 / rate {
                return Ok(f64::INFINITY);
            }
            low = high;
            high *= 1.02;
        }
        while high - low > 1e-6 * low {
            let mid = 0.5 * (low + high);
            if stable(mid)? {
                low = mid;
            } else {
                high = mid;
            }
        }
        Ok(low)
    }
}

/// The largest stable step of the PD-controlled `model` at the rest posture
/// `q` for the gains `kp`, `kd` and the integrator `kind`:
/// [`PdStepStability::new`] then [`PdStepStability::stable_step`].
pub fn stable_step(
    model: &Model,
    data: &mut DynamicsData,
    q: &[f64],
    kp: f64,
    kd: f64,
    kind: IntegratorKind,
) -> Result<f64> {
    PdStepStability::new(model, data, q, kp, kd, kind)?.stable_step()
}

/// What the stable-step bound says of an explicit step (see
/// [`check_explicit_step`]).
#[derive(Debug, Clone, PartialEq)]
pub enum StepCheck {
    /// The step is at or below the bound.
    Stable,
    /// The step `dt` must be split into `substeps` ≥ 2 equal sub-steps to
    /// get below the bound `bound` (s).
    Split {
        /// The stable-step bound h* (s).
        bound: f64,
        /// k = ⌈dt / h*⌉.
        substeps: usize,
    },
    /// No step is stable although the continuous loop is: the torque held
    /// over each step destabilises it (the reason). A simulation at any
    /// step diverges numerically.
    Unstable(String),
    /// No bound could be computed (the reason): the continuous loop itself
    /// is unstable at the posture (a hand that falls under gravity), or the
    /// analysis failed.
    Unknown(String),
}

/// The most sub-steps [`check_explicit_step`] splits a step into.
pub const MAX_SUBSTEPS: f64 = 1e7;

/// The stable-step check of an explicit `kind` at step `dt`: the bound h*
/// of [`PdStepStability::stable_step`] at the posture `q0` under the held
/// torque of `law`, and k = ⌈dt / h*⌉ sub-steps when dt > h*.
/// No stable step for a stable continuous loop is [`StepCheck::Unstable`];
/// a failing analysis or an unstable continuous loop is
/// [`StepCheck::Unknown`]; neither is an error. Errors
/// (`Unsupported`, saying to use the implicit integrator) when more than
/// [`MAX_SUBSTEPS`] sub-steps would be needed. The CLI's `simulate` and
/// `fmu build` and hand-fmu's `Settings::fit_explicit_step` share it.
pub fn check_explicit_step(
    model: &Model,
    q0: &[f64],
    law: HeldLaw<'_>,
    kind: IntegratorKind,
    dt: f64,
) -> Result<StepCheck> {
    let mut data = DynamicsData::new(model);
    let map = match PdStepStability::for_law(model, &mut data, q0, law, kind) {
        Ok(map) => map,
        Err(e) => return Ok(StepCheck::Unknown(e.to_string())),
    };
    match map.stable_step() {
        Ok(bound) if dt > bound => {
            let substeps = (dt / bound).ceil();
            if substeps > MAX_SUBSTEPS {
                return Err(DynamicsError::Unsupported(format!(
                    "{dt} s is {substeps:e} times the stable step {bound:e} s of {}; \
                     use the implicit integrator",
                    kind.label()
                )));
            }
            Ok(StepCheck::Split {
                bound,
                substeps: substeps as usize,
            })
        }
        Ok(_) => Ok(StepCheck::Stable),
        Err(e) => {
            let continuous_stable = map
                .rate()
                .and_then(|r| Ok(map.continuous_growth()? <= GROWTH_TOLERANCE * r));
            match continuous_stable {
                Ok(true) => Ok(StepCheck::Unstable(e.to_string())),
                _ => Ok(StepCheck::Unknown(e.to_string())),
            }
        }
    }
}

/// Gains as one number when all equal, else `[a, b, …]`.
fn gains_text(g: &[f64]) -> String {
    match g.first() {
        Some(first) if g.iter().all(|x| x == first) => format!("{first}"),
        _ => format!("{g:?}"),
    }
}

/// Largest eigenvalue modulus of `m`, by a real Schur decomposition after
/// Parlett–Reinsch balancing (a diagonal similarity by powers of 2 that
/// evens out row and column norms; the spectrum is unchanged). nalgebra's
/// double-shift QR has no exceptional shifts and can stall on very regular
/// matrices (a PD loop on five identical fingers, with repeated
/// eigenvalues); it is then retried on Qᵀ m Q, Q orthogonal from fixed
/// pseudo-random numbers (same spectrum), with a deflation tolerance growing
/// from 10⁻¹³ to 10⁻¹⁰ (relative to the neighbouring diagonal entries).
fn spectral_radius(m: DMatrix<f64>, what: &str) -> Result<f64> {
    Ok(eigenvalues(m, what)?
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max))
}

/// The eigenvalues of `m`, as for [`spectral_radius`].
fn eigenvalues(mut m: DMatrix<f64>, what: &str) -> Result<Vec<Complex<f64>>> {
    balance(&mut m);
    let n = m.nrows();
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    for eps in [1e-13, 1e-12, 1e-11, 1e-10] {
        if let Some(schur) = Schur::try_new(m.clone(), eps, 20_000) {
            return Ok(schur.complex_eigenvalues().iter().copied().collect());
        }
        let random = DMatrix::from_fn(n, n, |_, _| {
            // SplitMix64, mapped to [-1, 1).
            seed = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = seed;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        });
        let q = random.qr().q();
        m = q.transpose() * m * &q;
    }
    Err(DynamicsError::Unsupported(format!(
        "the eigenvalues of {what} did not converge"
    )))
}

/// Parlett–Reinsch balancing in place: D m D⁻¹ with D diagonal, powers of 2.
fn balance(m: &mut DMatrix<f64>) {
    let n = m.nrows();
    let mut converged = false;
    while !converged {
        converged = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in (0..n).filter(|&j| j != i) {
                c += m[(j, i)].abs();
                r += m[(i, j)].abs();
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let total = c + r;
            let mut f = 1.0;
            while c < r / 2.0 {
                c *= 2.0;
                r /= 2.0;
                f *= 2.0;
            }
            while c >= r * 2.0 {
                c /= 2.0;
                r *= 2.0;
                f /= 2.0;
            }
            if (c + r) < 0.95 * total {
                converged = false;
                m.column_mut(i).scale_mut(f);
                m.row_mut(i).scale_mut(1.0 / f);
            }
        }
    }
}
