//! Batch linear least squares W = argmin ‖Y − Φ W‖_F by Householder QR.

use hand_check::InputError;
use nalgebra::{DMatrix, DVector};

use crate::error::{check_count, check_finite, NnError, Result};

/// Relative threshold on |R_jj| / max |R_ii| below which Φ is declared rank
/// deficient.
pub(crate) const RANK_TOLERANCE: f64 = 1e-12;

/// Solves W = argmin ‖Y − Φ W‖_F for Φ (N×k, N ≥ k, full column rank) and
/// Y (N×m) through the thin QR factorisation Φ = Q R: R W = Qᵀ Y, solved by
/// back substitution. Never forms ΦᵀΦ, so the conditioning is κ(Φ), not κ(Φ)².
///
/// Errors: size mismatch, non-finite entries, N < k, or a rank-deficient Φ
/// (|R_jj| ≤ 10⁻¹² max|R_ii|).
pub fn least_squares(phi: &DMatrix<f64>, y: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let (n_samples, k) = phi.shape();
    check_count("least-squares targets", "rows", n_samples, y.nrows())?;
    check_finite("least-squares regressors", phi.as_slice())?;
    check_finite("least-squares targets", y.as_slice())?;
    if k == 0 || y.ncols() == 0 {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: "least-squares problem".into(),
            reason: format!("{} regressors and {} outputs", k, y.ncols()),
        }));
    }
    if n_samples < k {
        return Err(NnError::InsufficientData {
            what: "least squares".into(),
            reason: format!("{n_samples} samples for {k} regressors"),
        });
    }
    let qr = phi.clone().qr();
    let r = qr.r();
    let scale = r.diagonal().abs().max();
    if let Some(j) = (0..k).find(|&j| r[(j, j)].abs() <= RANK_TOLERANCE * scale) {
        return Err(NnError::Singular(format!(
            "least-squares regressor matrix (column {j} is linearly dependent)"
        )));
    }
    let qty = qr.q().tr_mul(y);
    r.solve_upper_triangular(&qty)
        .ok_or_else(|| NnError::Singular("least-squares R factor".into()))
}

/// Weighted least squares W = argmin Σ_t w_t ‖y_tᵀ − φ_tᵀ W‖² with w_t ≥ 0,
/// solved as ordinary least squares on the rows scaled by √w_t. With
/// w_t = λ^(N−t) it is the exponentially weighted (forgetting-factor)
/// solution that recursive least squares tracks.
pub fn weighted_least_squares(
    phi: &DMatrix<f64>,
    y: &DMatrix<f64>,
    weights: &DVector<f64>,
) -> Result<DMatrix<f64>> {
    check_count(
        "least-squares weights",
        "entries",
        phi.nrows(),
        weights.len(),
    )?;
    check_finite("least-squares weights", weights.as_slice())?;
    check_count("least-squares targets", "rows", phi.nrows(), y.nrows())?;
    if let Some(t) = weights.iter().position(|&w| w < 0.0) {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: format!("least-squares weight {t}"),
            reason: format!("must be ≥ 0, got {}", weights[t]),
        }));
    }
    let mut sphi = phi.clone();
    let mut sy = y.clone();
    for (t, w) in weights.iter().enumerate() {
        let s = w.sqrt();
        sphi.row_mut(t).scale_mut(s);
        sy.row_mut(t).scale_mut(s);
    }
    least_squares(&sphi, &sy)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_exact_solution_and_rejects_rank_deficiency() {
        let phi = DMatrix::from_row_slice(4, 2, &[1.0, 0.0, 1.0, 1.0, 1.0, 2.0, 1.0, 3.0]);
        let w_true = DMatrix::from_row_slice(2, 2, &[0.5, -1.0, 2.0, 0.25]);
        let y = &phi * &w_true;
        let w = least_squares(&phi, &y).unwrap();
        assert!((w - w_true).abs().max() < 1e-14);

        let dependent = DMatrix::from_row_slice(3, 2, &[1.0, 2.0, 2.0, 4.0, 3.0, 6.0]);
        let err = least_squares(&dependent, &DMatrix::zeros(3, 1)).unwrap_err();
        assert!(matches!(err, NnError::Singular(_)), "{err}");
        let err = least_squares(&phi, &DMatrix::zeros(3, 1)).unwrap_err();
        assert!(err.to_string().contains("targets"), "{err}");
    }

    #[test]
    fn least_squares_residual_is_orthogonal_to_regressors() {
        let phi = DMatrix::from_fn(20, 3, |t, j| ((t * (j + 2)) as f64 * 0.37).sin());
        let y = DMatrix::from_fn(20, 1, |t, _| (t as f64 * 0.11).cos());
        let w = least_squares(&phi, &y).unwrap();
        let normal = phi.transpose() * (&y - &phi * &w);
        assert!(normal.abs().max() < 1e-12, "{normal}");
    }
}
