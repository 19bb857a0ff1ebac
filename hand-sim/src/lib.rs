//! Grasp simulation of dexterous hands.
//!
//! This part of the crate holds the objects a hand grasps: convex
//! primitives (sphere, cylinder, box, capsule) and compounds of them (a
//! cup, an irregular block), each with mass, friction and restitution, and
//! their mass properties (centre of mass, inertia about it) at uniform
//! density, by parry. [`SimObject`] parses from text
//! (`cylinder:r=20mm,h=60mm,m=50g`, [`object_spec`]) or a built-in name
//! ([`builtin_objects`]: paper 003's Table 3, paper 000's card and cup).
//! [`TableWorld`] steps objects on a table under gravity with rapier (one
//! compound collider per object at its density; the contact force of the
//! table and the object's pose and velocity per step).
//!
//! ```
//! use hand_sim::SimObject;
//! let ball: SimObject = "rubber-ball".parse()?;
//! let props = ball.mass_properties();
//! assert!((props.mass - 0.1).abs() < 1e-12);
//! # Ok::<(), hand_sim::SimError>(())
//! ```

pub mod builtin_objects;
mod contacts;
mod error;
pub mod grasp;
pub mod grasp_bench;
mod grasp_trial;
mod hand_body;
pub mod object;
pub mod object_spec;
mod parry_conversion;
mod probe_hand;
mod world;

pub use grasp_trial::GraspTrial;
pub use contacts::{ContactStatus, LinkContact, ObjectContacts, TOUCH_FORCE};
pub use error::{Result, SimError};
pub use hand_body::{HandBody, HandPart};
pub use object::{MassProperties, Part, Primitive, SimObject};
pub use probe_hand::{probe_hand, Probe};
pub use world::{HandHandle, ObjectHandle, SimWorld, BLOW_UP_SPEED};

/// The examples of the crate's README, compiled and run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
