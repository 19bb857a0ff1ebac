//! BFGS quasi-Newton minimisation with an inverse-Hessian update, stopping
//! and early stopping as MATLAB's `trainbfg`.

use nalgebra::{DMatrix, DVector};

use crate::error::Result;
use crate::objective::Objective;
use crate::optimiser::{
    curvature_ok, minimise, OptimOptions, OptimResult, QuasiNewton, Validation,
};

/// Dense inverse-Hessian approximation H ≈ ∇²C⁻¹ (n × n, O(n²) memory and
/// work per epoch).
#[derive(Debug, Clone)]
struct InverseHessian {
    h: DMatrix<f64>,
    hy: DVector<f64>,
    identity: bool,
}

impl InverseHessian {
    fn new(n: usize) -> Self {
        Self {
            h: DMatrix::identity(n, n),
            hy: DVector::zeros(n),
            identity: true,
        }
    }
}

impl QuasiNewton for InverseHessian {
    fn reset(&mut self) {
        self.h.fill_with_identity();
        self.identity = true;
    }

    fn is_identity(&self) -> bool {
        self.identity
    }

    fn direction(&mut self, g: &DVector<f64>, d: &mut DVector<f64>) {
        d.gemv(-1.0, &self.h, g, 0.0);
    }

    fn update(&mut self, s: &DVector<f64>, y: &DVector<f64>) {
        if !curvature_ok(s, y) {
            return;
        }
        let sy = s.dot(y);
        if self.identity {
            // Nocedal & Wright (6.20): H₀ = (sᵀy / yᵀy) I before the first update.
            self.h.fill_with_identity();
            self.h *= sy / y.dot(y);
            self.identity = false;
        }
        // H₊ = (I − ρ s yᵀ) H (I − ρ y sᵀ) + ρ s sᵀ, ρ = 1/(sᵀy), expanded as
        // H + (ρ + ρ² yᵀHy) s sᵀ − ρ (Hy sᵀ + s (Hy)ᵀ) (H symmetric).
        let rho = 1.0 / sy;
        self.hy.gemv(1.0, &self.h, y, 0.0);
        let yhy = y.dot(&self.hy);
        self.h.ger(rho + rho * rho * yhy, s, s, 1.0);
        self.h.ger(-rho, &self.hy, s, 1.0);
        self.h.ger(-rho, s, &self.hy, 1.0);
    }
}

/// Minimises `objective` from `x0` by BFGS.
///
/// Each epoch: d = −H g; a [`crate::backtracking`] line search for λ;
/// x₊ = x + λ d; then the inverse-Hessian update
/// H₊ = (I − ρ s yᵀ) H (I − ρ y sᵀ) + ρ s sᵀ with s = x₊ − x, y = g₊ − g,
/// ρ = 1/(sᵀy), skipped unless sᵀy > 1e-10 ‖s‖‖y‖ (keeps H positive
/// definite). H starts as I and is rescaled to (sᵀy/yᵀy) I before its first
/// update. If d is not a descent direction or the line search fails, H is
/// reset to I and the epoch is retried along −g; a second failure stops with
/// [`crate::StopReason::LineSearchFailed`].
///
/// Stops as described by [`crate::StopCriteria`]. With `validation`
/// (a held-out cost V(x) evaluated after every epoch) it also stops after
/// `max_fail` epochs without improvement of V and returns the iterate of
/// lowest V (early stopping); without it, the last iterate.
///
/// Memory O(n²): use [`crate::lbfgs()`] for large n.
///
/// ```
/// use hand_nn::{bfgs, OptimOptions, StopReason};
/// use nalgebra::DVector;
/// // C(x) = (x₀ − 1)² + 10 (x₁ + 2)²
/// let mut c = |x: &DVector<f64>, g: &mut DVector<f64>| {
///     g[0] = 2.0 * (x[0] - 1.0);
///     g[1] = 20.0 * (x[1] + 2.0);
///     (x[0] - 1.0).powi(2) + 10.0 * (x[1] + 2.0).powi(2)
/// };
/// let r = bfgs(&mut c, &DVector::zeros(2), &OptimOptions::default(), None).unwrap();
/// assert_eq!(r.stop_reason, StopReason::MinGradient);
/// assert!((r.x[0] - 1.0).abs() < 1e-6 && (r.x[1] + 2.0).abs() < 1e-6);
/// ```
pub fn bfgs<O: Objective + ?Sized>(
    objective: &mut O,
    x0: &DVector<f64>,
    options: &OptimOptions,
    validation: Option<Validation<'_>>,
) -> Result<OptimResult> {
    let mut h = InverseHessian::new(x0.len());
    minimise(objective, x0, &mut h, options, validation)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn update_satisfies_the_secant_equation_and_stays_symmetric() {
        let mut h = InverseHessian::new(3);
        let s = DVector::from_vec(vec![0.3, -0.1, 0.2]);
        let y = DVector::from_vec(vec![1.0, 0.2, 0.5]);
        h.update(&s, &y);
        let s2 = DVector::from_vec(vec![-0.2, 0.4, 0.1]);
        let y2 = DVector::from_vec(vec![-0.1, 0.9, 0.3]);
        h.update(&s2, &y2);
        // H₊ y = s for the latest pair.
        assert!((&h.h * &y2 - &s2).norm() < 1e-14);
        assert!((&h.h - h.h.transpose()).norm() < 1e-14);
        assert!(h.h.clone().cholesky().is_some());
    }

    #[test]
    fn minimises_a_quadratic_in_at_most_n_plus_few_epochs() {
        // C(x) = ½ (x − x*)ᵀ A (x − x*), A SPD.
        let a = DMatrix::from_row_slice(3, 3, &[4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0]);
        let xs = DVector::from_vec(vec![1.0, -2.0, 0.5]);
        let mut c = |x: &DVector<f64>, g: &mut DVector<f64>| {
            let e = x - &xs;
            g.copy_from(&(&a * &e));
            0.5 * e.dot(g)
        };
        let options = OptimOptions {
            stop: crate::StopCriteria {
                min_grad: 1e-12,
                ..Default::default()
            },
            ..Default::default()
        };
        let r = bfgs(&mut c, &DVector::zeros(3), &options, None).unwrap();
        assert_eq!(r.stop_reason, crate::StopReason::MinGradient, "{r:?}");
        assert!((&r.x - &xs).norm() < 1e-12, "{r:?}");
        assert!(r.epochs <= 12, "{} epochs", r.epochs);
    }
}
