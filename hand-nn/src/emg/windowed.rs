//! From a [`Recording`] to a feature matrix and aligned force targets.
//!
//! The EMG runs through the Myo chain of [`crate::emg::process_batch`]
//! (notch, band-pass, windowed MAV/RMS/WL/ZC per channel, channel-major,
//! 4·8 = 32 columns). For the EMG window of rows [s, s + w) the force
//! target is the mean of the **measured** force samples (those with
//! [`Recording::force_valid`]) in the rows [s + L, s + L + w), L being the
//! EMG → force delay (`lag`, in rows; EMG leads force):
//!
//! F_j = (1/|M_j|) Σ_{t ∈ M_j} F(t),  M_j = {t ∈ [s + L, s + L + w) : valid(t)}.
//!
//! A window is dropped when |M_j| < ⌈ρ·w⌉ (ρ = `min_measured_fraction`) or
//! when its force window runs past the end of the recording. The
//! interpolated force values of the loader are never used.
//!
//! # Window choice
//!
//! The rows come at ≈200–240 Hz, but the EMG is a sample-and-hold of the Myo
//! stream (≈3 650 distinct EMG vectors in ≈12 150 rows, one new vector
//! every ≈3.3 rows). A 200 ms window of 40 rows holds only ≈12 distinct EMG
//! samples, so the default is 80 rows (≈400 ms, ≈24 distinct samples) every
//! 20 rows (≈100 ms). The grip force varies below ≈1 Hz (the data set's own
//! low-pass), so a 400 ms window does not blur it.

use hand_check::InputError;
use std::ops::Range;

use nalgebra::{DMatrix, DVector};

use crate::emg::{process_batch, EmgConfig, Recording, EMG_CHANNELS};
use crate::error::{NnError, Result};
use crate::scaling::MinMaxScaler;

/// Settings of [`windowed_dataset`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub struct FeatureConfig {
    /// The EMG chain (its `window` and `hop` are the feature window w and hop).
    pub emg: EmgConfig,
    /// ρ: least share of measured force samples in a force window (0 < ρ ≤ 1).
    pub min_measured_fraction: f64,
    /// L: delay of the force window after the EMG window, in rows.
    pub lag: usize,
}

impl Default for FeatureConfig {
    /// [`EmgConfig::myo_200hz`] with w = 80 rows and hop = 20 rows, ρ = 0.5
    /// (every file has 15–35 % corrupted force polls), L = 0.
    fn default() -> Self {
        Self {
            emg: EmgConfig {
                window: 80,
                hop: 20,
                ..EmgConfig::myo_200hz()
            },
            min_measured_fraction: 0.5,
            lag: 0,
        }
    }
}

impl FeatureConfig {
    /// The same settings with delay `lag` rows.
    pub fn with_lag(&self, lag: usize) -> Self {
        Self {
            lag,
            ..self.clone()
        }
    }

    /// Checks ρ ∈ (0, 1] and the EMG chain.
    pub fn validate(&self) -> Result<()> {
        if !(self.min_measured_fraction > 0.0 && self.min_measured_fraction <= 1.0) {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "min_measured_fraction".into(),
                reason: format!("{} is not in (0, 1]", self.min_measured_fraction),
            }));
        }
        self.emg.validate()
    }
}

/// The windows of one recording that survived, with their targets.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowedData {
    /// Recording name (file stem).
    pub name: String,
    /// Features, one row per kept window (W × 32), channel-major
    /// [MAV, RMS, WL, ZC] per channel.
    pub features: DMatrix<f64>,
    /// Mean measured force of each kept window, sensor counts (length W).
    pub force: DVector<f64>,
    /// First EMG row of each kept window.
    pub window_starts: Vec<usize>,
    /// Windows the EMG chain produced before dropping.
    pub windows_total: usize,
}

impl WindowedData {
    /// Number of kept windows W.
    pub fn len(&self) -> usize {
        self.force.len()
    }

    /// Whether no window was kept.
    pub fn is_empty(&self) -> bool {
        self.force.is_empty()
    }

    /// Windows dropped for too few measured force samples or a force
    /// window past the end.
    pub fn dropped(&self) -> usize {
        self.windows_total - self.len()
    }

    /// The kept windows `rows` (indices into this data set).
    pub fn select(&self, rows: &[usize]) -> Self {
        Self {
            name: self.name.clone(),
            features: self.features.select_rows(rows),
            force: self.force.select_rows(rows),
            window_starts: rows.iter().map(|&r| self.window_starts[r]).collect(),
            windows_total: rows.len(),
        }
    }
}

/// Checks the settings and that the EMG `emg` of recording `name` has the
/// 8 Myo channels and the chain's sample rate; the error names the recording.
pub fn check_emg(
    name: &str,
    emg: &DMatrix<f64>,
    sample_rate_hz: f64,
    config: &FeatureConfig,
) -> Result<()> {
    config.validate()?;
    if emg.ncols() != EMG_CHANNELS {
        return Err(NnError::Input(InputError::LengthMismatch {
            what: format!("EMG of recording {name}"),
            unit: Some("channels"),
            expected: EMG_CHANNELS,
            got: emg.ncols(),
        }));
    }
    if (sample_rate_hz - config.emg.sample_rate_hz).abs() > 1e-9 {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: format!("sample rate of recording {name}"),
            reason: format!(
                "{sample_rate_hz} Hz, the EMG chain is set for {} Hz",
                config.emg.sample_rate_hz
            ),
        }));
    }
    Ok(())
}

/// ⌈ρ·w⌉ (at least 1): the measured samples a force window needs.
fn measured_needed(config: &FeatureConfig) -> usize {
    ((config.min_measured_fraction * config.emg.window as f64).ceil() as usize).max(1)
}

/// The force target F_j of the EMG window starting at each row of `starts`
/// (see the module documentation): the mean measured force of the rows
/// [s + L, s + L + w), `None` when fewer than ⌈ρ·w⌉ of them are measured
/// or the force window runs past the end. Reads only the force.
pub fn window_force(
    recording: &Recording,
    starts: &[usize],
    config: &FeatureConfig,
) -> Vec<Option<f64>> {
    let w = config.emg.window;
    let n = recording.n_samples();
    let needed = measured_needed(config);
    starts
        .iter()
        .map(|&s| {
            let (a, b) = (s + config.lag, s + config.lag + w);
            if b > n {
                return None;
            }
            let (sum, count) = (a..b)
                .filter(|&t| recording.force_valid[t])
                .fold((0.0, 0usize), |(sum, c), t| {
                    (sum + recording.force[t], c + 1)
                });
            (count >= needed).then(|| sum / count as f64)
        })
        .collect()
}

/// Windowed features and mean measured force of `recording` (see the module
/// documentation for the formula and the drop rule). Errors name the
/// recording when its sample rate differs from the chain's or no window
/// survives.
pub fn windowed_dataset(recording: &Recording, config: &FeatureConfig) -> Result<WindowedData> {
    check_emg(
        &recording.name,
        &recording.emg,
        recording.sample_rate_hz,
        config,
    )?;
    let batch = process_batch(&config.emg, &recording.emg, None)?;
    let w = config.emg.window;
    let starts_all: Vec<usize> = batch.window_ends.iter().map(|&e| e + 1 - w).collect();
    let targets = window_force(recording, &starts_all, config);
    let mut rows = Vec::new();
    let mut force = Vec::new();
    let mut starts = Vec::new();
    for (j, target) in targets.iter().enumerate() {
        if let Some(f) = target {
            rows.push(j);
            force.push(*f);
            starts.push(starts_all[j]);
        }
    }
    if rows.is_empty() {
        return Err(NnError::InsufficientData {
            what: format!("windowed data of recording {}", recording.name),
            reason: format!(
                "none of {} windows has {} measured force samples",
                batch.window_ends.len(),
                measured_needed(config)
            ),
        });
    }
    Ok(WindowedData {
        name: recording.name.clone(),
        features: batch.features.select_rows(&rows),
        force: DVector::from_vec(force),
        window_starts: starts,
        windows_total: batch.window_ends.len(),
    })
}

/// F* = (F − min F)/(max F − min F); errors on a constant force.
pub fn normalise_force(force: &DVector<f64>) -> Result<DVector<f64>> {
    let (lo, hi) = (force.min(), force.max());
    if hi <= lo {
        return Err(NnError::InsufficientData {
            what: "force normalisation".into(),
            reason: "the force is constant".into(),
        });
    }
    Ok(force.map(|f| (f - lo) / (hi - lo)))
}

/// Min–max scales every row of `features` with the range of the rows `fit`.
pub fn scale_per_session(features: &DMatrix<f64>, fit: Range<usize>) -> Result<DMatrix<f64>> {
    let rows: Vec<usize> = fit.collect();
    MinMaxScaler::fit(&features.select_rows(&rows))?.transform(features)
}
