//! Collision checks with parry3d-f64: self-collision, objects, trajectories.

mod collision_geometry;
mod collision_model;
mod collision_object;
mod collision_summary;
mod convex_shape;
mod default_pairs;
mod distance;
mod motion_bound;
mod objects;
mod pairs;
pub(crate) mod parry_conversion;
mod report;
mod scene_object;
mod self_collision;
mod trajectory;

pub use collision_model::{ColliderLabel, CollisionModel};
pub use collision_summary::{check_collisions, CollisionScene, CollisionSummary, PairRecord};
pub use default_pairs::default_pairs;
pub use distance::{shape_distance, Separation};
pub use pairs::GeometryKey;
pub use report::{ColliderId, CollisionOptions, CollisionReport, PairDistance};
pub use scene_object::SceneObject;
pub use trajectory::{TrajectoryContact, TrajectoryReport};
