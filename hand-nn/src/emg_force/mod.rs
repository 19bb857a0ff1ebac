//! EMG → grip force for recordings (and people) the network has never
//! seen: calibrate once, predict later.
//!
//! An [`EmgForceModel`] holds everything prediction needs: the input
//! pipeline ([`PipelineSettings`]: EMG chain and windows, the EMG → force
//! delay, the features, their per-recording normalisation), the armband's
//! reference activation pattern for the channel-rotation alignment, and the
//! trained network. Every input of a recording comes from its own EMG
//! (features, normalisation, rotation), so a new recording needs no force;
//! its force, when measured, only scores ([`scoring`]). Saved files carry
//! a format tag and version ([`EMG_FORCE_FORMAT`], [`EMG_FORCE_FORMAT_VERSION`]).

pub mod feature_set;
pub mod inputs;
pub mod model;
pub mod normalisation;
pub mod scoring;
pub mod settings;
pub mod steps;
pub mod streaming;

pub use feature_set::FeatureSet;
pub use inputs::{feature_blocks, fit_normalisation, model_inputs, window_activity, FeatureBlocks};
pub use model::{
    training_set, EmgForceModel, ForcePrediction, TrainingSet, EMG_FORCE_FORMAT,
    EMG_FORCE_FORMAT_VERSION,
};
pub use normalisation::{ColumnAffine, Normalisation};
pub use scoring::{
    leave_one_subject_out_scores, pooled, score_prediction, train_and_score, RecordingScore,
    TestCalibration, TrainTestReport, TrainedAndScored, TrainingSummary,
};
pub use settings::{PipelineSettings, LAG_CANDIDATES};
pub use steps::improvement_steps;
pub use streaming::{EmgForceStream, StreamCalibration, StreamEstimate, StreamLatency};
