//! Paper 003's current-feedback grasp on the simulated finger
//! ([`run_current_grasp`], the run of `dexhand control current-grasp`).
//!
//! A finger of the modular hand, its first joint driven by the modular
//! hand's DC motor, closes freely at 9 V towards a compliant object
//! (F = k δ + c δ̇) placed `object_distance_mm` of fingertip arc away
//! (a drive travel of s / r, r the lever arm from the drive axis to the
//! fingertip). The loop (`hand_control::current_feedback`) sees only a
//! noisy, quantised current (5/1024 A): it detects the contact from the
//! current jump, estimates the contact angle as ω(C)·T_d, holds the force
//! through C* = F⁻¹(F_d) by a PI loop on the current, and releases at
//! `release_at`. Its force and speed laws are the paper's procedure
//! repeated on the simulated finger (20 stall points → cubic F(C), no-load
//! runs at 7–12 V → quadratic ω(C)) or the paper's printed polynomials.
//! The report gives the contact time and angle (true vs ω(C)·T_d), the held
//! force (mean of the last 0.3 s before the release) vs F_d, our Table 2
//! and F(C), and the paper's figures beside ours.

mod config;
mod experiment;
mod report;
mod tables;

pub use config::CurrentGraspConfig;
pub use experiment::{run_current_grasp, CurrentGraspRun};
pub use report::{CalibrationChoice, CurrentGraspReport, NoLoadSpeedRow, PaperFigures, PhaseTimes};
