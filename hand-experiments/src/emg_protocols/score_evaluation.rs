//! The evaluation of `dexhand emg-force score`: train on one set of
//! recordings and score on another, or leave one subject out over one set
//! (consecutive groups of `per_subject` recordings per subject).

use hand_nn::emg::Recording;
use hand_nn::emg_force::{
    leave_one_subject_out_scores, train_and_score, PipelineSettings, TestCalibration,
    TrainedAndScored,
};
use hand_nn::TrainerConfig;

/// The recordings to evaluate and how.
#[derive(Debug, Clone)]
pub enum ScoreEvaluation {
    /// Train on `train`, score on `test` (named `test_name`).
    TrainTest {
        /// The training recordings.
        train: Vec<Recording>,
        /// The test recordings; only their EMG makes the inputs.
        test: Vec<Recording>,
        /// The test set's name in the report.
        test_name: String,
    },
    /// Leave one subject out: each group of `per_subject` consecutive
    /// recordings is tested on a model trained on the others.
    LeaveOneSubjectOut {
        /// Every recording, subject by subject.
        recordings: Vec<Recording>,
        /// Consecutive recordings per subject.
        per_subject: usize,
    },
}

impl ScoreEvaluation {
    /// `trained on N recordings, scored on M others` or `leave one subject
    /// out over N recordings (K per subject)`.
    pub fn title(&self) -> String {
        match self {
            Self::TrainTest { train, test, .. } => format!(
                "trained on {} recordings, scored on {} others",
                train.len(),
                test.len()
            ),
            Self::LeaveOneSubjectOut {
                recordings,
                per_subject,
            } => format!(
                "leave one subject out over {} recordings ({per_subject} per subject)",
                recordings.len()
            ),
        }
    }

    /// The trained models and their scores: one for train/test, one per
    /// subject left out.
    pub fn run(
        &self,
        settings: &PipelineSettings,
        trainer: &TrainerConfig,
        calibration: TestCalibration,
    ) -> hand_nn::Result<Vec<TrainedAndScored>> {
        match self {
            Self::TrainTest {
                train,
                test,
                test_name,
            } => {
                let train: Vec<&Recording> = train.iter().collect();
                let test: Vec<&Recording> = test.iter().collect();
                Ok(vec![train_and_score(
                    test_name,
                    &train,
                    &test,
                    settings,
                    trainer,
                    calibration,
                )?])
            }
            Self::LeaveOneSubjectOut {
                recordings,
                per_subject,
            } => leave_one_subject_out_scores(
                recordings,
                *per_subject,
                settings,
                trainer,
                calibration,
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_titles_count_the_recordings() {
        let loso = ScoreEvaluation::LeaveOneSubjectOut {
            recordings: Vec::new(),
            per_subject: 3,
        };
        assert_eq!(
            loso.title(),
            "leave one subject out over 0 recordings (3 per subject)"
        );
        let split = ScoreEvaluation::TrainTest {
            train: Vec::new(),
            test: Vec::new(),
            test_name: "b".into(),
        };
        assert_eq!(split.title(), "trained on 0 recordings, scored on 0 others");
    }
}
