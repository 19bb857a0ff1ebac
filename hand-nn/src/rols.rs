//! Recursive orthogonal least squares (ROLS): Givens-rotation updates of the
//! QR factorisation of the growing regression problem.

use hand_check::InputError;
use nalgebra::{DMatrix, DVector};

use crate::error::{check_count, check_finite, NnError, Result};
use crate::least_squares::RANK_TOLERANCE;

/// Recursive orthogonal least squares for the multi-output problem
///
/// J(t) = Σ_{s≤t} λ^(t−s) ‖y_sᵀ − φ_sᵀ W‖²,  0 < λ ≤ 1,
///
/// kept as an upper-triangular R(t) (k×k) and Ŷ(t) = Qᵀ(t) Y(t) (k×m) with
/// R(t) W(t) = Ŷ(t). A new sample (φ, y) is absorbed by scaling
/// [R | Ŷ] by √λ, appending the row [φᵀ | yᵀ] and annihilating it with k Givens
/// rotations G_j = [[c, s], [−s, c]], c = R_jj/r, s = x_j/r, r = √(R_jj² + x_j²).
/// The annihilated row's remaining right-hand side e is the part of y that no
/// weight can explain, so the minimal cost obeys J(t) = λ J(t−1) + ‖e‖².
///
/// Every update costs O(k (k + m)) and allocates nothing; R is never
/// squared, so the numerics are those of QR, not of the normal equations.
/// Without forgetting (λ = 1) the weights equal batch least squares on all
/// samples seen.
///
/// ```
/// use hand_nn::Rols;
/// let mut rols = Rols::new(2, 1, 1.0).unwrap();
/// for (x, y) in [(0.0, 1.0), (1.0, 3.0), (2.0, 5.0), (3.0, 7.5)] {
///     rols.update(&[1.0, x], &[y]).unwrap();
/// }
/// let w = rols.solve().unwrap();
/// // least-squares line through the four points: y = 0.9 + 2.15 x
/// assert!((w[(0, 0)] - 0.9).abs() < 1e-12 && (w[(1, 0)] - 2.15).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Rols {
    r: DMatrix<f64>,
    qty: DMatrix<f64>,
    lambda: f64,
    sqrt_lambda: f64,
    cost: f64,
    n_samples: usize,
    row: DVector<f64>,
    rhs: DVector<f64>,
    weights: DMatrix<f64>,
}

impl Rols {
    /// An empty ROLS problem with `n_regressors` k, `n_outputs` m and
    /// forgetting factor λ ∈ (0, 1] (λ = 1: no forgetting).
    pub fn new(n_regressors: usize, n_outputs: usize, lambda: f64) -> Result<Self> {
        if n_regressors == 0 || n_outputs == 0 {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "ROLS size".into(),
                reason: format!("{n_regressors} regressors and {n_outputs} outputs"),
            }));
        }
        if !(lambda > 0.0 && lambda <= 1.0) {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "ROLS forgetting factor λ".into(),
                reason: format!("must be in (0, 1], got {lambda}"),
            }));
        }
        Ok(Self {
            r: DMatrix::zeros(n_regressors, n_regressors),
            qty: DMatrix::zeros(n_regressors, n_outputs),
            lambda,
            sqrt_lambda: lambda.sqrt(),
            cost: 0.0,
            n_samples: 0,
            row: DVector::zeros(n_regressors),
            rhs: DVector::zeros(n_outputs),
            weights: DMatrix::zeros(n_regressors, n_outputs),
        })
    }

    /// Number of regressors k.
    pub fn n_regressors(&self) -> usize {
        self.r.nrows()
    }

    /// Number of outputs m.
    pub fn n_outputs(&self) -> usize {
        self.qty.ncols()
    }

    /// Number of samples absorbed.
    pub fn n_samples(&self) -> usize {
        self.n_samples
    }

    /// The upper-triangular factor R(t).
    pub fn r(&self) -> &DMatrix<f64> {
        &self.r
    }

    /// The rotated targets Ŷ(t) = Qᵀ(t) Y(t) (first k rows).
    pub fn qty(&self) -> &DMatrix<f64> {
        &self.qty
    }

    /// The minimal (weighted) cost J(t) = min_W Σ λ^(t−s) ‖y_sᵀ − φ_sᵀ W‖².
    pub fn cost(&self) -> f64 {
        self.cost
    }

    /// Absorbs one sample: regressors φ (length k) and target y (length m).
    /// Allocation-free.
    pub fn update(&mut self, phi: &[f64], y: &[f64]) -> Result<()> {
        let (k, m) = (self.n_regressors(), self.n_outputs());
        check_count("ROLS regressors", "entries", k, phi.len())?;
        check_count("ROLS target", "entries", m, y.len())?;
        check_finite("ROLS regressors", phi)?;
        check_finite("ROLS target", y)?;
        if self.lambda < 1.0 {
            self.r.scale_mut(self.sqrt_lambda);
            self.qty.scale_mut(self.sqrt_lambda);
            self.cost *= self.lambda;
        }
        self.row.copy_from_slice(phi);
        self.rhs.copy_from_slice(y);
        for j in 0..k {
            let x = self.row[j];
            if x == 0.0 {
                continue;
            }
            let a = self.r[(j, j)];
            let rr = a.hypot(x);
            let (c, s) = (a / rr, x / rr);
            self.r[(j, j)] = rr;
            self.row[j] = 0.0;
            for i in j + 1..k {
                let (rji, xi) = (self.r[(j, i)], self.row[i]);
                self.r[(j, i)] = c * rji + s * xi;
                self.row[i] = -s * rji + c * xi;
            }
            for o in 0..m {
                let (qo, yo) = (self.qty[(j, o)], self.rhs[o]);
                self.qty[(j, o)] = c * qo + s * yo;
                self.rhs[o] = -s * qo + c * yo;
            }
        }
        self.cost += self.rhs.norm_squared();
        self.n_samples += 1;
        Ok(())
    }

    /// Solves R(t) W = Ŷ(t) by back substitution into an internal buffer and
    /// returns W (k×m). Allocation-free. Errors while R is singular (fewer
    /// independent samples than regressors).
    pub fn solve(&mut self) -> Result<&DMatrix<f64>> {
        let (k, m) = (self.n_regressors(), self.n_outputs());
        let scale = (0..k).map(|j| self.r[(j, j)].abs()).fold(0.0, f64::max);
        if let Some(j) = (0..k).find(|&j| self.r[(j, j)].abs() <= RANK_TOLERANCE * scale) {
            return Err(NnError::Singular(format!(
                "ROLS R factor after {} samples (regressor {j} not yet excited)",
                self.n_samples
            )));
        }
        for o in 0..m {
            for j in (0..k).rev() {
                let mut acc = self.qty[(j, o)];
                for i in j + 1..k {
                    acc -= self.r[(j, i)] * self.weights[(i, o)];
                }
                self.weights[(j, o)] = acc / self.r[(j, j)];
            }
        }
        Ok(&self.weights)
    }
}
