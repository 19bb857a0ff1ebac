//! One model geometry in the form the collision queries use.

use crate::Pose;
use nalgebra::Vector3;

use super::convex_shape::PreparedShape;

/// One model geometry in parry form.
#[derive(Debug, Clone)]
pub(crate) struct CollisionGeometry {
    pub(crate) name: String,
    pub(crate) parent: Option<usize>,
    pub(crate) body: String,
    pub(crate) finger: Option<String>,
    /// parry shape frame in the body frame (geometry placement · correction).
    pub(crate) placement: Pose,
    /// Bounding sphere centre in the body frame.
    pub(crate) bounding_center: Vector3<f64>,
    pub(crate) shape: PreparedShape,
}
