//! Kinematics of dexterous multi-fingered hands.
//!
//! A [`Model`] is the immutable kinematic tree of a hand (joints in
//! topological order, couplings θ = ratio·q + offset, frames, fingers,
//! inertias, collision geometry); a [`Data`] holds the buffers of the
//! algorithms, which are free functions taking `(&Model, &mut Data, …)`:
//! [`forward_kinematics()`], [`frame_jacobian()`], [`frame_jacobian_time_variation()`].
//!
//! ```
//! use hand_kinematics::{builtin, forward_kinematics, frame_jacobian, Data};
//! use nalgebra::Matrix6xX;
//! let model = builtin::seed_hand().unwrap();
//! let mut data = Data::new(&model);
//! forward_kinematics(&model, &mut data, model.neutral().as_slice()).unwrap();
//! let mut j = Matrix6xX::zeros(model.nq());
//! frame_jacobian(&model, &data, model.fingers()[1].tip_frame, &mut j).unwrap();
//! ```

/// A rigid transform: rotation matrix and translation (nalgebra's
/// `IsometryMatrix3`), the pose type of every placement and world pose.
pub type Pose = nalgebra::IsometryMatrix3<f64>;

pub mod builtin;
pub mod collision;
pub mod compute_frame_jacobian;
pub mod data;
pub mod dexterity;
pub mod dh;
pub mod error;
pub mod fingertip;
pub mod forward_kinematics;
pub mod frame;
pub mod frame_jacobian;
pub mod frame_jacobian_time_variation;
pub mod geometry;
pub mod hand_file;
pub mod inertia;
pub mod inverse_kinematics;
pub mod joint;
pub mod model;
pub mod urdf;
pub mod workspace;

pub use compute_frame_jacobian::compute_frame_jacobian;
pub use data::Data;
pub use dh::{DhConvention, DhRow};
pub use error::{KinematicsError, Result};
pub use forward_kinematics::{
    forward_kinematics, forward_kinematics_bodies, forward_kinematics_velocity, update_frame_poses,
};
pub use frame::{Finger, Frame, FrameKind};
pub use frame_jacobian::frame_jacobian;
pub use frame_jacobian_time_variation::frame_jacobian_time_variation;
pub use geometry::{Geometry, Shape};
pub use hand_file::HandFile;
pub use inertia::LinkInertia;
pub use joint::{Coupling, Joint, JointDynamics, JointKind, JointLimits};
pub use model::{Coordinate, JointSpec, Model, ModelBuilder};
pub use urdf::{UrdfLoad, UrdfOptions};

// Re-exports of the URDF loader.
// (urdf)
pub mod mesh;
pub mod urdf_writer;

// Re-exports of inverse kinematics, dexterity and workspace sampling.
// (ik)
pub use dexterity::{finger_dexterity, finger_jacobian, Dexterity, JacobianPart};
pub use inverse_kinematics::{IkOptions, IkReport, IkSolver, IkTarget};
pub use workspace::{sample_workspace, FingerWorkspace, WorkspaceOptions};

// Re-exports of the collision queries.
// (collision)
pub use collision::{
    default_pairs, shape_distance, ColliderId, ColliderLabel, CollisionModel, CollisionOptions,
    CollisionReport, PairDistance, Separation, TrajectoryContact, TrajectoryReport,
};

/// The examples of the crate's README, compiled and run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
