//! Surface-EMG pre-processing (filters, rectification, envelope, windowed
//! features, normalisation), the loader of the real Myo / grip-force
//! recordings, and the EMG → force data sets built from them: windowed
//! features with aligned force targets ([`windowed`]), the armband's
//! channel-rotation alignment ([`alignment`]), the EMG → force delay search
//! ([`lag`]) and training / test splits ([`splits`]).

pub mod alignment;
pub mod features;
pub mod filters;
pub mod lag;
pub mod pipeline;
pub mod recording;
pub mod splits;
pub mod synthetic;
pub mod windowed;

pub use alignment::{
    activation_pattern, align_to_reference, best_rotation, rotate_channels, rotate_channels_into,
};
pub use features::{
    mav, rms, waveform_length, windowed_features, zero_crossings, FeatureWindow, Features,
};
pub use filters::{BandPass, Biquad};
pub use lag::{search_lag, LagSearch};
pub use pipeline::{feature_names, process_batch, EmgBatch, EmgConfig, EmgStream};
pub use recording::{
    load_recording, load_recordings, parse_recording, DropReason, DroppedSample, LoadOptions,
    Recording, EMG_CHANNELS,
};
pub use splits::{leave_one_subject_out, stack, Fold, Split};
pub use windowed::{
    check_emg, normalise_force, scale_per_session, window_force, windowed_dataset, FeatureConfig,
    WindowedData,
};
