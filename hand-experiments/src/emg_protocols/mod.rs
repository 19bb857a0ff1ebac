//! Paper 000's EMG → grip-force experiments on recordings in the layout of
//! `shared/data/emg_grip_force/raw/NN.csv`: the per-session calibration
//! protocol (a), the cross-session generalisation protocol (b) with the
//! literature's remedies (per-session normalisation, channel-rotation
//! alignment of the armband, an EMG → force delay), hidden-size sweeps, the
//! synthetic-grasp protocol, plain-text reports, the Markdown tables of
//! `hand_nn::emg_force`'s train/test scores and the CSV export for the
//! scikit-learn comparison script (`scripts/emg/sklearn_compare.py`).
//!
//! The data sets they are built from (windowed features with aligned force
//! targets, alignment, delay search, splits and folds) are `hand_nn::emg`'s;
//! the metrics `hand_nn::Metrics`.

pub mod export;
pub mod mean_sd;
mod pooled_splits;
pub mod protocols;
pub mod report;
mod score_evaluation;
mod score_tables;
pub mod synthetic_grasps;

pub use export::{export_splits, ExportEntry, ExportedSplit, OursResult};
pub use mean_sd::MeanSd;
pub use pooled_splits::{last_subject_split, pooled_per_session_split};
pub use protocols::{
    cross_session, cross_session_split, fit_and_score, hidden_size_sweep, per_session,
    per_session_split, CrossSessionReport, FoldResult, PerSessionReport, ProtocolConfig,
    RecordingResult, Remedies, SweepRow,
};
pub use report::{
    cross_session_table, per_fold_table, per_session_table, summary_table, sweep_table,
};
pub use score_evaluation::ScoreEvaluation;
pub use score_tables::{folds_table, recordings_table, report_recordings_table, steps_table};
pub use synthetic_grasps::{synthetic_dataset, synthetic_grasp_split, synthetic_hidden_size_sweep};
