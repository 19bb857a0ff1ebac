//! Mean ± standard deviation of a protocol's per-fold or per-subject figures.

use serde::Serialize;

/// Mean and sample standard deviation s = √(Σ (xᵢ − x̄)² / (n − 1)) of n
/// values (s = 0 for n ≤ 1; both NaN for n = 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeanSd {
    /// x̄.
    pub mean: f64,
    /// s.
    pub sd: f64,
    /// n.
    pub n: usize,
}

impl MeanSd {
    /// Mean and standard deviation of `values`.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Self {
        let v: Vec<f64> = values.into_iter().collect();
        let n = v.len();
        if n == 0 {
            return Self {
                mean: f64::NAN,
                sd: f64::NAN,
                n,
            };
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        Self { mean, sd, n }
    }

    /// `mean ± sd` with `digits` decimals.
    pub fn show(&self, digits: usize) -> String {
        format!("{:.digits$} ± {:.digits$}", self.mean, self.sd)
    }
}
