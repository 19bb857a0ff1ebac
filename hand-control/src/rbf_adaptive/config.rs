//! Gains and settings of the RBF adaptive controller, and the defaults
//! derived from a nominal model.

use hand_dynamics::DynamicsData;
use hand_kinematics::Model;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::task::{largest_eigenvalue, Task};
use super::{check_gain_set, check_posture_gains};
use crate::error::{check_non_negative, check_positive, invalid, Result};

/// The robust term k_s s(r) of the law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RobustTerm {
    /// s(r) = sgn(r) per component (the paper): exact convergence in
    /// continuous time for k_s ≥ ‖E‖, chattering at the sample rate.
    Sign,
    /// s(r) = sat(r/φ) per component with boundary layer φ > 0 (task
    /// velocity units, m/s or rad/s): smooth torque, |r| ends within ≈ φ.
    Saturation(f64),
}

/// Gains of one finger; units are those of its task (m, N for a tip task;
/// rad, N·m for a joint task).
#[derive(Debug, Clone, PartialEq)]
pub struct RbfFingerGains {
    /// Finger name.
    pub finger: String,
    /// Λ = λ·1 (1/s), > 0.
    pub lambda: f64,
    /// K = k·1 (N·s/m or N·m·s/rad), > 0.
    pub k: f64,
    /// Robust gain k_s (N or N·m), ≥ 0.
    pub ks: f64,
    /// Adaptation gain Γ_D of the D_x network, ≥ 0.
    pub gamma_d: f64,
    /// Adaptation gain Γ_C of the C_x network, ≥ 0.
    pub gamma_c: f64,
    /// Adaptation gain Γ_G of the G_x network, ≥ 0.
    pub gamma_g: f64,
}

/// How the bases are built (RPCL on samples of the finger).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct RbfBasisConfig {
    /// Postures sampled uniformly inside the finger's limits (≥ 2 × units).
    pub posture_samples: usize,
    /// States (q, q̇) sampled for the C_x basis (≥ 2 × units).
    pub state_samples: usize,
    /// Initial RPCL units of the posture basis ξ(q).
    pub posture_units: usize,
    /// Initial RPCL units of the state basis ζ(q, q̇).
    pub state_units: usize,
    /// Velocities sampled in ±`velocity_range` (rad/s or m/s) per coordinate.
    pub velocity_range: f64,
    /// Width overlap factor κ (RPCL widths × κ), > 0.
    pub overlap: f64,
    /// Fraction of each coordinate range left out at both ends, in [0, 0.5).
    pub margin: f64,
    /// Seed of the samples and of RPCL.
    pub seed: u64,
}

impl Default for RbfBasisConfig {
    fn default() -> Self {
        Self {
            posture_samples: 400,
            state_samples: 800,
            posture_units: 20,
            state_units: 24,
            velocity_range: 3.0,
            overlap: 3.0,
            margin: 0.02,
            seed: 0,
        }
    }
}

/// Settings of an [`RbfAdaptive`](super::RbfAdaptive).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct RbfAdaptiveConfig {
    /// The controlled fingers and their gains.
    pub fingers: Vec<RbfFingerGains>,
    /// sgn or sat(r/φ).
    pub robust: RobustTerm,
    /// σ of the σ-modification Ŵ̇ = Γ (Φ − σ Ŵ), ≥ 0: each network leaks
    /// at the rate σ Γ (1/s).
    pub sigma: f64,
    /// Projection radius of each network as a multiple of the nominal
    /// term's size Y_max √(outputs × units) (> 0, +∞: no projection).
    pub weight_bound: f64,
    /// Online adaptation on (true) or the weights frozen.
    pub adapt: bool,
    /// Start from the least-squares fit of the nominal D_x, C_x, G_x
    /// (true) or from zero weights.
    pub initial_fit: bool,
    /// Posture stiffness K_n per coordinate (N·m/rad), ≥ 0: null space of
    /// redundant fingers and coordinates of uncontrolled fingers.
    pub null_stiffness: Vec<f64>,
    /// Posture damping D_n per coordinate (N·m·s/rad), ≥ 0.
    pub null_damping: Vec<f64>,
    /// Bases.
    pub basis: RbfBasisConfig,
}

impl RbfAdaptiveConfig {
    /// Every finger of `model` under the law with gains scaled by its
    /// nominal task inertia D̄ (the median over 16 seeded postures of
    /// λ_max(D_x)) and the bandwidth ω (rad/s, finite > 0):
    ///
    /// - λ = ω, k = 2 ω D̄ (with the model cancelled, r decays at ≈ 2ω and e
    ///   at ω; without it the K r term alone is a PD of natural frequency
    ///   √2 ω);
    /// - k_s = 0.1 ω² D̄ ℓ with the task length scale ℓ = 5 mm (tip) or
    ///   0.05 rad (joint): the K Λ e force at e = ℓ/20;
    /// - Γ_G = ω² D̄ / 2 (the G network acts like an integral term of
    ///   bandwidth ≈ ω/4), Γ_C = Γ_G / v², Γ_D = Γ_G / a² with v = 10 ℓ/s and
    ///   a = 100 ℓ/s² (the scales of ẋ_r and ẍ_r in a finger move);
    /// - σ = 10⁻³, weight bound 100 (a plant up to ≈ 100 × the nominal terms: a 150 g payload on a 10 g distal link), sgn robust term, zero
    ///   initial weights, adaptation on;
    /// - posture gains K_n,i = (ω/2)² M_ii, D_n,i = ω M_ii at the neutral
    ///   posture.
    pub fn for_model(model: &Model, omega: f64) -> Result<Self> {
        check_positive("RBF bandwidth omega", omega)?;
        let mut data = DynamicsData::new(model);
        let mut fingers = Vec::new();
        for (index, f) in model.fingers().iter().enumerate() {
            let mut task = Task::new(model, index)?;
            let k = f.coordinates.len();
            let m = task.rows(k);
            let scale = nominal_inertia(model, &mut data, &mut task, &f.coordinates, m)
                .ok_or_else(|| {
                    invalid(
                        format!("RBF finger `{}`", f.name),
                        "the nominal task inertia is singular at every sampled posture",
                    )
                })?;
            let length = if matches!(task, Task::Tip(_)) {
                0.005
            } else {
                0.05
            };
            let gamma_g = 0.5 * omega * omega * scale;
            fingers.push(RbfFingerGains {
                finger: f.name.clone(),
                lambda: omega,
                k: 2.0 * omega * scale,
                ks: 0.1 * omega * omega * scale * length,
                gamma_d: gamma_g / (100.0 * length).powi(2),
                gamma_c: gamma_g / (10.0 * length).powi(2),
                gamma_g,
            });
        }
        let mass = hand_dynamics::crba(model, &mut data, model.neutral().as_slice())?;
        let diag: Vec<f64> = (0..model.nq()).map(|i| mass[(i, i)]).collect();
        Ok(Self {
            fingers,
            robust: RobustTerm::Sign,
            sigma: 1e-3,
            weight_bound: 100.0,
            adapt: true,
            initial_fit: false,
            null_stiffness: diag.iter().map(|m| 0.25 * omega * omega * m).collect(),
            null_damping: diag.iter().map(|m| omega * m).collect(),
            basis: RbfBasisConfig::default(),
        })
    }

    /// Keeps only the named fingers (the others get the posture term);
    /// errors name a finger that is not in the list.
    pub fn only(mut self, fingers: &[&str]) -> Result<Self> {
        for name in fingers {
            if !self.fingers.iter().any(|g| g.finger == *name) {
                return Err(invalid(
                    format!("RBF finger `{name}`"),
                    "not among the configured fingers",
                )
                .into());
            }
        }
        self.fingers
            .retain(|g| fingers.contains(&g.finger.as_str()));
        Ok(self)
    }

    /// Checks every gain and setting; errors name it.
    pub fn validate(&self, model: &Model) -> Result<()> {
        for (i, gains) in self.fingers.iter().enumerate() {
            check_gain_set(gains)?;
            if self.fingers[..i].iter().any(|g| g.finger == gains.finger) {
                return Err(
                    invalid(format!("RBF finger `{}`", gains.finger), "listed twice").into(),
                );
            }
        }
        if let RobustTerm::Saturation(phi) = self.robust {
            check_positive("RBF boundary layer phi", phi)?;
        }
        check_non_negative("RBF sigma", self.sigma)?;
        if self.weight_bound.is_nan() || self.weight_bound <= 0.0 {
            return Err(invalid(
                "RBF weight_bound",
                format!(
                    "{} is not > 0 (use +∞ for no projection)",
                    self.weight_bound
                ),
            )
            .into());
        }
        check_posture_gains(model, &self.null_stiffness, &self.null_damping)?;
        let b = &self.basis;
        for (what, units, samples) in [
            ("posture", b.posture_units, b.posture_samples),
            ("state", b.state_units, b.state_samples),
        ] {
            if units == 0 {
                return Err(invalid(format!("RBF {what}_units"), "must be at least 1").into());
            }
            if samples < 2 * units {
                return Err(invalid(
                    format!("RBF {what}_samples"),
                    format!("{samples} is fewer than 2 × {units} units"),
                )
                .into());
            }
        }
        check_positive("RBF velocity_range", b.velocity_range)?;
        check_positive("RBF overlap", b.overlap)?;
        if !(b.margin >= 0.0 && b.margin < 0.5) {
            return Err(invalid("RBF margin", format!("{} is not in [0, 0.5)", b.margin)).into());
        }
        Ok(())
    }
}

/// Median over 16 seeded postures of λ_max(D_x); None when all are singular.
fn nominal_inertia(
    model: &Model,
    data: &mut DynamicsData,
    task: &mut Task,
    coords: &[usize],
    m: usize,
) -> Option<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut q = model.neutral().as_slice().to_vec();
    let qd = vec![0.0; model.nq()];
    let (mut d, mut c, mut g) = (vec![0.0; m * m], vec![0.0; m * m], vec![0.0; m]);
    let mut values = Vec::new();
    for _ in 0..16 {
        for &a in coords {
            let limits = model.coordinates()[a].limits;
            let (lo, hi) = (limits.lower.max(-1.5), limits.upper.min(1.5));
            q[a] = lo + (hi - lo) * rng.random_range(0.2..0.8);
        }
        if task
            .nominal(model, data, coords, &q, &qd, (&mut d, &mut c, &mut g))
            .is_ok()
        {
            values.push(largest_eigenvalue(&d, m));
        }
    }
    if values.is_empty() {
        return None;
    }
    values.sort_by(|a, b| a.total_cmp(b));
    Some(values[values.len() / 2])
}
