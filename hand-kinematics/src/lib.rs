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
//!
//! # Features
//!
//! All on by default; without them the crate is the model, its builder and
//! the algorithms above (FK, Jacobians, IK, dexterity).
//!
//! - `collision`: [`CollisionModel`] and the distance queries, and
//!   [`sample_workspace`] (hull volumes), on parry3d-f64.
//! - `urdf`: [`Model::from_urdf_file`], [`Model::to_urdf_string`], the
//!   [`mesh`] readers (OBJ, STL) and the URDF [`urdf::visual`]s, on urdf-rs,
//!   quick-xml and stl_io.
//! - `hand-files`: D-H hand files ([`HandFile`], TOML or JSON) and the
//!   [`builtin`] hands written in them, on toml.

#![warn(missing_docs)]

/// A rigid transform: rotation matrix and translation (nalgebra's
/// `IsometryMatrix3`), the pose type of every placement and world pose.
pub type Pose = nalgebra::IsometryMatrix3<f64>;

#[cfg(feature = "hand-files")]
pub mod builtin;
mod cholesky;
#[cfg(feature = "collision")]
mod collision;
mod compute_frame_jacobian;
mod data;
mod dexterity;
mod dh;
mod error;
mod fingertip;
mod forward_kinematics;
mod frame;
mod frame_jacobian;
mod frame_jacobian_time_variation;
mod geometry;
#[cfg(feature = "hand-files")]
pub mod hand_file;
mod inertia;
mod inverse_kinematics;
mod joint;
#[cfg(feature = "urdf")]
pub mod mesh;
mod model;
mod model_summary;
mod pinch;
#[cfg(feature = "urdf")]
pub mod urdf;
#[cfg(feature = "urdf")]
mod urdf_writer;
#[cfg(feature = "collision")]
mod workspace;

pub use cholesky::{cholesky_in_place, cholesky_solve_in_place, NonPositivePivot};
#[cfg(feature = "collision")]
pub use collision::{
    check_collisions, default_pairs, shape_distance, ColliderId, ColliderLabel, CollisionModel,
    CollisionOptions, CollisionReport, CollisionScene, CollisionSummary, GeometryKey, PairDistance,
    PairRecord, SceneObject, Separation, TrajectoryContact, TrajectoryReport,
};
pub use compute_frame_jacobian::compute_frame_jacobian;
pub use data::Data;
pub use dexterity::{finger_dexterity, finger_jacobian, Dexterity, JacobianPart};
pub use dh::{dh_chain_transform, DhConvention, DhRow};
pub use error::{KinematicsError, Result};
pub use forward_kinematics::{
    forward_kinematics, forward_kinematics_bodies, forward_kinematics_velocity, update_frame_poses,
};
pub use frame::{Finger, Frame, FrameKind};
pub use frame_jacobian::frame_jacobian;
pub use frame_jacobian_time_variation::frame_jacobian_time_variation;
pub use geometry::{Geometry, Shape};
pub use hand_check::{InputError, InputErrorSource};
#[cfg(feature = "hand-files")]
pub use hand_file::HandFile;
pub use inertia::LinkInertia;
pub use inverse_kinematics::{IkOptions, IkReport, IkSolver, IkTarget};
pub use joint::{Coupling, Joint, JointDynamics, JointKind, JointLimits};
pub use model::{Coordinate, JointSpec, Model, ModelBuilder};
pub use model_summary::{format_limits, total_mass, JointTable, ModelSummary};
pub use pinch::{pinch_posture, Pinch, PINCH_ROUNDS};
#[cfg(feature = "urdf")]
pub use urdf::{UrdfLoad, UrdfOptions};
#[cfg(feature = "collision")]
pub use workspace::{sample_workspace, FingerWorkspace, WorkspaceOptions};

/// The examples of the crate's README, compiled and run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
