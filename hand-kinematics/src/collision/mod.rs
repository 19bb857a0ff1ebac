//! Collision checks with parry3d-f64: self-collision, objects, trajectories.
//!
//! papers/001 flags a collision when the minimum distance between two parts,
//! d = min_{p_A ∈ A, p_B ∈ B} ‖p_A − p_B‖, falls below a tolerance ε = 0.5 mm.
//! A [`CollisionModel`] built once from a [`crate::Model`] turns each
//! geometry into a parry shape and picks the pairs to check
//! ([`default_pairs`]); after [`crate::forward_kinematics()`],
//! [`CollisionModel::self_collision`] gives every pair's signed distance,
//! witness points and colliding flag without allocating.
//! [`CollisionModel::add_object`] adds static obstacles, and
//! [`CollisionModel::check_trajectory`] checks a whole joint-space path by
//! conservative advancement, so that a fast motion cannot tunnel through a
//! thin obstacle.
//!
//! All nalgebra ↔ parry (glam) conversions live in `parry_conversion.rs`.

mod collision_model;
mod convex_shape;
mod distance;
mod motion_bound;
mod objects;
mod pairs;
mod parry_conversion;
mod report;
mod self_collision;
mod trajectory;

pub use collision_model::{ColliderLabel, CollisionModel};
pub use distance::{shape_distance, Separation};
pub use pairs::{adjacent, default_pairs, GeometryKey};
pub use report::{ColliderId, CollisionOptions, CollisionReport, PairDistance};
pub use trajectory::{TrajectoryContact, TrajectoryReport};
