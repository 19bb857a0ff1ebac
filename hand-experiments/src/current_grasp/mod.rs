//! Paper 003's current-feedback grasp on the simulated finger
//! ([`run_current_grasp`], the run of `dexhand control current-grasp`).
//!
//! A finger of the modular hand, its first joint driven by the modular
//! hand's DC motor, closes freely at 9 V towards a compliant object
//! (F = k δ + c δ̇) placed `object_distance_mm` of fingertip arc away
//! (a drive travel of s / r, r the lever arm from the drive axis to the
//! fingertip; [`MotorFingerPlant`], [`CompliantObject`]). The loop
//! (`hand_control::current_feedback`) sees only a
//! noisy, quantised current (5/1024 A, [`CurrentSensor`]): it detects the contact from the
//! current jump, estimates the contact angle as ω(C)·T_d, holds the force
//! through C* = F⁻¹(F_d) by a PI loop on the current, and releases at
//! `release_at`. Its force and speed laws are the paper's procedure
//! repeated on the simulated finger (20 stall points → cubic F(C), no-load
//! runs at 7–12 V → quadratic ω(C)) or the paper's printed polynomials.
//! The report gives the contact time and angle (true vs ω(C)·T_d), the held
//! force (mean of the last 0.3 s before the release) vs F_d, our Table 2
//! and F(C), and the paper's figures beside ours ([`published`]).
//!
//! The closed loop alone, on a plant, a loop and a sensor of the caller's
//! ([`run_current_feedback_grasp`]):
//!
//! ```
//! use hand_control::current_feedback::{
//!     modular_hand_motor, CurrentFeedbackConfig, CurrentFeedbackGrasp,
//! };
//! use hand_experiments::current_grasp::*;
//! let mut plant = MotorFingerPlant::new(
//!     hand_kinematics::builtin::modular_hand().unwrap(),
//!     modular_hand_motor(),
//!     &FingerPlantConfig::modular_hand(),
//! ).unwrap();
//! let fit = calibrate_plant(&plant, 12.0).unwrap();
//! let config = CurrentFeedbackConfig::modular_hand(1.0);
//! let mut grasp = CurrentFeedbackGrasp::new(config, fit.calibration).unwrap();
//! let mut timing = CurrentGraspTiming::default();
//! timing.duration = 1.5;
//! timing.release_time = None;
//! let run = run_current_feedback_grasp(&mut plant, &mut grasp, &mut CurrentSensor::ideal(), &timing)
//!     .unwrap();
//! assert!(run.contact.is_some());
//! assert!((run.mean_force(1.2, 1.5).unwrap() - 1.0).abs() < 0.05);
//! ```

mod closed_loop;
mod compliant_object;
mod config;
mod experiment;
mod plant;
mod plant_calibration;
pub mod published;
mod report;
mod sensor;
mod tables;

pub use closed_loop::{
    run_current_feedback_grasp, CurrentGraspSample, CurrentGraspTiming, CurrentGraspTrace,
};
pub use compliant_object::CompliantObject;
pub use config::CurrentGraspConfig;
pub use experiment::{run_current_grasp, CurrentGraspRun};
pub use plant::{FingerPlantConfig, MotorFingerPlant};
pub use plant_calibration::{calibrate_plant, no_load_table};
pub use published::published_calibration;
pub use report::{CalibrationChoice, CurrentGraspReport, NoLoadSpeedRow, PaperFigures, PhaseTimes};
pub use sensor::CurrentSensor;
