//! What the quasi-Newton optimisers share: the objective interface, the
//! stopping criteria of MATLAB's `trainbfg` (epochs, goal, gradient norm,
//! validation failures), the per-epoch record and the driver loop with early
//! stopping on a held-out validation cost.

use hand_check::InputError;
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use crate::error::{check_finite, NnError, Result};
use crate::line_search::{backtracking, LineSearchOptions};
use crate::objective::Objective;

/// A held-out cost V(x) evaluated once per epoch for early stopping; an
/// `Err` stops the optimiser with that error.
pub type Validation<'a> = &'a mut dyn FnMut(&DVector<f64>) -> Result<f64>;

/// When to stop, checked after every epoch in this order (as `trainbfg`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StopCriteria {
    /// Stop when C(x) ≤ goal. Default 0, as `trainbfg` (for a cost ≥ 0 such as
    /// the MSE this only triggers on an exact fit); use `f64::NEG_INFINITY`
    /// to disable it for objectives that can be negative.
    pub goal: f64,
    /// Stop after this many epochs (one line search each). Default 500, the
    /// number of training epochs of the source study.
    pub max_epochs: usize,
    /// Stop when ‖∇C(x)‖₂ < min_grad. Default 1e-6.
    pub min_grad: f64,
    /// With a validation cost: stop when it has failed to improve on its best
    /// value for `max_fail` consecutive epochs (an epoch whose validation
    /// cost equals the best counts neither way). Default 6.
    pub max_fail: usize,
}

impl Default for StopCriteria {
    fn default() -> Self {
        Self {
            goal: 0.0,
            max_epochs: 500,
            min_grad: 1e-6,
            max_fail: 6,
        }
    }
}

impl StopCriteria {
    /// Checks that goal is not NaN or +∞, min_grad is finite and ≥ 0 and
    /// max_fail ≥ 1.
    pub fn validate(&self) -> Result<()> {
        if self.goal.is_nan() || self.goal == f64::INFINITY {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "stop criterion goal".into(),
                reason: format!("{} is not a number below +inf", self.goal),
            }));
        }
        if !(self.min_grad.is_finite() && self.min_grad >= 0.0) {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "stop criterion min_grad".into(),
                reason: format!("{} is not a finite value >= 0", self.min_grad),
            }));
        }
        if self.max_fail == 0 {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "stop criterion max_fail".into(),
                reason: "must be at least 1".into(),
            }));
        }
        Ok(())
    }
}

/// Options shared by [`crate::bfgs()`] and [`crate::lbfgs()`]: start from
/// `Default` and set the fields.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[non_exhaustive]
pub struct OptimOptions {
    /// Stopping criteria.
    pub stop: StopCriteria,
    /// Line search parameters.
    pub line_search: LineSearchOptions,
}

impl OptimOptions {
    /// Validates both parts.
    pub fn validate(&self) -> Result<()> {
        self.stop.validate()?;
        self.line_search.validate()
    }
}

/// Why an optimisation ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum StopReason {
    /// C(x) ≤ goal.
    Goal,
    /// The epoch limit was reached.
    MaxEpochs,
    /// ‖∇C(x)‖ < min_grad.
    MinGradient,
    /// The validation cost failed to improve `max_fail` epochs in a row.
    ValidationFailures,
    /// No acceptable step was found, even along −∇C after a reset of the
    /// quasi-Newton approximation (typically at the limit of floating-point
    /// resolution of the cost).
    LineSearchFailed,
}

/// One row of the optimisation history (epoch 0 is the starting point).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EpochRecord {
    /// Epoch number.
    pub epoch: usize,
    /// C(x) after the epoch.
    pub cost: f64,
    /// V(x) after the epoch, if a validation cost was given.
    pub validation_cost: Option<f64>,
    /// ‖∇C(x)‖₂ after the epoch.
    pub grad_norm: f64,
    /// Length ‖λ d‖ of the step taken in this epoch (0 for epoch 0).
    pub step_length: f64,
    /// Objective evaluations spent in this epoch.
    pub evaluations: usize,
}

/// Result of [`crate::bfgs()`] / [`crate::lbfgs()`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OptimResult {
    /// The returned point: with a validation cost, the iterate of lowest
    /// validation cost (`best_epoch`); without, the last iterate.
    pub x: DVector<f64>,
    /// C(x) at the returned point.
    pub cost: f64,
    /// ‖∇C(x)‖₂ at the returned point.
    pub grad_norm: f64,
    /// Epoch of the returned point.
    pub best_epoch: usize,
    /// Epochs completed.
    pub epochs: usize,
    /// Why the optimisation ended.
    pub stop_reason: StopReason,
    /// Total objective evaluations.
    pub evaluations: usize,
    /// One record per epoch, starting with epoch 0.
    pub history: Vec<EpochRecord>,
}

/// A quasi-Newton direction rule: d = −H g with H an approximation of the
/// inverse Hessian, updated from steps s = x₊ − x and gradient changes
/// y = g₊ − g.
pub(crate) trait QuasiNewton {
    /// Forgets all curvature information (H = I).
    fn reset(&mut self);
    /// Whether H = I (no curvature information).
    fn is_identity(&self) -> bool;
    /// Writes d = −H g.
    fn direction(&mut self, g: &DVector<f64>, d: &mut DVector<f64>);
    /// Updates H from (s, y); skipped unless sᵀy > 1e-10 ‖s‖ ‖y‖.
    fn update(&mut self, s: &DVector<f64>, y: &DVector<f64>);
}

/// sᵀy large enough for a positive-definite update.
pub(crate) fn curvature_ok(s: &DVector<f64>, y: &DVector<f64>) -> bool {
    let sy = s.dot(y);
    sy.is_finite() && sy > 1e-10 * s.norm() * y.norm()
}

struct Best {
    x: DVector<f64>,
    cost: f64,
    grad_norm: f64,
    epoch: usize,
    validation: f64,
}

/// The driver loop shared by BFGS and L-BFGS.
pub(crate) fn minimise<O: Objective + ?Sized, Q: QuasiNewton>(
    objective: &mut O,
    x0: &DVector<f64>,
    method: &mut Q,
    options: &OptimOptions,
    mut validation: Option<Validation<'_>>,
) -> Result<OptimResult> {
    options.validate()?;
    let n = x0.len();
    if n == 0 {
        return Err(NnError::InsufficientData {
            what: "optimiser starting point".into(),
            reason: "has no entries".into(),
        });
    }
    check_finite("optimiser starting point", x0.as_slice())?;
    let stop = options.stop;

    let mut x = x0.clone();
    let mut g = DVector::zeros(n);
    let mut f = objective.evaluate(&x, &mut g)?;
    if !f.is_finite() {
        return Err(NnError::Input(InputError::NotFinite {
            what: "objective at the starting point".into(),
            index: 0,
            value: f,
        }));
    }
    check_finite("gradient at the starting point", g.as_slice())?;
    let mut v = match validation.as_mut() {
        Some(val) => {
            let v = val(&x)?;
            if !v.is_finite() {
                return Err(NnError::Input(InputError::NotFinite {
                    what: "validation cost at the starting point".into(),
                    index: 0,
                    value: v,
                }));
            }
            Some(v)
        }
        None => None,
    };
    let mut g_norm = g.norm();
    let mut best = Best {
        x: x.clone(),
        cost: f,
        grad_norm: g_norm,
        epoch: 0,
        validation: v.unwrap_or(f64::INFINITY),
    };
    let mut fails = 0;
    let mut evaluations = 1;
    let mut history = vec![EpochRecord {
        epoch: 0,
        cost: f,
        validation_cost: v,
        grad_norm: g_norm,
        step_length: 0.0,
        evaluations: 1,
    }];

    let mut d = DVector::zeros(n);
    let mut x_new = DVector::zeros(n);
    let mut g_new = DVector::zeros(n);
    let mut x_trial = DVector::zeros(n);
    let mut g_trial = DVector::zeros(n);
    let mut s = DVector::zeros(n);
    let mut y = DVector::zeros(n);
    let mut epoch = 0;
    let stop_reason = loop {
        if f <= stop.goal {
            break StopReason::Goal;
        }
        if epoch >= stop.max_epochs {
            break StopReason::MaxEpochs;
        }
        if g_norm < stop.min_grad {
            break StopReason::MinGradient;
        }
        if v.is_some() && fails >= stop.max_fail {
            break StopReason::ValidationFailures;
        }

        let mut outcome = None;
        for attempt in 0..2 {
            if attempt == 1 {
                if method.is_identity() {
                    break;
                }
                method.reset();
            }
            method.direction(&g, &mut d);
            let mut slope = g.dot(&d);
            if slope >= 0.0 || slope.is_nan() {
                method.reset();
                method.direction(&g, &mut d);
                slope = g.dot(&d);
            }
            let found = backtracking(
                objective,
                &x,
                f,
                &d,
                slope,
                &options.line_search,
                &mut x_new,
                &mut g_new,
                &mut x_trial,
                &mut g_trial,
            )?;
            if let Some(o) = found {
                outcome = Some(o);
                break;
            }
        }
        let Some(outcome) = outcome else {
            break StopReason::LineSearchFailed;
        };
        epoch += 1;
        evaluations += outcome.evaluations;

        s.copy_from(&x_new);
        s -= &x;
        y.copy_from(&g_new);
        y -= &g;
        method.update(&s, &y);
        std::mem::swap(&mut x, &mut x_new);
        std::mem::swap(&mut g, &mut g_new);
        f = outcome.cost;
        g_norm = g.norm();

        v = validation.as_mut().map(|val| val(&x)).transpose()?;
        match v {
            Some(vc) => {
                if vc < best.validation {
                    fails = 0;
                    best.validation = vc;
                    best.x.copy_from(&x);
                    best.cost = f;
                    best.grad_norm = g_norm;
                    best.epoch = epoch;
                } else if vc > best.validation || vc.is_nan() {
                    fails += 1;
                }
            }
            None => {
                best.x.copy_from(&x);
                best.cost = f;
                best.grad_norm = g_norm;
                best.epoch = epoch;
            }
        }
        history.push(EpochRecord {
            epoch,
            cost: f,
            validation_cost: v,
            grad_norm: g_norm,
            step_length: s.norm(),
            evaluations: outcome.evaluations,
        });
    };

    Ok(OptimResult {
        x: best.x,
        cost: best.cost,
        grad_norm: best.grad_norm,
        best_epoch: best.epoch,
        epochs: epoch,
        stop_reason,
        evaluations,
        history,
    })
}
