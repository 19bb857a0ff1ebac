//! Recursive least squares (RLS) with exponential forgetting, the
//! covariance form of ROLS for online use in a control loop.

use hand_check::InputError;
use nalgebra::{DMatrix, DVector};

use crate::error::{check_count, check_finite, NnError, Result};

/// Recursive least squares in covariance form, for W ∈ ℝ^{k×m}:
///
/// e = y − Wᵀ φ,  g = P φ / (λ + φᵀ P φ),
/// W ← W + g eᵀ,  P ← (P − P φ φᵀ P / (λ + φᵀ P φ)) / λ,
///
/// which is W ← W + P_new φ (yᵀ − φᵀ W) because P_new φ = g. Started from
/// W₀ = 0 and P₀ = δ I, after samples 1…N it holds exactly the regularised
/// exponentially weighted solution
///
/// W_N = (Σ λ^(N−t) φ_t φ_tᵀ + λᴺ I/δ)⁻¹ Σ λ^(N−t) φ_t y_tᵀ,
///
/// which tends to the least-squares solution as δ → ∞ (the prior term λᴺ/δ
/// vanishes). [`Rls::update`] costs O(k² + k m) and allocates nothing.
///
/// With λ < 1 and regressors that stop exciting some direction (e.g. a
/// constant input), P grows like λ^(−t) in that direction (covariance
/// wind-up) until rounding makes λ + φᵀPφ non-positive; `update` then returns
/// [`NnError::Singular`] instead of producing NaNs. Keep the input exciting,
/// use λ = 1, or re-initialise.
///
/// ```
/// use hand_nn::Rls;
/// // identify y = 2x − 1 online
/// let mut rls = Rls::new(2, 1, 1.0, 1e8).unwrap();
/// for t in 0..50 {
///     let x = (t as f64 * 0.3).sin();
///     rls.update(&[x, 1.0], &[2.0 * x - 1.0]).unwrap();
/// }
/// assert!((rls.weights()[(0, 0)] - 2.0).abs() < 1e-6);
/// assert!((rls.weights()[(1, 0)] + 1.0).abs() < 1e-6);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Rls {
    weights: DMatrix<f64>,
    p: DMatrix<f64>,
    lambda: f64,
    p_phi: DVector<f64>,
    error: DVector<f64>,
    n_samples: usize,
}

impl Rls {
    /// RLS with k = `n_regressors`, m = `n_outputs`, forgetting factor
    /// λ ∈ (0, 1] and initial covariance P₀ = δ I (δ > 0; large δ = weak prior).
    pub fn new(n_regressors: usize, n_outputs: usize, lambda: f64, delta: f64) -> Result<Self> {
        if n_regressors == 0 || n_outputs == 0 {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "RLS size".into(),
                reason: format!("{n_regressors} regressors and {n_outputs} outputs"),
            }));
        }
        if !(lambda > 0.0 && lambda <= 1.0) {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "RLS forgetting factor λ".into(),
                reason: format!("must be in (0, 1], got {lambda}"),
            }));
        }
        if !(delta > 0.0 && delta.is_finite()) {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "RLS initial covariance δ".into(),
                reason: format!("must be finite and > 0, got {delta}"),
            }));
        }
        Ok(Self {
            weights: DMatrix::zeros(n_regressors, n_outputs),
            p: DMatrix::identity(n_regressors, n_regressors) * delta,
            lambda,
            p_phi: DVector::zeros(n_regressors),
            error: DVector::zeros(n_outputs),
            n_samples: 0,
        })
    }

    /// Number of regressors k.
    pub fn n_regressors(&self) -> usize {
        self.weights.nrows()
    }

    /// Number of outputs m.
    pub fn n_outputs(&self) -> usize {
        self.weights.ncols()
    }

    /// Number of samples absorbed.
    pub fn n_samples(&self) -> usize {
        self.n_samples
    }

    /// Current weights W (k×m).
    pub fn weights(&self) -> &DMatrix<f64> {
        &self.weights
    }

    /// Current covariance P (k×k).
    pub fn covariance(&self) -> &DMatrix<f64> {
        &self.p
    }

    /// A priori error e = y − Wᵀφ of the last update.
    pub fn last_error(&self) -> &[f64] {
        self.error.as_slice()
    }

    /// One RLS step with regressors φ (length k) and target y (length m).
    /// Allocation-free.
    pub fn update(&mut self, phi: &[f64], y: &[f64]) -> Result<()> {
        let (k, m) = (self.n_regressors(), self.n_outputs());
        check_count("RLS regressors", "entries", k, phi.len())?;
        check_count("RLS target", "entries", m, y.len())?;
        check_finite("RLS regressors", phi)?;
        check_finite("RLS target", y)?;
        // P φ (P is kept symmetric, so row and column products agree).
        for i in 0..k {
            let mut acc = 0.0;
            for (j, pj) in phi.iter().enumerate() {
                acc += self.p[(i, j)] * pj;
            }
            self.p_phi[i] = acc;
        }
        let quad: f64 = self.p_phi.iter().zip(phi).map(|(a, b)| a * b).sum();
        let denom = self.lambda + quad;
        if !(denom > 0.0 && denom.is_finite()) {
            return Err(NnError::Singular(format!(
                "RLS covariance update (λ + φᵀPφ = {denom} after {} samples)",
                self.n_samples
            )));
        }
        for (o, yo) in y.iter().enumerate() {
            let pred: f64 = self
                .weights
                .column(o)
                .iter()
                .zip(phi)
                .map(|(w, p)| w * p)
                .sum();
            self.error[o] = yo - pred;
        }
        for i in 0..k {
            let gi = self.p_phi[i] / denom;
            for o in 0..m {
                self.weights[(i, o)] += gi * self.error[o];
            }
        }
        let inv_lambda = 1.0 / self.lambda;
        // Upper triangle, mirrored, so P stays exactly symmetric.
        for j in 0..k {
            let pj = self.p_phi[j] / denom;
            for i in 0..=j {
                let v = (self.p[(i, j)] - self.p_phi[i] * pj) * inv_lambda;
                self.p[(i, j)] = v;
                self.p[(j, i)] = v;
            }
        }
        self.n_samples += 1;
        Ok(())
    }
}
