//! EMG → grip-force experiments on recordings in the layout of
//! `shared/data/emg_grip_force/raw/NN.csv`: windowed features with aligned
//! force targets, the per-session calibration protocol (a), the
//! cross-session generalisation protocol (b) with the literature's remedies
//! (per-session normalisation, channel-rotation alignment of the armband,
//! an EMG → force delay), hidden-size sweeps, plain-text reports and the
//! CSV export for the scikit-learn comparison script
//! (`scripts/emg/sklearn_compare.py`).

pub mod alignment;
pub mod cpu_time;
pub mod export;
pub mod features;
pub mod lag;
pub mod mean_sd;
pub mod protocols;
pub mod report;
pub mod synthetic_grasps;

pub use alignment::{
    activation_pattern, align_to_reference, best_rotation, rotate_channels, rotate_channels_into,
};
pub use cpu_time::thread_cpu_seconds;
pub use export::{export_splits, ExportEntry, ExportedSplit, OursResult};
pub use features::{
    check_emg, normalise_force, scale_per_session, window_force, windowed_dataset, FeatureConfig,
    WindowedData,
};
pub use lag::{search_lag, LagSearch};
pub use mean_sd::MeanSd;
pub use protocols::{
    cross_session, cross_session_split, fit_and_score, hidden_size_sweep, leave_one_subject_out,
    per_session, per_session_split, CrossSessionReport, Fold, FoldResult, Metrics,
    PerSessionReport, ProtocolConfig, RecordingResult, Remedies, Split, SweepRow,
};
pub use report::{
    cross_session_table, per_fold_table, per_session_table, summary_table, sweep_table,
};
pub use synthetic_grasps::{synthetic_dataset, synthetic_grasp_split, synthetic_hidden_size_sweep};
