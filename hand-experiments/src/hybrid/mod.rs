//! Paper 000's glove + EMG hybrid posture/force experiment.
//!
//! A synthetic data-glove trace (`hand_control::glove::GraspTrace`: open,
//! close, hold, release, rest with 8–12 Hz tremor of 0.75° and sensor
//! noise, 30 Hz) passes the 22-sensor map onto `seed_hand`, the 5° debounce
//! and the 30 Hz → 1 kHz interpolation into q_d, q̇_d; EMG (the synthetic
//! generator of `hand-nn` at 1 kHz, power grasp whose force rises when the
//! hand has closed and falls before the release; or the held-out last 30 %
//! of a real Myo recording at its 200 Hz) passes the network into the
//! fingertip forces F_d,f = s_f · F_max clamp(y, 0, 1) · n_f
//! (`hand_control::GraspDirections::thumb_opposed`). The hybrid law
//! τ = Σ J_fᵀ F_d,f + K_p (q_d − q) + K_d (q̇_d − q̇) + G(q) runs at 1 kHz
//! (zero-order hold) on `hand_dynamics::Simulator` (RK4, 0.1 ms), and each
//! fingertip meets a compliant wall ([`TipWalls`],
//! F = k δ + c δ̇ along n_f) placed where the fingertip is at the hold
//! posture, the debounced glove target in the middle of the hold
//! ([`run_hybrid`], its closed loop [`run_closed_loop`]).
//!
//! With a saved `hand_nn::EmgForceModel` ([`HybridEmg::Streamed`]) a
//! recording — typically of a person the model never saw — streams sample
//! by sample through `hand_nn::emg_force::EmgForceStream` (the model's own
//! EMG chain, features, delay, rest/MVC normalisation fitted on a
//! calibration recording or on the first seconds): the whole recording
//! once, to score the estimates against its measured force (normalised
//! MAE, and the largest difference from the batch `predict`), then the
//! `duration_s` rows after the calibration drive the loop.
//!
//! Without a network file a small network (the paper's 10 sigmoid neurons,
//! BFGS, at most [`TRAIN_EPOCHS`] epochs, seed 0) is trained first: on four
//! synthetic sessions (one per grasp, [`TRAIN_SESSION_S`] s, seed 1), or on
//! the first 70 % of the recording (protocol (a) of [`crate::emg_protocols`],
//! features scaled on that part).

mod closed_loop;
mod config;
mod emg_playback;
mod experiment;
mod report;
mod series;
mod streaming_info;
mod tables;
mod tip_walls;

pub use closed_loop::{run_closed_loop, ClosedLoopRun, EmgSamples, HybridGains};
pub use config::{grasp_trace, CalibrationSource, EmgSource, HybridConfig, HybridEmg};
pub use experiment::{run_hybrid, HybridRun};
pub use report::{
    DebounceCount, ForceTracking, HybridReport, JointTracking, NetworkInfo, PaperRow,
};
pub use series::HybridSeries;
pub use streaming_info::StreamingInfo;
pub use tip_walls::{TipWall, TipWalls};

/// Posture gain K_p (N·m/rad), every coordinate.
pub const KP: f64 = 0.5;
/// Posture gain K_d (N·m·s/rad), every coordinate.
pub const KD: f64 = 0.02;
/// Wall stiffness k (N/m).
pub const WALL_STIFFNESS: f64 = 2e4;
/// Wall damping c (N·s/m).
pub const WALL_DAMPING: f64 = 30.0;
/// Simulation step (s).
pub const SIM_DT: f64 = 1e-4;
/// Control period (s): the law, the glove reference and the EMG at 1 kHz.
pub const CONTROL_DT: f64 = 1e-3;
/// Epoch budget of the network trained when no network file is given.
pub const TRAIN_EPOCHS: usize = 40;
/// Length of each synthetic training session (s).
pub const TRAIN_SESSION_S: f64 = 8.0;
/// Duration of the default grasp trace (s).
pub const DEFAULT_DURATION_S: f64 = 4.5;
/// Seconds at the start of a recording that calibrate a saved model's
/// normalisation: after 30 s the streamed force MAE is within 0.15 on every
/// recording of subjects 4–8 for a model fitted on subjects 1–3 (after
/// 20 s, on 13 of 15; BENCHMARKS.md, "EMG → force streamed").
pub const DEFAULT_CALIBRATION_S: f64 = 30.0;
/// The force MAE (normalised) issue 23 asks for on a person the model never saw.
pub const UNSEEN_MAE_TARGET: f64 = 0.15;

/// Paper 000's figures.
pub mod paper {
    /// Mean prediction accuracy over the four grasps (%).
    pub const ACCURACY_PERCENT: f64 = 88.7;
    /// MAE range over the four grasps (normalised force).
    pub const MAE_RANGE: (f64, f64) = (0.11, 0.15);
    /// Debounce threshold (degrees).
    pub const DEBOUNCE_DEG: f64 = 5.0;
    /// Data-glove rate (Hz).
    pub const GLOVE_HZ: f64 = 30.0;
    /// EMG rate (Hz).
    pub const EMG_HZ: f64 = 1000.0;
    /// Hidden neurons.
    pub const HIDDEN: usize = 10;
    /// Force sensor range (N).
    pub const FORCE_RANGE_N: f64 = 10.0;
}
