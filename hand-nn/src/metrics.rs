//! Regression error metrics: MAE, RMSE, R² and the "prediction accuracy" of
//! the source study, and all four together ([`Metrics`]).
//!
//! Every function takes the true values t and the predictions y as slices of
//! equal, non-zero length (one output channel; apply per column for several)
//! and returns an error naming a length mismatch, empty or non-finite data.

use crate::error::{check_count, check_finite, NnError, Result};

fn check(truth: &[f64], predicted: &[f64]) -> Result<()> {
    if truth.is_empty() {
        return Err(NnError::InsufficientData {
            what: "metric".into(),
            reason: "no true values".into(),
        });
    }
    check_count("predictions", "values", truth.len(), predicted.len())?;
    check_finite("true values", truth)?;
    Ok(check_finite("predictions", predicted)?)
}

/// Mean absolute error MAE = (1/N) Σ |yᵢ − tᵢ|.
pub fn mae(truth: &[f64], predicted: &[f64]) -> Result<f64> {
    check(truth, predicted)?;
    let sum: f64 = truth
        .iter()
        .zip(predicted)
        .map(|(t, y)| (y - t).abs())
        .sum();
    Ok(sum / truth.len() as f64)
}

/// Mean squared error MSE = (1/N) Σ (yᵢ − tᵢ)² (no ½, the scale of the
/// training cost of [`crate::MseObjective`]).
pub fn mse(truth: &[f64], predicted: &[f64]) -> Result<f64> {
    check(truth, predicted)?;
    let sum: f64 = truth
        .iter()
        .zip(predicted)
        .map(|(t, y)| (y - t).powi(2))
        .sum();
    Ok(sum / truth.len() as f64)
}

/// Root mean squared error RMSE = √((1/N) Σ (yᵢ − tᵢ)²).
pub fn rmse(truth: &[f64], predicted: &[f64]) -> Result<f64> {
    mse(truth, predicted).map(f64::sqrt)
}

/// Coefficient of determination R² = 1 − Σ (yᵢ − tᵢ)² / Σ (tᵢ − t̄)².
/// 1 is a perfect fit, 0 is no better than predicting the mean t̄, and it is
/// negative for worse predictions. Errors when the true values are constant
/// (Σ (tᵢ − t̄)² = 0).
pub fn r_squared(truth: &[f64], predicted: &[f64]) -> Result<f64> {
    check(truth, predicted)?;
    let mean = truth.iter().sum::<f64>() / truth.len() as f64;
    let ss_tot: f64 = truth.iter().map(|t| (t - mean).powi(2)).sum();
    if ss_tot <= 0.0 {
        return Err(NnError::InsufficientData {
            what: "R²".into(),
            reason: "the true values are constant".into(),
        });
    }
    let ss_res: f64 = truth
        .iter()
        .zip(predicted)
        .map(|(t, y)| (y - t).powi(2))
        .sum();
    Ok(1.0 - ss_res / ss_tot)
}

/// The "prediction accuracy %" reported by the source study, defined here as
///
/// accuracy = 100 · (1 − MAE / (max tᵢ − min tᵢ)),
///
/// i.e. one minus the MAE expressed as a fraction of the range of the true
/// values, in percent.
///
/// **Caveat.** The study reports "prediction accuracy (%)" next to the MAE
/// (88.9 % with MAE 0.12 for the power grasp, 87.8 %/0.15, 89.8 %/0.11,
/// 88.2 %/0.14) without defining either the accuracy or the MAE's units.
/// This range-normalised form is our reading: if its MAEs are taken as
/// fractions of the force range, it gives 88.0, 85.0, 89.0 and 86.0 %,
/// close to but not the reported values, so the study's own definition
/// differed in some detail. It is not a classification accuracy: it
/// depends on the range of the test data (one outlier in t inflates it; a
/// narrow test range deflates it), it is not comparable across data sets
/// with different ranges, and it goes negative when the
/// MAE exceeds the range. Report MAE/RMSE/R² alongside it. Errors when the
/// true values are constant (zero range).
pub fn prediction_accuracy_percent(truth: &[f64], predicted: &[f64]) -> Result<f64> {
    let e = mae(truth, predicted)?;
    let (lo, hi) = truth
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &t| {
            (lo.min(t), hi.max(t))
        });
    let range = hi - lo;
    if range <= 0.0 {
        return Err(NnError::InsufficientData {
            what: "prediction accuracy".into(),
            reason: "the true values have zero range".into(),
        });
    }
    Ok(100.0 * (1.0 - e / range))
}

/// Test metrics of one recording (force normalised per recording).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Metrics {
    /// 100 (1 − MAE / range of the true test force).
    pub accuracy_percent: f64,
    /// Mean absolute error.
    pub mae: f64,
    /// Root mean squared error.
    pub rmse: f64,
    /// Coefficient of determination.
    pub r_squared: f64,
    /// Test windows.
    pub n_test: usize,
}

impl Metrics {
    /// All four metrics of `predicted` against `truth`.
    pub fn compute(truth: &[f64], predicted: &[f64]) -> Result<Self> {
        Ok(Self {
            accuracy_percent: prediction_accuracy_percent(truth, predicted)?,
            mae: mae(truth, predicted)?,
            rmse: rmse(truth, predicted)?,
            r_squared: r_squared(truth, predicted)?,
            n_test: truth.len(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_values() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let y = [0.5, 1.0, 1.0, 3.5];
        // errors 0.5, 0, −1, 0.5
        assert_eq!(mae(&t, &y).unwrap(), 0.5);
        assert_eq!(mse(&t, &y).unwrap(), 0.375);
        assert!((rmse(&t, &y).unwrap() - 0.375f64.sqrt()).abs() < 1e-15);
        // SS_tot = 5, SS_res = 1.5
        assert!((r_squared(&t, &y).unwrap() - 0.7).abs() < 1e-15);
        // 100 (1 − 0.5/3)
        assert!((prediction_accuracy_percent(&t, &y).unwrap() - 250.0 / 3.0).abs() < 1e-12);
        assert_eq!(prediction_accuracy_percent(&t, &t).unwrap(), 100.0);
        assert_eq!(r_squared(&t, &t).unwrap(), 1.0);
    }

    #[test]
    fn bad_input_is_named() {
        assert!(mae(&[], &[])
            .unwrap_err()
            .to_string()
            .contains("no true values"));
        assert!(mae(&[1.0], &[1.0, 2.0])
            .unwrap_err()
            .to_string()
            .contains("predictions"));
        assert!(rmse(&[f64::NAN], &[1.0])
            .unwrap_err()
            .to_string()
            .contains("true values"));
        assert!(r_squared(&[2.0, 2.0], &[1.0, 2.0])
            .unwrap_err()
            .to_string()
            .contains("constant"));
        assert!(prediction_accuracy_percent(&[2.0, 2.0], &[1.0, 2.0])
            .unwrap_err()
            .to_string()
            .contains("zero range"));
    }
}
