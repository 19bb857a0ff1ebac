//! The ladder of input pipelines from the plain one to the recommended
//! one, one EMG practice added per step, to report each step's effect.

use super::feature_set::FeatureSet;
use super::normalisation::Normalisation;
use super::settings::PipelineSettings;

/// Candidate delays (rows, 0–400 ms at 200 Hz) of the lag step.
pub const LAG_CANDIDATES: [usize; 6] = [0, 10, 20, 40, 60, 80];

/// (label, settings) of each step; every step adds one change to the one
/// before, and the last but two is [`PipelineSettings::default`]:
///
/// 1. plain: min–max, RMS, 200 ms windows;
/// 2. 400 ms windows (≈24 distinct Myo samples instead of ≈12);
/// 3. the rest/MVC calibration instead of min–max;
/// 4. RMS, WL, ZC and log-variance;
/// 5. channel-rotation alignment;
/// 6. the delay searched on the training recordings (without alignment).
pub fn improvement_steps() -> Vec<(String, PipelineSettings)> {
    let plain = PipelineSettings::plain();
    let long = PipelineSettings {
        features: PipelineSettings::default().features,
        ..plain.clone()
    };
    let calibrated = PipelineSettings {
        normalisation: Normalisation::REST_MVC,
        ..long.clone()
    };
    let features = PipelineSettings {
        feature_set: FeatureSet::HUDGINS_LOG_VARIANCE,
        ..calibrated.clone()
    };
    let aligned = PipelineSettings {
        channel_alignment: true,
        ..features.clone()
    };
    let lag = PipelineSettings {
        lag_candidates: Some(LAG_CANDIDATES.to_vec()),
        ..features.clone()
    };
    vec![
        ("1 plain: min-max, RMS, 200 ms".into(), plain),
        ("2 + 400 ms windows".into(), long),
        ("3 + rest/MVC calibration".into(), calibrated),
        ("4 + RMS, WL, ZC, log-variance".into(), features),
        ("5 + rotation alignment".into(), aligned),
        ("6 (4) + lag searched".into(), lag),
    ]
}
