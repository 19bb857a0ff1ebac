//! Backtracking line search with cubic/quadratic interpolation, in the
//! manner of MATLAB's `srchbac` (Dennis & Schnabel, *Numerical Methods for
//! Unconstrained Optimization*, 1983, algorithm A6.3.1mod).

use hand_check::InputError;
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use crate::error::{NnError, Result};
use crate::objective::Objective;

/// Parameters of [`backtracking`]; the defaults are `srchbac`'s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct LineSearchOptions {
    /// Armijo (sufficient decrease) constant α: accept λ when
    /// φ(λ) ≤ φ(0) + α λ φ′(0). Default 0.001.
    pub alpha: f64,
    /// Curvature constant β (α < β < 1): a full first step that already
    /// satisfies Armijo is extended (doubled) while φ′(λ) < β φ′(0).
    /// Default 0.1 (`srchbac`). With quasi-Newton directions 0.1 extends
    /// most unit steps; the EMG protocols use 0.9, the curvature constant
    /// of scipy's L-BFGS-B line search
    /// ([`crate::TrainerConfig::emg_force`]).
    pub beta: f64,
    /// Lower bound on the backtracking factor: λ_new ≥ low_lim · λ. Default 0.1.
    pub low_lim: f64,
    /// Upper bound on the backtracking factor: λ_new ≤ up_lim · λ. Default 0.5.
    pub up_lim: f64,
    /// Largest step length ‖λ d‖ (the first trial is λ = min(1, max_step/‖d‖)).
    /// Default 100.
    pub max_step: f64,
    /// Smallest step length ‖λ d‖ tried while backtracking; below it the
    /// search fails. Default 1e-6.
    pub min_step: f64,
    /// Largest number of objective evaluations in one search. Default 50.
    pub max_evaluations: usize,
}

impl Default for LineSearchOptions {
    fn default() -> Self {
        Self {
            alpha: 1e-3,
            beta: 0.1,
            low_lim: 0.1,
            up_lim: 0.5,
            max_step: 100.0,
            min_step: 1e-6,
            max_evaluations: 50,
        }
    }
}

impl LineSearchOptions {
    /// Checks 0 < α < β < 1, 0 < low_lim ≤ up_lim < 1, 0 < min_step ≤
    /// max_step, max_evaluations ≥ 1.
    pub fn validate(&self) -> Result<()> {
        let bad = |what: &str, reason: &str| {
            Err(NnError::Input(InputError::InvalidParameter {
                what: format!("line search {what}"),
                reason: reason.into(),
            }))
        };
        if !(self.alpha > 0.0 && self.alpha < self.beta && self.beta < 1.0) {
            return bad("alpha/beta", "need 0 < alpha < beta < 1");
        }
        if !(self.low_lim > 0.0 && self.low_lim <= self.up_lim && self.up_lim < 1.0) {
            return bad("low_lim/up_lim", "need 0 < low_lim <= up_lim < 1");
        }
        if !(self.min_step > 0.0 && self.min_step <= self.max_step && self.max_step.is_finite()) {
            return bad("min_step/max_step", "need 0 < min_step <= max_step < inf");
        }
        if self.max_evaluations == 0 {
            return bad("max_evaluations", "must be at least 1");
        }
        Ok(())
    }
}

/// The accepted point of a successful [`backtracking`] search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineSearchOutcome {
    /// The accepted step factor λ (the new point is x + λ d).
    pub step: f64,
    /// φ(λ) = C(x + λ d).
    pub cost: f64,
    /// Objective evaluations spent.
    pub evaluations: usize,
}

/// Searches along the descent direction `d` from `x` (cost `f0`, slope
/// φ′(0) = ∇C(x)·d = `slope` < 0) for a step λ with the Armijo decrease
/// φ(λ) ≤ φ(0) + α λ φ′(0), writing the accepted point into `x_new` and its
/// gradient into `g_new`.
///
/// 1. λ = min(1, max_step/‖d‖).
/// 2. If Armijo holds at that first λ but the slope is still steep,
///    φ′(λ) < β φ′(0), λ is doubled (up to the bound) while Armijo keeps
///    holding and the slope stays steep; the last Armijo point is accepted.
///    The doubled trials are evaluated into `x_trial`/`g_trial` and swapped
///    in when accepted, so returning to the last Armijo point after a failed
///    doubling costs no evaluation.
/// 3. Otherwise λ is reduced: first by the minimiser of the quadratic through
///    φ(0), φ′(0), φ(λ), λ_q = −φ′(0) λ² / (2 (φ(λ) − φ(0) − φ′(0) λ)); then by
///    the minimiser of the cubic through φ(0), φ′(0) and the last two trials
///    λ, λ_p: with [a, b]ᵀ = 1/(λ − λ_p) [[1/λ², −1/λ_p²], [−λ_p/λ², λ/λ_p²]]
///    [φ(λ) − φ(0) − φ′(0) λ, φ(λ_p) − φ(0) − φ′(0) λ_p]ᵀ,
///    λ_c = (−b + √(b² − 3 a φ′(0))) / (3a) (λ_c = −φ′(0)/(2b) if a = 0).
///    Each new λ is clamped to [low_lim·λ, up_lim·λ]; a non-finite trial
///    cost or interpolant gives λ ← up_lim·λ.
///
/// Returns `Ok(None)` when backtracking goes below `min_step` (‖λ d‖ <
/// min_step) or the evaluation budget is spent without an Armijo point;
/// `x_new`/`g_new` then hold the last trial. `x_trial`/`g_trial` are
/// scratch buffers of the same length (their contents on return are
/// unspecified).
#[allow(clippy::too_many_arguments)]
pub fn backtracking<O: Objective + ?Sized>(
    objective: &mut O,
    x: &DVector<f64>,
    f0: f64,
    d: &DVector<f64>,
    slope: f64,
    options: &LineSearchOptions,
    x_new: &mut DVector<f64>,
    g_new: &mut DVector<f64>,
    x_trial: &mut DVector<f64>,
    g_trial: &mut DVector<f64>,
) -> Result<Option<LineSearchOutcome>> {
    let d_norm = d.norm();
    if slope >= 0.0 || slope.is_nan() || d_norm <= 0.0 || !d_norm.is_finite() {
        return Ok(None);
    }
    let lambda_max = options.max_step / d_norm;
    let mut evaluations = 0;
    let mut eval = |lambda: f64, x_new: &mut DVector<f64>, g_new: &mut DVector<f64>| {
        x_new.copy_from(x);
        x_new.axpy(lambda, d, 1.0);
        objective.evaluate(x_new, g_new)
    };
    let armijo = |lambda: f64, f: f64| f.is_finite() && f <= f0 + options.alpha * lambda * slope;

    let mut lambda = lambda_max.min(1.0);
    let mut f = eval(lambda, x_new, g_new)?;
    evaluations += 1;

    if armijo(lambda, f) {
        // Extension phase: the step may be too short. The accepted point
        // stays in x_new/g_new; trials go to x_trial/g_trial.
        let mut accepted = (lambda, f);
        while g_new.dot(d) < options.beta * slope
            && lambda < lambda_max
            && evaluations < options.max_evaluations
        {
            let trial = (2.0 * lambda).min(lambda_max);
            let ft = eval(trial, x_trial, g_trial)?;
            evaluations += 1;
            if !armijo(trial, ft) {
                break;
            }
            lambda = trial;
            accepted = (trial, ft);
            std::mem::swap(x_new, x_trial);
            std::mem::swap(g_new, g_trial);
        }
        return Ok(Some(LineSearchOutcome {
            step: accepted.0,
            cost: accepted.1,
            evaluations,
        }));
    }

    // Backtracking phase.
    let mut prev: Option<(f64, f64)> = None;
    loop {
        if evaluations >= options.max_evaluations {
            return Ok(None);
        }
        let candidate = match prev {
            _ if !f.is_finite() => f64::NAN,
            None => quadratic_step(f0, slope, lambda, f),
            Some((lp, fp)) => cubic_step(f0, slope, lambda, f, lp, fp),
        };
        let next = if candidate.is_finite() {
            candidate.clamp(options.low_lim * lambda, options.up_lim * lambda)
        } else {
            options.up_lim * lambda
        };
        if next * d_norm < options.min_step {
            return Ok(None);
        }
        prev = Some((lambda, f));
        lambda = next;
        f = eval(lambda, x_new, g_new)?;
        evaluations += 1;
        if armijo(lambda, f) {
            return Ok(Some(LineSearchOutcome {
                step: lambda,
                cost: f,
                evaluations,
            }));
        }
    }
}

/// Minimiser of the quadratic q with q(0) = φ(0), q′(0) = φ′(0), q(λ) = φ(λ):
/// λ_q = −φ′(0) λ² / (2 (φ(λ) − φ(0) − φ′(0) λ)).
fn quadratic_step(f0: f64, slope: f64, lambda: f64, f: f64) -> f64 {
    -slope * lambda * lambda / (2.0 * (f - f0 - slope * lambda))
}

/// Minimiser of the cubic c(t) = φ(0) + φ′(0) t + b t² + a t³ through φ(λ)
/// and φ(λ_p) (Dennis & Schnabel A6.3.1): λ_c = (−b + √(b² − 3aφ′(0)))/(3a),
/// or −φ′(0)/(2b) when a = 0.
fn cubic_step(f0: f64, slope: f64, lambda: f64, f: f64, lp: f64, fp: f64) -> f64 {
    let r1 = f - f0 - slope * lambda;
    let r2 = fp - f0 - slope * lp;
    let inv = 1.0 / (lambda - lp);
    let a = inv * (r1 / (lambda * lambda) - r2 / (lp * lp));
    let b = inv * (-lp * r1 / (lambda * lambda) + lambda * r2 / (lp * lp));
    if a == 0.0 {
        -slope / (2.0 * b)
    } else {
        (-b + (b * b - 3.0 * a * slope).sqrt()) / (3.0 * a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolants_are_exact_for_their_polynomials() {
        // φ(t) = 2 − 3t + 4t² + 5t³: φ′(t*) = −3 + 8t* + 15t*² = 0.
        let phi = |t: f64| 2.0 - 3.0 * t + 4.0 * t * t + 5.0 * t * t * t;
        let t_star = (-8.0 + (64.0f64 + 180.0).sqrt()) / 30.0;
        let c = cubic_step(2.0, -3.0, 0.7, phi(0.7), 1.3, phi(1.3));
        assert!((c - t_star).abs() < 1e-14, "{c} vs {t_star}");
        // ψ(t) = 2 − 3t + 4t²: minimum at 3/8, exact for the quadratic and
        // for the cubic (a = 0).
        let psi = |t: f64| 2.0 - 3.0 * t + 4.0 * t * t;
        assert!((quadratic_step(2.0, -3.0, 1.0, psi(1.0)) - 0.375).abs() < 1e-15);
        assert!((cubic_step(2.0, -3.0, 0.5, psi(0.5), 1.0, psi(1.0)) - 0.375).abs() < 1e-14);
    }

    #[test]
    fn exact_on_a_quadratic_after_one_interpolation() {
        // C(x) = 5 (x − 0.3)², from x = 0 along d = 1: the full step λ = 1
        // fails Armijo, the quadratic interpolant is exact: λ = 0.3.
        let mut obj = |x: &DVector<f64>, g: &mut DVector<f64>| {
            g[0] = 10.0 * (x[0] - 0.3);
            5.0 * (x[0] - 0.3).powi(2)
        };
        let x = DVector::from_vec(vec![0.0]);
        let d = DVector::from_vec(vec![1.0]);
        let (mut xn, mut gn) = (DVector::zeros(1), DVector::zeros(1));
        let (mut xt, mut gt) = (DVector::zeros(1), DVector::zeros(1));
        let out = backtracking(
            &mut obj,
            &x,
            0.45,
            &d,
            -3.0,
            &LineSearchOptions::default(),
            &mut xn,
            &mut gn,
            &mut xt,
            &mut gt,
        )
        .unwrap()
        .unwrap();
        assert!((out.step - 0.3).abs() < 1e-14, "{out:?}");
        assert_eq!(out.evaluations, 2);
        assert!(out.cost < 1e-28);
    }

    #[test]
    fn short_first_step_is_extended_and_bounded() {
        // C(x) = (x − 10)², d = 1: λ = 1 satisfies Armijo but the slope is
        // still steep (φ′ = −18 < β φ′(0) = −2), so λ doubles: 2, 4, 8, 16;
        // at 16, C = 36 still satisfies Armijo and φ′ = +12 ends the extension.
        let mut obj = |x: &DVector<f64>, g: &mut DVector<f64>| {
            g[0] = 2.0 * (x[0] - 10.0);
            (x[0] - 10.0).powi(2)
        };
        let x = DVector::from_vec(vec![0.0]);
        let d = DVector::from_vec(vec![1.0]);
        let (mut xn, mut gn) = (DVector::zeros(1), DVector::zeros(1));
        let (mut xt, mut gt) = (DVector::zeros(1), DVector::zeros(1));
        let opts = LineSearchOptions::default();
        let out = backtracking(
            &mut obj, &x, 100.0, &d, -20.0, &opts, &mut xn, &mut gn, &mut xt, &mut gt,
        )
        .unwrap()
        .unwrap();
        assert_eq!(out.step, 16.0);
        assert_eq!(xn[0], 16.0);
        assert_eq!(gn[0], 12.0);
        assert_eq!(out.evaluations, 5);
        let capped = LineSearchOptions {
            max_step: 3.0,
            ..opts
        };
        let out = backtracking(
            &mut obj, &x, 100.0, &d, -20.0, &capped, &mut xn, &mut gn, &mut xt, &mut gt,
        )
        .unwrap()
        .unwrap();
        // λ_max = 3: 1 → 2 → min(4, 3) = 3, and the extension stops at the bound.
        assert_eq!(out.step, 3.0);
    }

    #[test]
    fn fails_on_an_ascent_direction_and_below_min_step() {
        let mut obj = |x: &DVector<f64>, g: &mut DVector<f64>| {
            g[0] = 1.0;
            x[0]
        };
        let x = DVector::from_vec(vec![0.0]);
        let d = DVector::from_vec(vec![1.0]);
        let (mut xn, mut gn) = (DVector::zeros(1), DVector::zeros(1));
        let (mut xt, mut gt) = (DVector::zeros(1), DVector::zeros(1));
        let opts = LineSearchOptions::default();
        assert!(backtracking(
            &mut obj, &x, 0.0, &d, 1.0, &opts, &mut xn, &mut gn, &mut xt, &mut gt
        )
        .unwrap()
        .is_none());
        // A wrong (too negative) slope: no step ever satisfies Armijo.
        assert!(backtracking(
            &mut obj, &x, 0.0, &d, -1.0, &opts, &mut xn, &mut gn, &mut xt, &mut gt
        )
        .unwrap()
        .is_none());
    }
}
