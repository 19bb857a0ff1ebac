//! An object of the scene in the form the collision queries use.

use crate::Pose;

use super::convex_shape::PreparedShape;

/// An object: a convex shape at a world pose.
#[derive(Debug, Clone)]
pub(crate) struct CollisionObject {
    pub(crate) name: String,
    pub(crate) pose: Pose,
    pub(crate) shape: PreparedShape,
}

impl CollisionObject {
    /// World pose of parry's shape frame.
    pub(crate) fn parry_frame(&self) -> Pose {
        self.pose * self.shape.correction
    }
}
