//! Matrix helpers shared by the operational-space and task-dynamics tests.

use nalgebra::{DMatrix, DVector};

/// The square sub-matrix of `m` on the rows and columns `coords`.
pub fn block(m: &DMatrix<f64>, coords: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(coords.len(), coords.len(), |r, c| m[(coords[r], coords[c])])
}

/// The entries `coords` of `v`.
pub fn pick(v: &[f64], coords: &[usize]) -> DVector<f64> {
    DVector::from_iterator(coords.len(), coords.iter().map(|&c| v[c]))
}

/// max |a − b| relative to the larger max |entry| of the two.
pub fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).abs().max() / a.abs().max().max(b.abs().max()).max(1e-300)
}
