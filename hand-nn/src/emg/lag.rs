//! The EMG → force delay search.
//!
//! For each candidate delay L the windowed data of every training recording
//! is rebuilt with that delay, split per recording into its first 70 % and
//! last 30 % of windows, and a linear least-squares map
//! F̂ = [x, 1]·β (with a 1e-8·N ridge; per-recording min–max scaled features x and force) is fitted
//! on the pooled first parts. The delay with the lowest pooled MAE on the
//! last parts is chosen:
//!
//! L* = argmin_L (1/N_val) Σ |F̂_j(L) − F_j(L)|.
//!
//! Only training recordings are used, so a test recording never influences
//! the chosen delay. The linear proxy is cheap (one least-squares solve per
//! candidate) and sufficient to locate a delay.

use nalgebra::DMatrix;

use super::windowed::{normalise_force, scale_per_session, windowed_dataset, FeatureConfig};
use crate::emg::Recording;
use crate::error::{NnError, Result};
use crate::least_squares::least_squares;

/// The outcome of [`search_lag`].
#[derive(Debug, Clone, PartialEq)]
pub struct LagSearch {
    /// The chosen delay L* in rows.
    pub lag: usize,
    /// (candidate, validation MAE on normalised force) for every candidate.
    pub scores: Vec<(usize, f64)>,
}

/// Chooses the delay among `candidates` (rows) on `recordings` as the module
/// documentation describes; `config.lag` is ignored.
pub fn search_lag(
    recordings: &[&Recording],
    candidates: &[usize],
    config: &FeatureConfig,
) -> Result<LagSearch> {
    if candidates.is_empty() || recordings.is_empty() {
        return Err(NnError::InsufficientData {
            what: "lag search".into(),
            reason: format!(
                "{} candidates, {} recordings",
                candidates.len(),
                recordings.len()
            ),
        });
    }
    let mut scores = Vec::with_capacity(candidates.len());
    for &lag in candidates {
        let cfg = config.with_lag(lag);
        let (mut xt, mut yt, mut xv, mut yv) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for r in recordings {
            let data = windowed_dataset(r, &cfg)?;
            let n_train = (0.7 * data.len() as f64).round() as usize;
            let x = scale_per_session(&data.features, 0..n_train)?;
            let y = normalise_force(&data.force)?;
            for i in 0..data.len() {
                let (xs, ys) = if i < n_train {
                    (&mut xt, &mut yt)
                } else {
                    (&mut xv, &mut yv)
                };
                xs.push(x.row(i).iter().copied().chain([1.0]).collect::<Vec<f64>>());
                ys.push(y[i]);
            }
        }
        let to_matrix = |rows: &[Vec<f64>]| {
            DMatrix::from_fn(rows.len(), rows.first().map_or(0, Vec::len), |i, j| {
                rows[i][j]
            })
        };
        // A tiny ridge term (rows √λ·I with target 0, λ = 1e-8·N) keeps the
        // problem full rank when a feature column is constant.
        let k = xt.first().map_or(0, Vec::len);
        let ridge = (1e-8 * xt.len() as f64).sqrt();
        xt.extend((0..k).map(|j| (0..k).map(|i| if i == j { ridge } else { 0.0 }).collect()));
        yt.extend(std::iter::repeat_n(0.0, k));
        let beta = least_squares(
            &to_matrix(&xt),
            &DMatrix::from_column_slice(yt.len(), 1, &yt),
        )?;
        let pred = to_matrix(&xv) * &beta;
        let mae = yv
            .iter()
            .zip(pred.iter())
            .map(|(t, p)| (t - p).abs())
            .sum::<f64>()
            / yv.len().max(1) as f64;
        scores.push((lag, mae));
    }
    let lag = scores
        .iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(0, |s| s.0);
    Ok(LagSearch { lag, scores })
}
