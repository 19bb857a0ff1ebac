//! Current-feedback grasping (paper 003, the modular direct-drive hand): a
//! per-motor loop that sees only the drive current and the time
//! ([`CurrentFeedbackGrasp`]), its contact detector on the current jump
//! ([`ContactDetector`]), the paper's calibration procedure for a finger
//! driven by a DC motor ([`calibrate_motor`]) and the drive of the built-in
//! modular hand ([`modular_hand_motor`]). The experiment that closes this
//! loop on a simulated finger (its plant, sensor and run) is
//! `hand_experiments::current_grasp`; hand-sim runs it on every finger of a
//! simulated hand.
//!
//! The loop is not a [`crate::Controller`]: its input is a current, not
//! (q, q̇), and its output a voltage, not a torque; a plant turns the
//! voltage into a torque through [`hand_dynamics::actuator::DcMotor`].
//!
//! ```
//! use hand_control::current_feedback::*;
//! // A finger stalled 76 mm from the drive axis, no gravity load.
//! let motor = modular_hand_motor();
//! let fit = calibrate_motor(&motor, 12.0, 0.0, |i| motor.joint_torque(i, 0.0).max(0.0) / 0.076)
//!     .unwrap();
//! let mut grasp =
//!     CurrentFeedbackGrasp::new(CurrentFeedbackConfig::modular_hand(1.0), fit.calibration).unwrap();
//! assert_eq!(grasp.update(0.0, 0.24).unwrap(), 9.0); // closing at 9 V
//! assert_eq!(grasp.phase(), GraspPhase::Approaching);
//! ```

mod calibration;
mod contact_detector;
mod grasp;
mod modular_hand_drive;

pub use calibration::{calibrate_motor, motor_no_load_table, TABLE_2_VOLTAGES};
pub use contact_detector::{ContactDetector, DetectorState};
pub use grasp::{ContactRecord, CurrentFeedbackConfig, CurrentFeedbackGrasp, GraspPhase};
pub use modular_hand_drive::{modular_hand_motor, MODULAR_HAND_STICK_SPEED};
