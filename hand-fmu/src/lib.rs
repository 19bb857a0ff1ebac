//! FMI 2.0 / 3.0 co-simulation export of dexhand models.
//!
//! This crate is filled by the FMU issue; today it only re-exports the
//! kinematic model it will package.

pub use hand_kinematics::{Data, Model};
