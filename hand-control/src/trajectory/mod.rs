//! Minimum-jerk trajectories in joint space and for fingertips.
//!
//! - [`MinimumJerk`]: the rest-to-rest quintic and the C⁴ quintic spline
//!   through via points at fixed times, sampled allocation-free, with
//!   exact peak velocity/acceleration and limit checks.
//! - [`JointTrajectory`]: a [`MinimumJerk`] over a model's coordinates that
//!   checks the joint limits at its postures and names coordinates in errors.
//! - [`FingertipTrajectory`]: a 3-D [`MinimumJerk`] of a fingertip position.

mod fingertip;
mod joint;
mod limits;
mod minimum_jerk;
mod polynomial;

pub use fingertip::{FingertipState, FingertipTrajectory};
pub use joint::JointTrajectory;
pub use limits::Peak;
pub use minimum_jerk::{EndState, MinimumJerk};
