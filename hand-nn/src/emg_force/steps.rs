//! The ladder of input pipelines from the plain one to the recommended
//! one, one EMG practice added per step, to report each step's effect.

use super::feature_set::FeatureSet;
use super::normalisation::Normalisation;
use super::settings::{PipelineSettings, LAG_CANDIDATES};

/// (label, settings) of each step; every step adds one change to the one
/// before, except 6, which adds the delay search to 4 (alignment, step 5,
/// does not help on the shared recordings); 6 is
/// [`PipelineSettings::default`]:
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_last_step_is_the_default_and_every_step_validates() {
        let steps = improvement_steps();
        assert_eq!(steps[0].1, PipelineSettings::plain());
        assert_eq!(
            steps.last().map(|s| &s.1),
            Some(&PipelineSettings::default())
        );
        for (label, s) in &steps {
            assert!(s.validate().is_ok(), "{label}");
        }
    }
}
