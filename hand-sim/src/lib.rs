//! Grasp simulation of dexterous hands on rapier.
//!
//! - [`SimWorld`]: a table, objects and hands under gravity at a fixed
//!   step; each hand a multibody in reduced coordinates built from a
//!   `hand_kinematics::Model` ([`HandBody`]), driven by coordinate torques;
//!   per step the joint state, the object poses, each link's contact force
//!   ([`ObjectContacts`]) and the object's [`ContactStatus`].
//! - [`SimObject`]: convex primitives and compounds with mass, friction and
//!   restitution, from text ([`object_spec`]) or by name
//!   ([`builtin_objects`]: paper 003's Table 3, paper 000's card and cup),
//!   or from an OBJ or STL mesh ([`mesh_object`]: VHACD's convex parts, the
//!   mesh's own mass properties; a mesh that is not closed, its convex
//!   hull, with a warning).
//! - [`grasp`]: the grasp protocol (close with a `hand-control` law, hold,
//!   six pushes) on a [`GraspTrial`], with a ready-made law or any
//!   `hand_control::Controller` and reference schedule ([`grasp_law`]);
//!   [`finger_motors`]: paper 003's
//!   current feedback, a DC motor per finger; [`grasp_bench`]: randomised trials
//!   and the success rate per object.
//! - [`pick`]: the pick protocol: the object on the table, a planned
//!   approach, close and 10 cm lift of the palm, hold and the six pushes.
//! - [`probe_hand`]: straight prismatic fingertips for pinch and
//!   fingertip-grasp experiments.
//!
//! ```
//! use hand_sim::SimObject;
//! let ball: SimObject = "rubber-ball".parse()?;
//! let props = ball.mass_properties();
//! assert!((props.mass - 0.1).abs() < 1e-12);
//! # Ok::<(), hand_sim::SimError>(())
//! ```

#![warn(missing_docs)]

pub mod builtin_objects;
mod collider_role;
mod contacts;
mod error;
pub mod finger_motors;
pub mod grasp;
pub mod grasp_bench;
mod grasp_config;
pub mod grasp_law;
mod grasp_placement;
mod grasp_record;
mod grasp_trial;
mod hand_body;
mod hull_reduction;
mod hull_support;
pub mod mesh_object;
mod mesh_surface;
pub mod object;
pub mod object_spec;
mod outcome_text;
pub mod palm_path;
mod parry_conversion;
mod penetration_depth;
pub mod pick;
pub mod pick_scene;
pub mod plan;
mod probe_hand;
pub mod scene_objects;
mod solver_wrench;
mod world;

pub use collider_role::HandPart;
pub use contacts::{ContactStatus, LinkContact, ObjectContacts, TOUCH_FORCE};
pub use error::{Result, SimError};
pub use grasp_trial::GraspTrial;
pub use hand_body::HandBody;
pub use object::{MassProperties, Part, Primitive, SimObject};
pub use probe_hand::{probe_hand, Probe};
pub use world::{HandHandle, ObjectHandle, SimWorld, BLOW_UP_SPEED};

/// The examples of the crate's README, compiled and run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
