//! Rigid-body dynamics of dexterous hands (RNEA, CRBA, ABA, actuators).
//!
//! This crate is filled by the dynamics issue; today it only re-exports the
//! kinematic model it will build on.

pub use hand_kinematics::{Data, Model};
