//! Limited-memory BFGS (L-BFGS) for networks too large for a dense n × n
//! inverse Hessian.

use hand_check::InputError;
use nalgebra::DVector;

use crate::error::{NnError, Result};
use crate::objective::Objective;
use crate::optimiser::{
    curvature_ok, minimise, OptimOptions, OptimResult, QuasiNewton, Validation,
};

/// The last m pairs (sᵢ, yᵢ) in a ring buffer, preallocated.
#[derive(Debug, Clone)]
struct LbfgsMemory {
    s: Vec<DVector<f64>>,
    y: Vec<DVector<f64>>,
    rho: Vec<f64>,
    alpha: Vec<f64>,
    /// Index of the next slot to write.
    head: usize,
    /// Number of stored pairs (≤ m).
    len: usize,
}

impl LbfgsMemory {
    fn new(n: usize, m: usize) -> Self {
        Self {
            s: vec![DVector::zeros(n); m],
            y: vec![DVector::zeros(n); m],
            rho: vec![0.0; m],
            alpha: vec![0.0; m],
            head: 0,
            len: 0,
        }
    }

    fn capacity(&self) -> usize {
        self.s.len()
    }

    /// Slot of the i-th newest pair (i = 0 is the newest).
    fn slot(&self, i: usize) -> usize {
        (self.head + self.capacity() - 1 - i) % self.capacity()
    }
}

impl QuasiNewton for LbfgsMemory {
    fn reset(&mut self) {
        self.len = 0;
    }

    fn is_identity(&self) -> bool {
        self.len == 0
    }

    fn direction(&mut self, g: &DVector<f64>, d: &mut DVector<f64>) {
        // Two-loop recursion (Nocedal & Wright, algorithm 7.4) for r = H g.
        d.copy_from(g);
        for i in 0..self.len {
            let k = self.slot(i);
            let a = self.rho[k] * self.s[k].dot(d);
            self.alpha[k] = a;
            d.axpy(-a, &self.y[k], 1.0);
        }
        if self.len > 0 {
            let k = self.slot(0);
            let gamma = self.s[k].dot(&self.y[k]) / self.y[k].dot(&self.y[k]);
            *d *= gamma;
        }
        for i in (0..self.len).rev() {
            let k = self.slot(i);
            let b = self.rho[k] * self.y[k].dot(d);
            d.axpy(self.alpha[k] - b, &self.s[k], 1.0);
        }
        d.neg_mut();
    }

    fn update(&mut self, s: &DVector<f64>, y: &DVector<f64>) {
        if !curvature_ok(s, y) {
            return;
        }
        let k = self.head;
        self.s[k].copy_from(s);
        self.y[k].copy_from(y);
        self.rho[k] = 1.0 / s.dot(y);
        self.head = (self.head + 1) % self.capacity();
        self.len = (self.len + 1).min(self.capacity());
    }
}

/// Minimises `objective` from `x0` by L-BFGS with `memory` stored pairs
/// (m; 5–20 is typical, 10 a good default).
///
/// The direction is d = −H g where H is the BFGS inverse Hessian built from
/// the last m pairs (sᵢ, yᵢ) on top of H₀ = (sᵀy/yᵀy) I of the newest pair,
/// evaluated by the two-loop recursion in O(m n) work and memory (Nocedal &
/// Wright, *Numerical Optimization*, 2nd ed., algorithm 7.4). Pairs with
/// sᵀy ≤ 1e-10 ‖s‖‖y‖ are not stored. Line search, stopping, early stopping
/// and the returned point are exactly as for [`crate::bfgs()`].
pub fn lbfgs<O: Objective + ?Sized>(
    objective: &mut O,
    x0: &DVector<f64>,
    memory: usize,
    options: &OptimOptions,
    validation: Option<Validation<'_>>,
) -> Result<OptimResult> {
    if memory == 0 {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: "L-BFGS memory".into(),
            reason: "must be at least 1".into(),
        }));
    }
    let mut mem = LbfgsMemory::new(x0.len(), memory);
    minimise(objective, x0, &mut mem, options, validation)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    #[test]
    fn two_loop_equals_dense_bfgs_matrix_with_full_memory() {
        // With m ≥ number of pairs, H g from the two-loop recursion equals the
        // dense BFGS product starting from H₀ = γ I.
        let pairs = [
            (vec![0.3, -0.1, 0.2], vec![1.0, 0.2, 0.5]),
            (vec![-0.2, 0.4, 0.1], vec![-0.1, 0.9, 0.3]),
        ];
        let mut mem = LbfgsMemory::new(3, 5);
        for (s, y) in &pairs {
            mem.update(&DVector::from_vec(s.clone()), &DVector::from_vec(y.clone()));
        }
        let (s_last, y_last) = (
            DVector::from_vec(pairs[1].0.clone()),
            DVector::from_vec(pairs[1].1.clone()),
        );
        let gamma = s_last.dot(&y_last) / y_last.dot(&y_last);
        let mut h = DMatrix::identity(3, 3) * gamma;
        for (s, y) in &pairs {
            let (s, y) = (DVector::from_vec(s.clone()), DVector::from_vec(y.clone()));
            let rho = 1.0 / s.dot(&y);
            let v = DMatrix::identity(3, 3) - &y * s.transpose() * rho;
            h = v.transpose() * h * &v + &s * s.transpose() * rho;
        }
        let g = DVector::from_vec(vec![0.7, -1.1, 0.4]);
        let mut d = DVector::zeros(3);
        mem.direction(&g, &mut d);
        assert!((d + &h * &g).norm() < 1e-14);
    }

    #[test]
    fn zero_memory_is_an_error() {
        let mut c = |x: &DVector<f64>, g: &mut DVector<f64>| {
            g.copy_from(x);
            0.5 * x.dot(x)
        };
        let e = lbfgs(
            &mut c,
            &DVector::zeros(2),
            0,
            &OptimOptions::default(),
            None,
        )
        .unwrap_err();
        assert!(e.to_string().contains("L-BFGS memory"), "{e}");
    }
}
