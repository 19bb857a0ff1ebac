//! Current-feedback grasping (paper 003, the modular direct-drive hand):
//! a per-motor loop that sees only the drive current and the time
//! ([`CurrentFeedbackGrasp`]), the plant it is tested on (a finger of a
//! hand model driven by a DC motor, closing on a compliant object:
//! [`MotorFingerPlant`], [`CompliantObject`]), a noisy quantised current
//! sensor ([`CurrentSensor`]), the paper's calibration procedure repeated on
//! the plant ([`calibrate_plant`]) and the closed-loop runner
//! ([`run_grasp`]).
//!
//! The loop is not a [`crate::Controller`]: its input is a current, not
//! (q, q̇), and its output a voltage, not a torque; the plant turns the
//! voltage into a torque through [`hand_dynamics::actuator::DcMotor`].
//!
//! ```
//! use hand_control::current_feedback::*;
//! let mut plant = MotorFingerPlant::new(
//!     hand_kinematics::builtin::modular_hand().unwrap(),
//!     MotorFingerPlant::modular_hand_motor(),
//!     &FingerPlantConfig::modular_hand(),
//! ).unwrap();
//! let fit = calibrate_plant(&plant, 12.0).unwrap();
//! let config = CurrentFeedbackConfig::modular_hand(1.0);
//! let mut grasp = CurrentFeedbackGrasp::new(config, fit.calibration).unwrap();
//! let run = run_grasp(&mut plant, &mut grasp, &mut CurrentSensor::ideal(),
//!     &GraspRunConfig { duration: 1.5, control_period: 1e-3, release_time: None }).unwrap();
//! assert!(run.contact.is_some());
//! assert!((run.mean_force(1.2, 1.5).unwrap() - 1.0).abs() < 0.05);
//! ```

mod calibration;
mod compliant_object;
mod experiment;
mod grasp;
mod plant;
mod sensor;

pub use calibration::{
    calibrate_motor, calibrate_plant, motor_no_load_table, no_load_table, TABLE_2_VOLTAGES,
};
pub use compliant_object::CompliantObject;
pub use experiment::{run_grasp, GraspRun, GraspRunConfig, GraspSample};
pub use grasp::{ContactRecord, CurrentFeedbackConfig, CurrentFeedbackGrasp, GraspPhase};
pub use plant::{FingerPlantConfig, MotorFingerPlant};
pub use sensor::CurrentSensor;
