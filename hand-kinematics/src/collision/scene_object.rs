//! An object of a kinematic scene: a named convex shape at a fixed world
//! pose, checked against the hand by [`super::CollisionModel::add_object`]
//! and drawn by the view.

use crate::geometry::Shape;
use crate::Pose;

/// An object of the scene: a convex shape at a fixed world pose.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneObject {
    /// Name shown in the page and used in errors.
    pub name: String,
    /// The shape (SI units).
    pub shape: Shape,
    /// World pose of its frame.
    pub pose: Pose,
}
