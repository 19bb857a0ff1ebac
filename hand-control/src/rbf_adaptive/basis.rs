//! The Gaussian basis vectors H(q), Z(z) of the adaptive RBF controller:
//! RPCL centres on normalised samples of a finger's postures (and
//! velocities), evaluated without allocation.

use hand_nn::{rpcl, RpclConfig};
use nalgebra::DMatrix;

use crate::error::{invalid, Result};

/// A Gaussian basis h_i(y) = exp(−‖s(y) − c_i‖² / (2 b_i²)), i = 1…k, on
/// inputs normalised per entry, s_j(y) = (y_j − o_j) / w_j, with the centres
/// c_i and widths b_i found by [`hand_nn::rpcl`] on normalised samples.
///
/// The normalisation puts every input on [−1, 1] over its sampled range, so
/// that one width serves coordinates of different units (rad and rad/s in
/// z = [q; q̇]). RPCL widths are the RMS radius of each unit's region, about
/// a third of the centre spacing on space-filling data, so they are scaled
/// by an overlap factor κ (≈ 3) for a smooth interpolant
/// ([`hand_nn::RpclResult::to_network`]). Units with ‖s − c_i‖² / (2b_i²)
/// > 36 (h_i < 2·10⁻¹⁶) are written as 0 without calling `exp`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct GaussianBasis {
    /// Centres, unit after unit (k × n values).
    centres: Vec<f64>,
    /// 1 / (2 b_i²).
    inverse_widths: Vec<f64>,
    offset: Vec<f64>,
    inverse_scale: Vec<f64>,
    /// Normalised input scratch.
    scratch: Vec<f64>,
}

/// exp(−36) ≈ 2.3·10⁻¹⁶: below the rounding of a sum of units near 1.
const CUTOFF: f64 = 36.0;

impl GaussianBasis {
    /// RPCL on the rows of `samples` (N × n, raw units) after normalising
    /// each column to [−1, 1] over [lower, upper]; `units` initial units,
    /// widths × `overlap`, floored at `min_width` (normalised units).
    pub(crate) fn fit(
        what: &str,
        samples: &DMatrix<f64>,
        lower: &[f64],
        upper: &[f64],
        units: usize,
        overlap: f64,
        seed: u64,
    ) -> Result<Self> {
        let n = samples.ncols();
        let offset: Vec<f64> = (0..n).map(|j| 0.5 * (lower[j] + upper[j])).collect();
        let inverse_scale: Vec<f64> = (0..n)
            .map(|j| {
                let half = 0.5 * (upper[j] - lower[j]);
                if half > 0.0 {
                    1.0 / half
                } else {
                    1.0
                }
            })
            .collect();
        let normalised = DMatrix::from_fn(samples.nrows(), n, |t, j| {
            (samples[(t, j)] - offset[j]) * inverse_scale[j]
        });
        let mut config = RpclConfig::default();
        config.initial_units = units;
        config.max_epochs = 200;
        config.settle_epochs = 20;
        config.refine_epochs = 20;
        config.min_win_fraction = 0.01;
        config.seed = seed;
        let found = rpcl(&normalised, &config)
            .map_err(|e| invalid(format!("RBF basis {what}"), format!("RPCL failed: {e}")))?;
        let k = found.n_units();
        let mut centres = Vec::with_capacity(k * n);
        for i in 0..k {
            centres.extend(found.centres.column(i).iter());
        }
        // A width floor of a tenth of the normalised range keeps a unit that
        // won a single sample from becoming a spike.
        let inverse_widths = found
            .widths
            .iter()
            .map(|&b| {
                let b = (overlap * b).max(0.1);
                1.0 / (2.0 * b * b)
            })
            .collect();
        Ok(Self {
            centres,
            inverse_widths,
            offset,
            inverse_scale,
            scratch: vec![0.0; n],
        })
    }

    /// Number of units k.
    pub(crate) fn len(&self) -> usize {
        self.inverse_widths.len()
    }

    /// Number of inputs n.
    pub(crate) fn inputs(&self) -> usize {
        self.offset.len()
    }

    /// Writes H(y) into `out` (length k); `y` is given in two parts (q and
    /// q̇ of z = [q; q̇], or q and an empty slice). Allocates nothing.
    pub(crate) fn evaluate(&mut self, first: &[f64], second: &[f64], out: &mut [f64]) {
        let n = self.inputs();
        debug_assert_eq!(first.len() + second.len(), n);
        for (j, &v) in first.iter().chain(second).enumerate() {
            self.scratch[j] = (v - self.offset[j]) * self.inverse_scale[j];
        }
        for (i, h) in out.iter_mut().enumerate() {
            let c = &self.centres[i * n..(i + 1) * n];
            let d2: f64 = c
                .iter()
                .zip(&self.scratch)
                .map(|(ci, si)| (si - ci) * (si - ci))
                .sum();
            let a = d2 * self.inverse_widths[i];
            *h = if a > CUTOFF { 0.0 } else { (-a).exp() };
        }
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;

    #[test]
    fn units_follow_the_closed_form_on_normalised_inputs() {
        // 200 samples on a 2-D box [0, 2] × [−10, 10].
        let samples = DMatrix::from_fn(200, 2, |t, j| {
            let u = ((t * 7919 + j * 104_729) % 997) as f64 / 997.0;
            if j == 0 {
                2.0 * u
            } else {
                -10.0 + 20.0 * u
            }
        });
        let mut basis =
            GaussianBasis::fit("test", &samples, &[0.0, -10.0], &[2.0, 10.0], 6, 3.0, 1).unwrap();
        let k = basis.len();
        assert!((1..=6).contains(&k));
        let mut h = vec![0.0; k];
        basis.evaluate(&[0.5], &[4.0], &mut h);
        let s = [(0.5 - 1.0) / 1.0, 4.0 / 10.0];
        for i in 0..k {
            let c = &basis.centres[2 * i..2 * i + 2];
            let d2 = (s[0] - c[0]).powi(2) + (s[1] - c[1]).powi(2);
            let expected = (-d2 * basis.inverse_widths[i]).exp();
            assert!((h[i] - expected).abs() < 1e-15);
        }
    }
}
