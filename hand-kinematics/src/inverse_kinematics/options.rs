//! Settings and outcome of an IK solve.

use crate::error::{KinematicsError, Result};
use hand_check::InputError;

/// Settings of [`crate::IkSolver::solve`] (Levenberg–Marquardt with joint limits).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct IkOptions {
    /// Largest number of trial steps (each one forward-kinematics evaluation;
    /// rejected steps count too). 0 only evaluates the start.
    pub max_iterations: usize,
    /// Converged when every weighted target's position error ‖p* − p‖ is at
    /// most this (m).
    pub position_tolerance: f64,
    /// … and every weighted full-pose target's orientation error
    /// ‖log(R* Rᵀ)‖ is at most this (rad).
    pub orientation_tolerance: f64,
    /// Initial damping τ, relative to the normal matrix: μ₀ = τ · maxᵢ Aᵢᵢ
    /// (Madsen–Nielsen). μ then adapts with the gain ratio ρ of each step:
    /// accepted (the weighted cost fell) μ ← μ · max(1/3, 1 − (2ρ − 1)³),
    /// rejected μ ← μ · ν, ν ← 2ν.
    pub initial_damping: f64,
    /// Largest Euclidean norm of one step Δq (rad for revolute, m for
    /// prismatic coordinates; longer steps are scaled down).
    pub max_step: f64,
    /// s, metres per radian: the orientation error enters the cost as
    /// s · ‖log(R* Rᵀ)‖, so that 1 rad of orientation error costs as much as
    /// s metres of position error. Mixing units needs such a scale; the
    /// default 0.05 m/rad is a finger length.
    pub orientation_weight: f64,
    /// Stop as stationary (a local minimum of a target that cannot be reached)
    /// when ‖g‖ ≤ this · √(tr(A) · 2C): g = Ĵᵀr̂ is the projected gradient,
    /// A = ĴᵀĴ and 2C = ‖r̂‖², so the ratio is the cosine between the weighted
    /// residual and the directions the joints can move the targets in (unit-free).
    pub gradient_tolerance: f64,
    /// How many times a solve that stops short of the targets with
    /// coordinates on their limits restarts with those coordinates moved
    /// min(k · max_step / 10, half their range) into the box at the k-th
    /// restart. The better result is kept, so an escape never makes a solve
    /// worse; the restarts share the [`IkOptions::max_iterations`] budget.
    pub limit_escapes: usize,
}

impl Default for IkOptions {
    fn default() -> Self {
        Self {
            max_iterations: 100,
            position_tolerance: 1e-9,
            orientation_tolerance: 1e-8,
            initial_damping: 1e-3,
            max_step: 0.5,
            orientation_weight: 0.05,
            gradient_tolerance: 1e-12,
            limit_escapes: 2,
        }
    }
}

impl IkOptions {
    /// Checks every setting: finite, tolerances ≥ 0, damping and step > 0.
    pub fn validate(&self) -> Result<()> {
        let nonneg = [
            ("IK position_tolerance", self.position_tolerance),
            ("IK orientation_tolerance", self.orientation_tolerance),
            ("IK orientation_weight", self.orientation_weight),
            ("IK gradient_tolerance", self.gradient_tolerance),
        ];
        for (what, v) in nonneg {
            if !(v.is_finite() && v >= 0.0) {
                return Err(KinematicsError::Input(InputError::InvalidParameter {
                    what: what.into(),
                    reason: format!("{v} must be finite and ≥ 0"),
                }));
            }
        }
        let positive = [
            ("IK initial_damping", self.initial_damping),
            ("IK max_step", self.max_step),
        ];
        for (what, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(KinematicsError::Input(InputError::InvalidParameter {
                    what: what.into(),
                    reason: format!("{v} must be finite and > 0"),
                }));
            }
        }
        Ok(())
    }
}

/// Outcome of an IK solve. The errors and costs cover the targets of
/// positive weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkReport {
    /// Every weighted target is within the tolerances.
    pub converged: bool,
    /// Trial steps taken (accepted and rejected).
    pub iterations: usize,
    /// Weighted cost C = ½ Σ w (‖p* − p‖² + s² ‖log(R* Rᵀ)‖²) at the result.
    pub cost: f64,
    /// The same cost at the (limit-clamped) start; `cost ≤ initial_cost` always.
    pub initial_cost: f64,
    /// Largest position error ‖p* − p‖ at the result (m).
    pub max_position_error: f64,
    /// Largest orientation error ‖log(R* Rᵀ)‖ of full-pose targets (rad).
    pub max_orientation_error: f64,
}
