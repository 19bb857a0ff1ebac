//! Channel-rotation alignment of the armband.
//!
//! The Myo's 8 electrodes sit on a ring; put on again, the ring is turned by
//! some number k of electrode pitches, which permutes the channels
//! circularly. The alignment undoes it: the activation pattern p of a
//! recording ([`activation_pattern`]: mean MAV per channel over its active
//! windows) is shifted by the k that maximises its
//! Pearson correlation with a reference pattern r,
//!
//! k* = argmax_{k ∈ 0..8} corr(rot_k(p), r),  rot_k(p)_c = p_{(c + k) mod 8},
//!
//! and the same rotation is applied to every feature block of the recording.

use nalgebra::DMatrix;

use crate::emg::{Features, EMG_CHANNELS};
use crate::error::{check_count, NnError, Result};

/// The activation pattern of a recording: the mean MAV of each channel over
/// its *active* windows, those whose total MAV Σ_c MAV_{j,c} is at or above
/// its upper quartile (EMG only, no force needed):
///
/// p_c = (1/|A|) Σ_{j ∈ A} MAV_{j,c},  A = {j : Σ_c MAV_{j,c} ≥ Q₀.₇₅}.
///
/// Resting windows carry the electrodes' noise floor, not the muscles'
/// spatial pattern, so they are left out. `features` is W × 32,
/// channel-major [MAV, RMS, WL, ZC].
pub fn activation_pattern(features: &DMatrix<f64>) -> Result<[f64; EMG_CHANNELS]> {
    check_count(
        "EMG feature matrix",
        "columns",
        Features::COUNT * EMG_CHANNELS,
        features.ncols(),
    )?;
    if features.nrows() == 0 {
        return Err(NnError::InsufficientData {
            what: "activation pattern".into(),
            reason: "no feature rows".into(),
        });
    }
    let mav = |j: usize, c: usize| features[(j, Features::COUNT * c)];
    let total: Vec<f64> = (0..features.nrows())
        .map(|j| (0..EMG_CHANNELS).map(|c| mav(j, c)).sum())
        .collect();
    let mut sorted = total.clone();
    sorted.sort_by(f64::total_cmp);
    let q75 = sorted[(3 * (sorted.len() - 1)) / 4];
    let active: Vec<usize> = (0..total.len()).filter(|&j| total[j] >= q75).collect();
    let mut p = [0.0; EMG_CHANNELS];
    for (c, v) in p.iter_mut().enumerate() {
        *v = active.iter().map(|&j| mav(j, c)).sum::<f64>() / active.len() as f64;
    }
    Ok(p)
}

/// Pearson correlation of two patterns (0 if either is constant).
fn correlation(a: &[f64; EMG_CHANNELS], b: &[f64; EMG_CHANNELS]) -> f64 {
    let n = EMG_CHANNELS as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma).powi(2);
        sbb += (y - mb).powi(2);
    }
    if saa > 0.0 && sbb > 0.0 {
        sab / (saa * sbb).sqrt()
    } else {
        0.0
    }
}

/// rot_k(p)_c = p_{(c + k) mod 8}.
fn rotate_pattern(p: &[f64; EMG_CHANNELS], k: usize) -> [f64; EMG_CHANNELS] {
    std::array::from_fn(|c| p[(c + k) % EMG_CHANNELS])
}

/// k* = argmax_k corr(rot_k(pattern), reference) (the smallest k on ties).
pub fn best_rotation(pattern: &[f64; EMG_CHANNELS], reference: &[f64; EMG_CHANNELS]) -> usize {
    let mut best = (0, f64::NEG_INFINITY);
    for k in 0..EMG_CHANNELS {
        let r = correlation(&rotate_pattern(pattern, k), reference);
        if r > best.1 {
            best = (k, r);
        }
    }
    best.0
}

/// One feature row `row` (32 entries) with channel c taken from channel
/// (c + k) mod 8, into `out`: every 4-entry block moves as a whole.
/// Allocates nothing.
pub fn rotate_channels_into(row: &[f64], k: usize, out: &mut [f64]) -> Result<()> {
    let f = Features::COUNT;
    check_count("EMG feature row", "entries", f * EMG_CHANNELS, row.len())?;
    check_count("rotated EMG feature row", "entries", row.len(), out.len())?;
    for c in 0..EMG_CHANNELS {
        let from = f * ((c + k) % EMG_CHANNELS);
        out[f * c..f * (c + 1)].copy_from_slice(&row[from..from + f]);
    }
    Ok(())
}

/// The features with channel c taken from channel (c + k) mod 8, row by
/// row [`rotate_channels_into`].
pub fn rotate_channels(features: &DMatrix<f64>, k: usize) -> Result<DMatrix<f64>> {
    check_count(
        "EMG feature matrix",
        "columns",
        Features::COUNT * EMG_CHANNELS,
        features.ncols(),
    )?;
    let mut rotated = DMatrix::zeros(features.nrows(), features.ncols());
    let mut row = vec![0.0; features.ncols()];
    let mut out = vec![0.0; features.ncols()];
    for i in 0..features.nrows() {
        row.iter_mut()
            .zip(features.row(i).iter())
            .for_each(|(r, v)| *r = *v);
        rotate_channels_into(&row, k, &mut out)?;
        rotated
            .row_mut(i)
            .iter_mut()
            .zip(&out)
            .for_each(|(r, v)| *r = *v);
    }
    Ok(rotated)
}

/// Aligns a set of recordings among themselves and returns (rotations,
/// reference): the first pattern is the initial reference, each other
/// pattern is rotated onto it, and the reference is the mean of the
/// aligned patterns. Recordings seen later (test sessions) are aligned to
/// the returned reference with [`best_rotation`].
pub fn align_to_reference(
    patterns: &[[f64; EMG_CHANNELS]],
) -> Result<(Vec<usize>, [f64; EMG_CHANNELS])> {
    let Some(first) = patterns.first() else {
        return Err(NnError::InsufficientData {
            what: "channel alignment".into(),
            reason: "no activation patterns".into(),
        });
    };
    let rotations: Vec<usize> = patterns.iter().map(|p| best_rotation(p, first)).collect();
    let mut reference = [0.0; EMG_CHANNELS];
    for (p, &k) in patterns.iter().zip(&rotations) {
        for (r, v) in reference.iter_mut().zip(rotate_pattern(p, k)) {
            *r += v / patterns.len() as f64;
        }
    }
    Ok((rotations, reference))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pattern_averages_the_active_quarter() {
        // 8 windows; window j has MAV j + 1 on channel 0 and 1 on channel 1.
        let f = DMatrix::from_fn(8, 32, |j, k| match k {
            0 => (j + 1) as f64,
            4 => 1.0,
            _ => 0.0,
        });
        // Totals 2..9; Q(0.75) by the lower index (3·7)/4 = 5 is 7: windows 5, 6, 7.
        let p = activation_pattern(&f).unwrap();
        assert_eq!(p[0], 7.0);
        assert_eq!(p[1], 1.0);
        assert_eq!(p[2], 0.0);
    }

    #[test]
    fn rotation_of_features_moves_whole_blocks() {
        let f = DMatrix::from_fn(2, 32, |i, j| (100 * i + j) as f64);
        let r = rotate_channels(&f, 3).unwrap();
        assert_eq!(r[(1, 0)], 100.0 + 12.0);
        assert_eq!(r[(0, 4 * 5 + 2)], 2.0);
        assert_eq!(rotate_channels(&r, 5).unwrap(), f);
        assert!(rotate_channels(&DMatrix::zeros(1, 31), 1).is_err());
    }
}
