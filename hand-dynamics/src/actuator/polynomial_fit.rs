//! Polynomials and their least-squares fit to measured pairs (x_i, y_i).
//!
//! The fit solves min_a Σ_i (y_i − Σ_k a_k x_i^k)² by a QR factorisation of
//! the Vandermonde matrix of the centred and scaled abscissae
//! t_i = (x_i − x̄)/s, s = max_i |x_i − x̄|, so that |t_i| ≤ 1 and the columns
//! 1, t, t², … stay well conditioned (raw currents of hundreds of mA would
//! give columns spanning ten orders of magnitude at degree 3). The normal
//! equations are never formed.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::error::{DynamicsError, Result};
use hand_check::invalid;

/// p(x) = Σ_k a_k x^k with the coefficients a_0, a_1, … in ascending powers.
///
/// ```
/// use hand_dynamics::actuator::Polynomial;
/// // The paper prints ω = −4.47·10⁻⁴ C² + 0.503 C − 38.27 highest power first.
/// let p = Polynomial::from_descending(&[-4.47e-4, 0.503, -38.27]).unwrap();
/// assert!((p.eval(100.0) - (-4.47 + 50.3 - 38.27)).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Polynomial {
    coefficients: Vec<f64>,
}

impl Polynomial {
    /// The polynomial Σ_k `coefficients[k]` x^k. Errors when the list is
    /// empty or holds NaN/∞.
    pub fn new(coefficients: Vec<f64>) -> Result<Self> {
        if coefficients.is_empty() {
            return Err(invalid(
                "polynomial coefficients",
                "at least one coefficient is needed",
            )
            .into());
        }
        hand_check::check_finite("polynomial coefficients", &coefficients)?;
        Ok(Self { coefficients })
    }

    /// The polynomial with coefficients listed from the highest power down,
    /// as printed in papers and returned by Matlab's `polyfit`.
    pub fn from_descending(coefficients: &[f64]) -> Result<Self> {
        Self::new(coefficients.iter().rev().copied().collect())
    }

    /// Coefficients a_0, a_1, …, a_d in ascending powers.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// The degree d (number of coefficients − 1).
    pub fn degree(&self) -> usize {
        self.coefficients.len() - 1
    }

    /// p(x) by Horner's rule.
    pub fn eval(&self, x: f64) -> f64 {
        self.coefficients
            .iter()
            .rev()
            .fold(0.0, |acc, a| acc * x + a)
    }

    /// p′(x) = Σ_k k a_k x^(k−1), by Horner's rule.
    pub fn derivative(&self, x: f64) -> f64 {
        self.coefficients
            .iter()
            .enumerate()
            .skip(1)
            .rev()
            .fold(0.0, |acc, (k, a)| acc * x + k as f64 * a)
    }

    /// The polynomial q(x) = `output_scale` · p(`input_scale` · x), i.e.
    /// b_k = `output_scale` · a_k · `input_scale`^k. Converts a law fitted in
    /// one pair of units into another, e.g. mA → A with `input_scale` = 1000.
    pub fn rescaled(&self, input_scale: f64, output_scale: f64) -> Result<Self> {
        let mut power = 1.0;
        Self::new(
            self.coefficients
                .iter()
                .map(|a| {
                    let b = output_scale * a * power;
                    power *= input_scale;
                    b
                })
                .collect(),
        )
    }
}

/// The outcome of [`fit_polynomial`]: the polynomial and how well it fits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PolynomialFit {
    /// The least-squares polynomial, in powers of the raw x.
    pub polynomial: Polynomial,
    /// r_i = y_i − p(x_i), in the order of the samples.
    pub residuals: Vec<f64>,
    /// RSS = Σ_i r_i².
    pub residual_sum_of_squares: f64,
    /// R² = 1 − RSS / Σ_i (y_i − ȳ)² (1 when every y_i is equal and fitted exactly).
    pub r_squared: f64,
    /// √(RSS / n).
    pub rms_error: f64,
}

/// Least-squares polynomial of degree `degree` through the pairs
/// (`x[i]`, `y[i]`): minimises Σ_i (y_i − p(x_i))².
///
/// With t = (x − x̄)/s the Vandermonde matrix V_ik = t_i^k (n × (d+1)) is
/// factorised V = Q R; the coefficients c in powers of t solve R c = Qᵀ y,
/// and are expanded back to powers of x by the binomial theorem:
/// a_j = Σ_{k ≥ j} c_k s^(−k) C(k, j) (−x̄)^(k−j).
///
/// The result is stored in raw powers of x. For data in a narrow band far
/// from the origin (s ≪ |x̄|) at a high degree, evaluating that raw form
/// loses about (|x̄|/s)^d ulps; fit in shifted units then (for drive
/// currents of 0.1–0.6 A or 100–600 mA at degree ≤ 3 the loss is below
/// 1e-9 relative, see the tests).
///
/// Errors name the offending argument: lengths that differ, NaN/∞, fewer than
/// d + 1 points, or fewer than d + 1 distinct abscissae (a rank-deficient V).
///
/// ```
/// use hand_dynamics::actuator::fit_polynomial;
/// let x = [0.0, 1.0, 2.0, 3.0];
/// let y: Vec<f64> = x.iter().map(|x| 1.0 - 2.0 * x + 0.5 * x * x).collect();
/// let fit = fit_polynomial(&x, &y, 2).unwrap();
/// let a = fit.polynomial.coefficients();
/// assert!((a[0] - 1.0).abs() < 1e-12 && (a[1] + 2.0).abs() < 1e-12 && (a[2] - 0.5).abs() < 1e-12);
/// assert!(fit.residual_sum_of_squares < 1e-20);
/// ```
pub fn fit_polynomial(x: &[f64], y: &[f64], degree: usize) -> Result<PolynomialFit> {
    hand_check::check_len("fit ordinates y", x.len(), y.len())?;
    hand_check::check_finite("fit abscissae x", x)?;
    hand_check::check_finite("fit ordinates y", y)?;
    let n = x.len();
    let columns = degree + 1;
    if n < columns {
        return Err(invalid(
            "fit samples",
            format!("{n} points cannot determine a polynomial of degree {degree} (need at least {columns})"),
        ).into());
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let scale = x.iter().map(|v| (v - mean).abs()).fold(0.0, f64::max);
    if scale == 0.0 && degree > 0 {
        return Err(invalid(
            "fit abscissae x",
            format!("all {n} values equal {mean}; a degree {degree} fit needs distinct x"),
        )
        .into());
    }
    let scale = if scale == 0.0 { 1.0 } else { scale };
    let vandermonde = DMatrix::from_fn(n, columns, |i, k| ((x[i] - mean) / scale).powi(k as i32));
    let (q, r) = vandermonde.qr().unpack();
    let largest = (0..columns).map(|k| r[(k, k)].abs()).fold(0.0, f64::max);
    if let Some(k) = (0..columns).find(|&k| r[(k, k)].abs() <= 1e-12 * largest) {
        return Err(DynamicsError::Singular(format!(
            "Vandermonde matrix of the fit (column t^{k}: fewer than {columns} distinct abscissae)"
        )));
    }
    let rhs = q.transpose() * DVector::from_column_slice(y);
    let centred = r
        .solve_upper_triangular(&rhs)
        .ok_or_else(|| DynamicsError::Singular("R factor of the polynomial fit".into()))?;
    let polynomial = Polynomial::new(uncentre(centred.as_slice(), mean, scale))?;
    let residuals: Vec<f64> = x
        .iter()
        .zip(y)
        .map(|(&xi, &yi)| yi - polynomial.eval(xi))
        .collect();
    let rss: f64 = residuals.iter().map(|r| r * r).sum();
    let y_mean = y.iter().sum::<f64>() / n as f64;
    let tss: f64 = y.iter().map(|v| (v - y_mean).powi(2)).sum();
    let r_squared = if tss > 0.0 {
        1.0 - rss / tss
    } else if rss == 0.0 {
        1.0
    } else {
        0.0
    };
    Ok(PolynomialFit {
        polynomial,
        residuals,
        residual_sum_of_squares: rss,
        r_squared,
        rms_error: (rss / n as f64).sqrt(),
    })
}

/// a_j = Σ_{k ≥ j} c_k s^(−k) C(k, j) (−m)^(k−j): Σ_k c_k ((x − m)/s)^k in
/// powers of x.
fn uncentre(centred: &[f64], mean: f64, scale: f64) -> Vec<f64> {
    let d = centred.len();
    let mut out = vec![0.0; d];
    for (k, c) in centred.iter().enumerate() {
        let ck = c / scale.powi(k as i32);
        let mut binomial = 1.0;
        for (j, o) in out.iter_mut().enumerate().take(k + 1) {
            *o += ck * binomial * (-mean).powi((k - j) as i32);
            binomial *= (k - j) as f64 / (j + 1) as f64;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivative_matches_a_central_difference() {
        let p = Polynomial::new(vec![0.3, -1.2, 0.7, 2.0]).unwrap();
        for x in [-1.5, 0.0, 0.4, 2.0] {
            let h = 1e-6;
            let fd = (p.eval(x + h) - p.eval(x - h)) / (2.0 * h);
            assert!((p.derivative(x) - fd).abs() < 1e-7, "x = {x}");
        }
    }

    #[test]
    fn rescaled_is_the_composition() {
        let p = Polynomial::new(vec![1.0, -2.0, 3.0, 0.5]).unwrap();
        let q = p.rescaled(1000.0, 0.25).unwrap();
        for x in [0.0, 1e-3, 0.2, -0.4] {
            let expect = 0.25 * p.eval(1000.0 * x);
            assert!((q.eval(x) - expect).abs() <= 1e-12 * expect.abs().max(1.0));
        }
    }

    #[test]
    fn exact_cubic_far_from_the_origin_is_recovered() {
        // Abscissae around 400 with spread 300, as drive currents in mA: the
        // raw Vandermonde would have a condition number of ~1e11.
        let truth = [-1.186, 0.015, -3.825e-5, 4.455e-8];
        let p = Polynomial::new(truth.to_vec()).unwrap();
        let x: Vec<f64> = (0..20).map(|i| 120.0 + 25.0 * i as f64).collect();
        let y: Vec<f64> = x.iter().map(|&v| p.eval(v)).collect();
        let fit = fit_polynomial(&x, &y, 3).unwrap();
        for (a, t) in fit.polynomial.coefficients().iter().zip(truth) {
            assert!((a - t).abs() <= 1e-9 * t.abs(), "{a} vs {t}");
        }
        assert!(fit.rms_error < 1e-12);
        assert!((fit.r_squared - 1.0).abs() < 1e-12);
    }

    #[test]
    fn residuals_are_orthogonal_to_the_basis() {
        // The least-squares optimality condition Vᵀ r = 0.
        let x = [0.1, 0.5, 0.9, 1.3, 2.0, 2.2, 3.1];
        let y = [1.0, 0.2, -0.3, 0.8, 1.9, 1.5, 4.0];
        let fit = fit_polynomial(&x, &y, 2).unwrap();
        for k in 0..3 {
            let dot: f64 = x
                .iter()
                .zip(&fit.residuals)
                .map(|(xi, r)| xi.powi(k) * r)
                .sum();
            assert!(dot.abs() < 1e-10, "power {k}: {dot}");
        }
        let rss: f64 = fit.residuals.iter().map(|r| r * r).sum();
        assert!((rss - fit.residual_sum_of_squares).abs() < 1e-14);
        assert!(fit.r_squared > 0.0 && fit.r_squared < 1.0);
    }

    #[test]
    fn bad_input_is_named() {
        let msg = |r: Result<PolynomialFit>| r.unwrap_err().to_string();
        assert!(msg(fit_polynomial(&[1.0, 2.0], &[1.0, 2.0], 2)).contains("fit samples"));
        assert!(msg(fit_polynomial(&[1.0, 2.0, 3.0], &[1.0, 2.0], 1)).contains("fit ordinates y"));
        assert!(msg(fit_polynomial(&[1.0, f64::NAN], &[1.0, 2.0], 1)).contains("fit abscissae x"));
        assert!(
            msg(fit_polynomial(&[2.0, 2.0, 2.0], &[1.0, 2.0, 3.0], 1)).contains("fit abscissae x")
        );
        assert!(msg(fit_polynomial(&[1.0, 1.0, 2.0], &[1.0, 2.0, 3.0], 2)).contains("Vandermonde"));
        assert!(Polynomial::new(vec![])
            .unwrap_err()
            .to_string()
            .contains("polynomial coefficients"));
    }
}
