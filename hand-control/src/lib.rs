//! Controllers for dexterous hands (PID, hybrid posture/force, impedance, RBF
//! adaptive control, current-feedback grasping).
//!
//! This crate is filled by the control issue; today it only re-exports the
//! kinematic model it will build on.

pub use hand_kinematics::{Data, Model};
