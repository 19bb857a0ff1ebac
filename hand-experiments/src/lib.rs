//! The experiments of the papers dexhand implements, each a library function
//! that takes a typed configuration and returns a typed, serde-serialisable
//! report (the `dexhand control …` commands parse their arguments, call one
//! of them and print the report).
//!
//! - [`current_grasp`]: paper 003's current-feedback grasp of a DC-motor
//!   finger on a compliant object ([`current_grasp::run_current_grasp`]):
//!   contact from the current jump, the force held through F(C), release;
//!   the paper's figures beside ours.
//! - [`emg_protocols`]: paper 000's EMG → grip-force protocols on
//!   recordings (per-session calibration, cross-session generalisation with
//!   remedies, hidden-size sweeps, synthetic grasps), their tables and the
//!   CSV export for the scikit-learn comparison.
//! - [`hybrid`]: paper 000's glove + EMG hybrid posture/force experiment
//!   ([`hybrid::run_hybrid`]): a data-glove trace and an EMG network drive
//!   τ = Σ J_fᵀ F_d,f + K_p (q_d − q) + K_d (q̇_d − q̇) + G(q) at 1 kHz on
//!   the simulated hand (RK4, 0.1 ms), each fingertip pressing on a
//!   compliant wall; joint and force tracking, the debounce count and the
//!   paper's figures beside ours.
//! - [`simulation`]: a fixed-step simulation of the hand under constant
//!   torques and a `hand_control` law tracking a target posture
//!   ([`simulation::run_simulation`], the run of `dexhand simulate`), with
//!   paper 001's fingertip accuracy on a minimum-jerk path.
//! - [`track`]: paper 002's finger tests ([`track::run_track`]): the
//!   10 000-pulse move under fingertip payloads, speed steps and constant
//!   speeds with the RBF adaptive law, PD + gravity and computed torque.
#![warn(missing_docs)]

pub mod current_grasp;
pub mod emg_protocols;
mod error;
pub mod grasp_bench;
pub mod hybrid;
pub mod simulation;
pub mod track;

pub use error::{ExperimentError, Result};
pub use hand_check::{InputError, InputErrorSource};

/// The examples of the crate's README, compiled as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
