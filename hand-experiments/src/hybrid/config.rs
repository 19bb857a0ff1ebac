//! The inputs of the hybrid experiment: [`HybridConfig`] and where its EMG
//! comes from ([`HybridEmg`]), and the grasp trace of a given length.

use std::path::PathBuf;

use hand_control::glove::GraspTrace;
use hand_control::ForceCalibration;
use serde::Serialize;

use super::{paper, DEFAULT_DURATION_S};
use crate::error::{ExperimentError, Result};

/// Where the EMG comes from (the report's `emg`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum EmgSource {
    /// A real Myo recording (200 Hz).
    Recorded,
    /// hand-nn's motor-unit generator, power grasp, 1 kHz.
    Synthetic,
}

/// What sets a saved model's rest/MVC normalisation.
#[derive(Debug, Clone, PartialEq)]
pub enum CalibrationSource {
    /// A calibration recording of the same person (EMG only).
    Recording(PathBuf),
    /// The first seconds of the played recording (no estimate meanwhile).
    FirstSeconds(f64),
}

/// The EMG played through the pipeline and the network that reads it.
#[derive(Debug, Clone, PartialEq)]
pub enum HybridEmg {
    /// A synthetic power-grasp session at 1 kHz whose force rises when the
    /// hand has closed and falls before the release; the network is read
    /// from `network` (a saved `hand_nn::TrainedMlp`) or trained on four
    /// synthetic sessions.
    Synthetic {
        /// A trained network file; `None` trains one first.
        network: Option<PathBuf>,
    },
    /// The held-out last 30 % of a real recording (protocol (a)), at its
    /// rate; the network is read from `network` or trained on the first
    /// 70 %.
    Recorded {
        /// The recording (`shared/data/emg_grip_force/raw/NN.csv` layout).
        recording: PathBuf,
        /// A trained network file; `None` trains one first.
        network: Option<PathBuf>,
    },
    /// The recording streamed sample by sample through a saved EMG → force
    /// model (`hand_nn::EmgForceModel`).
    Streamed {
        /// The saved model file.
        model: PathBuf,
        /// The recording.
        recording: PathBuf,
        /// What sets the normalisation.
        calibration: CalibrationSource,
    },
}

impl HybridEmg {
    /// The kind of source, as the report names it.
    pub fn source(&self) -> EmgSource {
        match self {
            Self::Synthetic { .. } => EmgSource::Synthetic,
            Self::Recorded { .. } | Self::Streamed { .. } => EmgSource::Recorded,
        }
    }
}

/// The configuration of [`run_hybrid`](super::run_hybrid).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct HybridConfig {
    /// Length of the grasp trace (s), in [1, 120]; its phases scale with it.
    pub duration_s: f64,
    /// F_max (N): the force of a normalised estimate y = 1.
    pub max_force_n: f64,
    /// Seed of the glove trace and the synthetic EMG session.
    pub seed: u64,
    /// The EMG and its network.
    pub emg: HybridEmg,
}

impl Default for HybridConfig {
    /// 4.5 s, F_max = 10 N, seed 0, synthetic EMG with a network trained first.
    fn default() -> Self {
        Self {
            duration_s: DEFAULT_DURATION_S,
            max_force_n: paper::FORCE_RANGE_N,
            seed: 0,
            emg: HybridEmg::Synthetic { network: None },
        }
    }
}

impl HybridConfig {
    /// The configuration with this EMG and the defaults otherwise.
    pub fn new(emg: HybridEmg) -> Self {
        Self {
            emg,
            ..Self::default()
        }
    }

    /// Checks the numbers: the duration in [1, 120] s (`duration`), F_max
    /// positive and finite (`max_force`), a calibration time positive and
    /// finite (`calibration_s`); returns the force calibration.
    pub fn check(&self) -> Result<ForceCalibration> {
        let d = self.duration_s;
        if !(d.is_finite() && (1.0..=120.0).contains(&d)) {
            return Err(ExperimentError::input_error(
                "duration",
                format!("{d} s is not a length in [1, 120] s"),
            ));
        }
        let calibration = ForceCalibration::new(self.max_force_n)
            .map_err(ExperimentError::control("max_force"))?;
        if let HybridEmg::Streamed {
            calibration: CalibrationSource::FirstSeconds(t),
            ..
        } = &self.emg
        {
            if !(t.is_finite() && *t > 0.0) {
                return Err(ExperimentError::input_error(
                    "calibration_s",
                    format!("{t} s is not a positive time"),
                ));
            }
        }
        Ok(calibration)
    }
}

/// The grasp trace of `duration` s: the default phases (0.5 s open, 1 s
/// closing, 1.5 s hold, 1 s release, 0.5 s rest) scaled by duration/4.5.
pub fn grasp_trace(duration: f64, seed: u64) -> GraspTrace {
    let f = duration / DEFAULT_DURATION_S;
    let d = GraspTrace::default();
    GraspTrace {
        open_time: d.open_time * f,
        close_time: d.close_time * f,
        hold_time: d.hold_time * f,
        release_time: d.release_time * f,
        rest_time: d.rest_time * f,
        seed,
        ..d
    }
}
