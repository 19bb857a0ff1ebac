//! The data-glove posture pipeline of paper 000: raw glove readings →
//! linear map y = K (x − a) onto the robot's coordinates (composite rows
//! for the thumb) → per-joint debounce (5°) → a continuous reference for a
//! fast control loop from 30 Hz samples; plus a generic 22-sensor glove
//! for the built-in `seed_hand` and synthetic grasp recordings.
//!
//! - [`GloveMap`]: readings → clamped joint targets, calibrated from an
//!   open-hand and a fist reading.
//! - [`Debounce`]: a target moves only when the reading moves more than a
//!   threshold.
//! - [`GloveStream`]: map + debounce + linear interpolation over one glove
//!   period into q_d, q̇_d.
//! - [`GloveLayout`], [`GloveSensorModel`]: the generic 22-sensor glove.
//! - [`GraspTrace`]: a synthetic grasp/hold/release recording with tremor
//!   and noise.

mod debounce;
mod layout;
mod map;
mod stream;
mod synthetic;

pub use debounce::Debounce;
pub use layout::{
    seed_hand_fist_posture, seed_hand_open_posture, GloveLayout, GloveSensorModel,
    GENERIC22_SENSORS,
};
pub use map::{GloveMap, MapReport, SensorTerm};
pub use stream::{GloveStream, SampleReport};
pub use synthetic::{GloveRecording, GraspTrace};
