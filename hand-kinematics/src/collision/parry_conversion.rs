//! The only place where nalgebra types meet parry's glam-based types
//! (`glamx::DVec3`, `DQuat`, `DPose3`). Every other collision module calls
//! these functions instead of converting by hand, so a change of parry's math
//! backend touches this file alone.
//!
//! All conversions copy three or four `f64`s: O(1), no allocation.

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::glamx::{DPose3, DQuat, DVec3};

/// nalgebra vector → parry vector.
#[inline]
pub(crate) fn vector_to_parry(v: &Vector3<f64>) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

/// nalgebra point → parry point (parry stores points as vectors).
#[inline]
pub(crate) fn point_to_parry(p: &Point3<f64>) -> DVec3 {
    DVec3::new(p.x, p.y, p.z)
}

/// parry vector → nalgebra vector.
#[inline]
pub(crate) fn vector_from_parry(v: DVec3) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// parry point → nalgebra point.
#[inline]
pub(crate) fn point_from_parry(v: DVec3) -> Point3<f64> {
    Point3::new(v.x, v.y, v.z)
}

/// nalgebra isometry (unit quaternion i, j, k, w + translation) → parry pose.
#[inline]
pub(crate) fn pose_to_parry(iso: &Isometry3<f64>) -> DPose3 {
    let q = iso.rotation.quaternion();
    DPose3::from_parts(
        vector_to_parry(&iso.translation.vector),
        DQuat::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn pose_and_vector_conversions_act_alike() {
        let iso = Isometry3::new(Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.4, 0.5, -0.6));
        let pose = pose_to_parry(&iso);
        let p = Point3::new(0.7, -0.8, 0.9);
        let moved = point_from_parry(pose.transform_point(point_to_parry(&p)));
        assert_relative_eq!(moved, iso * p, epsilon = 1e-15);
        let v = Vector3::new(-1.0, 2.0, 0.5);
        let rotated = vector_from_parry(pose.rotation * vector_to_parry(&v));
        assert_relative_eq!(rotated, iso.rotation * v, epsilon = 1e-15);
    }
}
