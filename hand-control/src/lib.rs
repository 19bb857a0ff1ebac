//! Controllers for dexterous hands: joint PID, computed torque, joint and
//! fingertip impedance, operational-space control, hybrid posture/force,
//! trajectories and grasp analysis, on any `hand_kinematics::Model`.

mod error;

pub use error::{ControlError, Result};
pub mod grasp;
pub use grasp::{distribute_forces, grasp_quality, Contact, GraspQuality, GraspQualityOptions};
