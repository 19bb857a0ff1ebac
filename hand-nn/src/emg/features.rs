//! Time-domain EMG features over sliding windows (Hudgins' set): mean
//! absolute value, root mean square, waveform length, zero crossings.

use crate::error::{NnError, Result};
use hand_check::InputError;

/// Mean absolute value MAV = (1/N) Σ |x_i|.
pub fn mav(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    x.iter().map(|v| v.abs()).sum::<f64>() / x.len() as f64
}

/// Root mean square RMS = √((1/N) Σ x_i²).
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Waveform length WL = Σ_{i≥1} |x_i − x_{i−1}|.
pub fn waveform_length(x: &[f64]) -> f64 {
    x.windows(2).map(|w| (w[1] - w[0]).abs()).sum()
}

/// Zero crossings with a noise threshold: the number of i with
/// x_i · x_{i−1} < 0 and |x_i − x_{i−1}| ≥ `threshold`.
pub fn zero_crossings(x: &[f64], threshold: f64) -> usize {
    x.windows(2)
        .filter(|w| w[0] * w[1] < 0.0 && (w[1] - w[0]).abs() >= threshold)
        .count()
}

/// The four features of one window of one channel.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Features {
    /// [`mav`].
    pub mav: f64,
    /// [`rms`].
    pub rms: f64,
    /// [`waveform_length`].
    pub waveform_length: f64,
    /// [`zero_crossings`] (as a real number, for feature vectors).
    pub zero_crossings: f64,
}

impl Features {
    /// Number of features per channel.
    pub const COUNT: usize = 4;

    /// Features of `window` with zero-crossing threshold `zc_threshold`.
    pub fn compute(window: &[f64], zc_threshold: f64) -> Self {
        Self {
            mav: mav(window),
            rms: rms(window),
            waveform_length: waveform_length(window),
            zero_crossings: zero_crossings(window, zc_threshold) as f64,
        }
    }

    /// [MAV, RMS, WL, ZC].
    pub fn to_array(self) -> [f64; 4] {
        [
            self.mav,
            self.rms,
            self.waveform_length,
            self.zero_crossings,
        ]
    }
}

/// Checks a window length (≥ 2), hop (≥ 1) and threshold (finite, ≥ 0).
pub fn check_window(window: usize, hop: usize, zc_threshold: f64) -> Result<()> {
    if window < 2 {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: "feature window".into(),
            reason: format!("must span at least 2 samples, got {window}"),
        }));
    }
    if hop == 0 {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: "feature hop".into(),
            reason: "must be at least 1 sample".into(),
        }));
    }
    if !(zc_threshold.is_finite() && zc_threshold >= 0.0) {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: "zero-crossing threshold".into(),
            reason: format!("must be finite and ≥ 0, got {zc_threshold}"),
        }));
    }
    Ok(())
}

/// Batch features of the windows x[s .. s + window] for s = 0, hop, 2·hop, …
/// while s + window ≤ len (window w ends at sample s + window − 1).
pub fn windowed_features(
    x: &[f64],
    window: usize,
    hop: usize,
    zc_threshold: f64,
) -> Result<Vec<Features>> {
    check_window(window, hop, zc_threshold)?;
    if x.len() < window {
        return Ok(Vec::new());
    }
    Ok((0..=x.len() - window)
        .step_by(hop)
        .map(|s| Features::compute(&x[s..s + window], zc_threshold))
        .collect())
}

/// Streaming form of [`windowed_features`]: a ring buffer of the last
/// `window` samples that yields the features of the same windows, sample by
/// sample, with identical arithmetic. [`FeatureWindow::push`] allocates
/// nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureWindow {
    ring: Vec<f64>,
    ordered: Vec<f64>,
    next: usize,
    seen: usize,
    hop: usize,
    zc_threshold: f64,
}

impl FeatureWindow {
    /// A window of `window` samples emitting every `hop` samples.
    pub fn new(window: usize, hop: usize, zc_threshold: f64) -> Result<Self> {
        check_window(window, hop, zc_threshold)?;
        Ok(Self {
            ring: vec![0.0; window],
            ordered: vec![0.0; window],
            next: 0,
            seen: 0,
            hop,
            zc_threshold,
        })
    }

    /// Window length.
    pub fn window(&self) -> usize {
        self.ring.len()
    }

    /// Empties the window.
    pub fn reset(&mut self) {
        self.next = 0;
        self.seen = 0;
    }

    /// Adds one sample; returns the features when a window ends here
    /// (after sample t = window − 1 + j·hop, counting from 0).
    pub fn push(&mut self, x: f64) -> Option<Features> {
        let w = self.ring.len();
        self.ring[self.next] = x;
        self.next = (self.next + 1) % w;
        self.seen += 1;
        if self.seen < w || !(self.seen - w).is_multiple_of(self.hop) {
            return None;
        }
        let (newer, older) = self.ring.split_at(self.next);
        self.ordered[..older.len()].copy_from_slice(older);
        self.ordered[older.len()..].copy_from_slice(newer);
        Some(Features::compute(&self.ordered, self.zc_threshold))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn features_of_a_known_window() {
        let x = [1.0, -2.0, 3.0, 0.5, 0.4, -0.1];
        assert!((mav(&x) - 7.0 / 6.0).abs() < 1e-15);
        assert!((rms(&x) - (14.42f64 / 6.0).sqrt()).abs() < 1e-15);
        assert!((waveform_length(&x) - (3.0 + 5.0 + 2.5 + 0.1 + 0.5)).abs() < 1e-15);
        assert_eq!(zero_crossings(&x, 0.0), 3);
        // the 0.4 → −0.1 crossing is smaller than the 1.0 threshold
        assert_eq!(zero_crossings(&x, 1.0), 2);
        // a sine of 5 periods over 100 samples crosses 10 times (minus ends)
        let s: Vec<f64> = (0..100)
            .map(|n| (2.0 * std::f64::consts::PI * 5.0 * (n as f64 + 0.5) / 100.0).sin())
            .collect();
        assert_eq!(zero_crossings(&s, 0.0), 9);
        assert!((rms(&s) - 0.5f64.sqrt()).abs() < 1e-12);
        // midpoint samples of |sin| over a half period of 10 samples
        let expected = 1.0 / (10.0 * (std::f64::consts::PI / 20.0).sin());
        assert!((mav(&s) - expected).abs() < 1e-12);
    }

    #[test]
    fn streaming_windows_equal_batch_windows() {
        let x: Vec<f64> = (0..503)
            .map(|n| ((n * n) as f64 * 0.013).sin() * 3.0)
            .collect();
        for (window, hop) in [(50, 10), (7, 7), (32, 5), (2, 1)] {
            let batch = windowed_features(&x, window, hop, 0.05).unwrap();
            let mut stream = FeatureWindow::new(window, hop, 0.05).unwrap();
            let streamed: Vec<Features> = x.iter().filter_map(|&v| stream.push(v)).collect();
            assert_eq!(streamed.len(), (x.len() - window) / hop + 1);
            assert_eq!(streamed.len(), batch.len());
            for (a, b) in streamed.iter().zip(&batch) {
                for (u, v) in a.to_array().iter().zip(b.to_array()) {
                    assert!((u - v).abs() <= 1e-12, "{a:?} vs {b:?}");
                }
            }
        }
        assert!(FeatureWindow::new(1, 1, 0.0).is_err());
        let err = windowed_features(&x, 10, 0, 0.0).unwrap_err();
        assert!(err.to_string().contains("hop"), "{err}");
    }
}
