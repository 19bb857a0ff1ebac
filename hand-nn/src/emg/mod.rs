//! Surface-EMG pre-processing (filters, rectification, envelope, windowed
//! features, normalisation) and the loader of the real Myo / grip-force
//! recordings.

pub mod features;
pub mod filters;
pub mod pipeline;
pub mod recording;
pub mod synthetic;

pub use features::{
    mav, rms, waveform_length, windowed_features, zero_crossings, FeatureWindow, Features,
};
pub use filters::{BandPass, Biquad};
pub use pipeline::{feature_names, process_batch, EmgBatch, EmgConfig, EmgStream};
pub use recording::{
    load_recording, load_recordings, parse_recording, DropReason, DroppedSample, LoadOptions,
    Recording, EMG_CHANNELS,
};
