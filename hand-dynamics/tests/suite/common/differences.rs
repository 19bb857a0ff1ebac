//! Central finite differences and their comparison with analytic
//! derivatives, for the derivative tests.
//!
//! Step h = 1e-5 (truncation ~h², rounding ~1e-16/h of the function's
//! size; on the light seed finger rounding dominates below h = 1e-5); an
//! entry passes when |analytic − FD| ≤ 1e-6 · max(max |analytic|, 1e-3).

use hand_kinematics::{builtin, Model};
use nalgebra::DMatrix;

pub const H: f64 = 1e-5;
pub const TOLERANCE: f64 = 1e-6;

/// Central differences of `f` at `x` in the columns `columns`, 0 in the
/// others.
pub fn central_differences_in(
    x: &[f64],
    columns: &[usize],
    mut f: impl FnMut(&[f64]) -> Vec<f64>,
) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(f(x).len(), x.len());
    let mut xp = x.to_vec();
    for &c in columns {
        xp[c] = x[c] + H;
        let plus = f(&xp);
        xp[c] = x[c] - H;
        let minus = f(&xp);
        xp[c] = x[c];
        for r in 0..plus.len() {
            out[(r, c)] = (plus[r] - minus[r]) / (2.0 * H);
        }
    }
    out
}

/// Central differences of `f` at `x`, every column.
pub fn central_differences(x: &[f64], f: impl FnMut(&[f64]) -> Vec<f64>) -> DMatrix<f64> {
    let all: Vec<usize> = (0..x.len()).collect();
    central_differences_in(x, &all, f)
}

/// max over `columns` of |a − b|, over max(max |a|, 1e-3).
pub fn error_in(analytic: &DMatrix<f64>, fd: &DMatrix<f64>, columns: &[usize]) -> f64 {
    let gap = columns
        .iter()
        .map(|&c| (analytic.column(c) - fd.column(c)).abs().max())
        .fold(0.0, f64::max);
    gap / analytic.abs().max().max(1e-3)
}

/// max |a − b| / max(max |a|, 1e-3).
pub fn error(analytic: &DMatrix<f64>, fd: &DMatrix<f64>) -> f64 {
    let all: Vec<usize> = (0..analytic.ncols()).collect();
    error_in(analytic, fd, &all)
}

/// A test model by name (built-in, or the shared Allegro and LEAP).
pub fn load(name: &str) -> Model {
    let source = dexhand_tests::model_source(name).unwrap_or_else(|e| panic!("{e}"));
    builtin::load(&source).unwrap()
}
