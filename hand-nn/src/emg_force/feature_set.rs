//! Which per-channel EMG features feed the network.

use hand_check::InputError;
use std::fmt;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::emg::{Features, EMG_CHANNELS};
use crate::error::{check_count, NnError, Result};

/// The per-channel features taken from the [MAV, RMS, WL, ZC] blocks of
/// the EMG chain, in this order, channel-major; log-variance is
/// ln(RMS² + 1 count²) (the band-passed signal has zero mean, so RMS² is
/// its variance; the 1 count² floor is the int8 quantisation step).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct FeatureSet {
    /// Mean absolute value.
    pub mav: bool,
    /// Root mean square.
    pub rms: bool,
    /// Waveform length.
    pub waveform_length: bool,
    /// Zero crossings.
    pub zero_crossings: bool,
    /// ln(RMS² + 1).
    pub log_variance: bool,
}

/// The names of [`FeatureSet::parse`], in column order.
const NAMES: [&str; 5] = ["mav", "rms", "wl", "zc", "logvar"];

impl FeatureSet {
    /// RMS alone.
    pub const RMS: Self = Self {
        mav: false,
        rms: true,
        waveform_length: false,
        zero_crossings: false,
        log_variance: false,
    };

    /// RMS, WL, ZC and log-variance.
    pub const HUDGINS_LOG_VARIANCE: Self = Self {
        mav: false,
        rms: true,
        waveform_length: true,
        zero_crossings: true,
        log_variance: true,
    };

    fn flags(&self) -> [bool; 5] {
        [
            self.mav,
            self.rms,
            self.waveform_length,
            self.zero_crossings,
            self.log_variance,
        ]
    }

    /// Features per channel.
    pub fn per_channel(&self) -> usize {
        self.flags().iter().filter(|f| **f).count()
    }

    /// Network inputs: 8 channels × [`FeatureSet::per_channel`].
    pub fn inputs(&self) -> usize {
        EMG_CHANNELS * self.per_channel()
    }

    /// Parses a comma-separated list of `mav`, `rms`, `wl`, `zc`, `logvar`.
    pub fn parse(text: &str) -> Result<Self> {
        let mut flags = [false; 5];
        for name in text.split(',').map(str::trim) {
            let k = NAMES.iter().position(|n| *n == name).ok_or_else(|| {
                NnError::Input(InputError::InvalidParameter {
                    what: "feature set".into(),
                    reason: format!("`{name}` is not one of {}", NAMES.join(", ")),
                })
            })?;
            flags[k] = true;
        }
        let [mav, rms, waveform_length, zero_crossings, log_variance] = flags;
        let set = Self {
            mav,
            rms,
            waveform_length,
            zero_crossings,
            log_variance,
        };
        set.validate()?;
        Ok(set)
    }

    /// Errors on an empty set.
    pub fn validate(&self) -> Result<()> {
        if self.per_channel() == 0 {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "feature set".into(),
                reason: "no feature chosen".into(),
            }));
        }
        Ok(())
    }

    /// The chosen features of one block row `block` (32 entries,
    /// channel-major [MAV, RMS, WL, ZC]) into `out`
    /// ([`FeatureSet::inputs`] entries, channel-major). Allocates nothing.
    pub fn select_into(&self, block: &[f64], out: &mut [f64]) -> Result<()> {
        let f = Features::COUNT;
        check_count(
            "EMG feature block",
            "entries",
            f * EMG_CHANNELS,
            block.len(),
        )?;
        check_count("selected EMG features", "entries", self.inputs(), out.len())?;
        self.validate()?;
        let flags = self.flags();
        let mut j = 0;
        for c in 0..EMG_CHANNELS {
            for (q, _) in flags.iter().enumerate().filter(|(_, on)| **on) {
                out[j] = match q {
                    4 => (block[f * c + 1].powi(2) + 1.0).ln(),
                    _ => block[f * c + q],
                };
                j += 1;
            }
        }
        Ok(())
    }

    /// The chosen columns of `blocks` (W × 32, channel-major [MAV, RMS,
    /// WL, ZC]), channel-major (W × [`FeatureSet::inputs`]): row by row
    /// [`FeatureSet::select_into`].
    pub fn select(&self, blocks: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        check_count(
            "EMG feature blocks",
            "columns",
            Features::COUNT * EMG_CHANNELS,
            blocks.ncols(),
        )?;
        let mut x = DMatrix::zeros(blocks.nrows(), self.inputs());
        let mut block = vec![0.0; blocks.ncols()];
        let mut row = vec![0.0; self.inputs()];
        for i in 0..blocks.nrows() {
            block
                .iter_mut()
                .zip(blocks.row(i).iter())
                .for_each(|(b, v)| *b = *v);
            self.select_into(&block, &mut row)?;
            x.row_mut(i).iter_mut().zip(&row).for_each(|(x, v)| *x = *v);
        }
        Ok(x)
    }
}

impl fmt::Display for FeatureSet {
    /// The names joined by `+`, e.g. `rms+wl+zc+logvar`.
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = NAMES
            .iter()
            .zip(self.flags())
            .filter(|(_, on)| *on)
            .map(|(n, _)| *n)
            .collect();
        write!(out, "{}", names.join("+"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn selection_takes_the_named_columns_channel_major() {
        let blocks = DMatrix::from_fn(2, 32, |i, j| (10 * i + j) as f64);
        let set = FeatureSet::parse("rms,zc,logvar").unwrap();
        assert_eq!(set.to_string(), "rms+zc+logvar");
        let x = set.select(&blocks).unwrap();
        assert_eq!(x.ncols(), 24);
        // Channel 2 of window 1: RMS is column 9, ZC column 11.
        assert_eq!(x[(1, 6)], 19.0);
        assert_eq!(x[(1, 7)], 21.0);
        assert_eq!(x[(1, 8)], (19.0f64 * 19.0 + 1.0).ln());
        assert!(FeatureSet::parse("rms,foo").is_err());
        assert!(FeatureSet::parse("").is_err());
        assert_eq!(FeatureSet::RMS.select(&blocks).unwrap()[(0, 7)], 29.0);
    }
}
