//! Everything that turns a recording's EMG into network inputs.

use hand_check::InputError;
use serde::{Deserialize, Serialize};

use super::feature_set::FeatureSet;
use super::normalisation::Normalisation;
use crate::emg::windowed::FeatureConfig;
use crate::error::{NnError, Result};

/// Candidate EMG → force delays in rows (0–400 ms at 200 Hz).
pub const LAG_CANDIDATES: [usize; 6] = [0, 10, 20, 40, 60, 80];

/// The input pipeline of an [`super::EmgForceModel`]: the EMG chain and
/// windows (with the EMG → force delay L), the features, their
/// per-recording normalisation and the channel-rotation alignment. Start
/// from `Default` (or [`PipelineSettings::plain`]) and set the fields.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct PipelineSettings {
    /// EMG chain, window w, hop, ρ and the delay L (rows).
    pub features: FeatureConfig,
    /// The per-channel features.
    pub feature_set: FeatureSet,
    /// Per-recording normalisation of the inputs (EMG only).
    pub normalisation: Normalisation,
    /// Rotate each recording's channels onto the training reference
    /// ([`crate::emg::alignment`]).
    pub channel_alignment: bool,
    /// Delays (rows) to choose L from on the training recordings
    /// ([`crate::emg::search_lag`]); `None` keeps `features.lag`.
    pub lag_candidates: Option<Vec<usize>>,
}

impl Default for PipelineSettings {
    /// The recommended pipeline for unseen people: 400 ms windows (80 rows)
    /// every 100 ms, RMS, WL, ZC and log-variance per channel, the rest/MVC
    /// calibration of each recording, no rotation, the delay L searched
    /// among [`LAG_CANDIDATES`] on the training recordings.
    fn default() -> Self {
        Self {
            features: FeatureConfig::default(),
            feature_set: FeatureSet::HUDGINS_LOG_VARIANCE,
            normalisation: Normalisation::REST_MVC,
            channel_alignment: false,
            lag_candidates: Some(LAG_CANDIDATES.to_vec()),
        }
    }
}

impl PipelineSettings {
    /// The plain pipeline: per-recording min–max, RMS over 200 ms windows
    /// (40 rows at 200 Hz) every 100 ms, no alignment, L = 0.
    pub fn plain() -> Self {
        let mut features = FeatureConfig::default();
        features.emg.window = 40;
        Self {
            features,
            feature_set: FeatureSet::RMS,
            normalisation: Normalisation::MinMax,
            channel_alignment: false,
            lag_candidates: None,
        }
    }

    /// Checks every part; the error names it.
    pub fn validate(&self) -> Result<()> {
        self.features.validate()?;
        self.feature_set.validate()?;
        self.normalisation.validate()?;
        if self.lag_candidates.as_ref().is_some_and(Vec::is_empty) {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "lag candidates".into(),
                reason: "empty list".into(),
            }));
        }
        Ok(())
    }

    /// A one-line description, e.g. `w 80 rows, rms+wl, rest/MVC 10 %/5 %, align, lag 0`.
    pub fn label(&self) -> String {
        let lag = match &self.lag_candidates {
            Some(c) => format!("lag searched in {c:?} rows"),
            None => format!("lag {} rows", self.features.lag),
        };
        format!(
            "w {} rows, hop {}, {}, {}, {}, {lag}",
            self.features.emg.window,
            self.features.emg.hop,
            self.feature_set,
            self.normalisation.label(),
            if self.channel_alignment {
                "rotation aligned"
            } else {
                "no rotation"
            }
        )
    }
}
