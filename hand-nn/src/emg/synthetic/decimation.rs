//! Anti-aliased decimation: an even-order Butterworth low-pass built from
//! [`Biquad`] sections, then every D-th sample.
//!
//! A Butterworth low-pass of order N (even) with cut-off fc factors into N/2
//! second-order sections with quality factors Q_k = 1/(2 cos θ_k),
//! θ_k = (2k − 1)π/(2N), k = 1 … N/2. Each section is the bilinear transform
//! (pre-warped, K = tan(π fc/fs)) of ω²/(s² + sω/Q_k + ω²):
//! b = [K², 2K², K²]/D, a = [2(K² − 1), 1 − K/Q_k + K²]/D, D = 1 + K/Q_k + K².
//! The cascade's gain is |H|² = 1/(1 + (tan(ω/2)/K)^{2N}).

use crate::emg::filters::{check_frequency, Biquad};
use crate::error::{NnError, Result};
use hand_check::InputError;

/// Order of the anti-alias filter of [`decimate`].
pub const ANTI_ALIAS_ORDER: usize = 8;

/// Fraction of the output Nyquist frequency where the anti-alias filter
/// has its cut-off (−3 dB): fc = 0.8·fs_out/2.
pub const ANTI_ALIAS_FRACTION: f64 = 0.8;

/// The N/2 sections of an order-N Butterworth low-pass (module formula).
pub fn butterworth_lowpass_sections(order: usize, fs: f64, fc: f64) -> Result<Vec<Biquad>> {
    if order == 0 || !order.is_multiple_of(2) {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: "Butterworth order".into(),
            reason: format!("must be even and ≥ 2, got {order}"),
        }));
    }
    check_frequency("anti-alias cut-off", fc, fs)?;
    let k = (std::f64::consts::PI * fc / fs).tan();
    (1..=order / 2)
        .map(|j| {
            let theta = (2 * j - 1) as f64 * std::f64::consts::PI / (2 * order) as f64;
            let q = 1.0 / (2.0 * theta.cos());
            let d = 1.0 + k / q + k * k;
            let b0 = k * k / d;
            Biquad::new(
                [b0, 2.0 * b0, b0],
                [2.0 * (k * k - 1.0) / d, (1.0 - k / q + k * k) / d],
            )
        })
        .collect()
}

/// Low-passes `input` (from zero state) through the [`ANTI_ALIAS_ORDER`]
/// Butterworth at fc = [`ANTI_ALIAS_FRACTION`]·fs/(2·factor) and keeps
/// samples 0, factor, 2·factor, … (length ⌈N/factor⌉). `factor` = 1 returns
/// the input unchanged.
pub fn decimate(input: &[f64], fs: f64, factor: usize) -> Result<Vec<f64>> {
    if factor == 0 {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: "decimation factor".into(),
            reason: "must be at least 1".into(),
        }));
    }
    if factor == 1 {
        return Ok(input.to_vec());
    }
    let fc = ANTI_ALIAS_FRACTION * fs / (2.0 * factor as f64);
    let sections = butterworth_lowpass_sections(ANTI_ALIAS_ORDER, fs, fc)?;
    let mut a = input.to_vec();
    let mut b = vec![0.0; input.len()];
    for s in &sections {
        s.filter_into(&a, &mut b)?;
        std::mem::swap(&mut a, &mut b);
    }
    Ok(a.into_iter().step_by(factor).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn cascade_gain_is_butterworth() {
        let (fs, fc) = (1000.0, 80.0);
        let sections = butterworth_lowpass_sections(8, fs, fc).unwrap();
        assert_eq!(sections.len(), 4);
        let kk = (PI * fc / fs).tan();
        for f in [0.0, 10.0, 50.0, 80.0, 100.0, 150.0, 300.0] {
            let g: f64 = sections.iter().map(|s| s.gain(f, fs)).product();
            let t = (PI * f / fs).tan();
            let closed = 1.0 / (1.0 + (t / kk).powi(16)).sqrt();
            assert!((g - closed).abs() < 1e-12, "f = {f}: {g} vs {closed}");
        }
        // the order-2 case is the existing 2nd-order Butterworth
        let two = butterworth_lowpass_sections(2, fs, fc).unwrap();
        let reference = Biquad::butterworth_lowpass(fs, fc).unwrap();
        for (x, y) in two[0].numerator().iter().zip(reference.numerator()) {
            assert!((x - y).abs() < 1e-15);
        }
        assert!(butterworth_lowpass_sections(3, fs, fc).is_err());
    }

    #[test]
    fn decimation_keeps_the_band_and_removes_aliases() {
        let fs = 1000.0;
        let n = 20_000;
        let tone = |f: f64| -> Vec<f64> {
            (0..n)
                .map(|k| (2.0 * PI * f * k as f64 / fs).sin())
                .collect()
        };
        let amplitude = |x: &[f64]| {
            let tail = &x[x.len() / 2..];
            (2.0 * tail.iter().map(|v| v * v).sum::<f64>() / tail.len() as f64).sqrt()
        };
        // 20 Hz passes (|H| = 1 − 3e-11), 150 Hz (alias at 50 Hz) is cut by
        // (1 + (tan(0.15π)/tan(0.08π))^16)^{-1/2} ≈ 1/241
        let pass = decimate(&tone(20.0), fs, 5).unwrap();
        assert_eq!(pass.len(), n / 5);
        assert!(
            (amplitude(&pass) - 1.0).abs() < 1e-3,
            "{}",
            amplitude(&pass)
        );
        let alias = decimate(&tone(150.0), fs, 5).unwrap();
        let expected = 1.0 / (1.0 + ((PI * 0.15).tan() / (PI * 0.08).tan()).powi(16)).sqrt();
        assert!(
            (amplitude(&alias) - expected).abs() < 2e-4,
            "{}",
            amplitude(&alias)
        );
        assert!(decimate(&[1.0], fs, 0).is_err());
    }
}
