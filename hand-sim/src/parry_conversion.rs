//! The one place where this crate's nalgebra types meet parry's glam-based
//! ones (`DVec3`, `DQuat`, `DPose3`, `DMat3`); O(1) copies, no allocation.

use nalgebra::{Isometry3, Matrix3, UnitQuaternion, Vector3};
use parry3d_f64::glamx::{DPose3, DQuat, DVec3};
use parry3d_f64::math::Matrix as DMat3;

/// nalgebra vector → parry vector.
pub(crate) fn vector_to_parry(v: &Vector3<f64>) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

/// parry vector → nalgebra vector.
pub(crate) fn vector_from_parry(v: DVec3) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// nalgebra isometry → parry pose.
pub(crate) fn pose_to_parry(pose: &Isometry3<f64>) -> DPose3 {
    let q = pose.rotation.quaternion();
    DPose3::from_parts(
        vector_to_parry(&pose.translation.vector),
        DQuat::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// parry pose → nalgebra isometry.
pub(crate) fn pose_from_parry(pose: &DPose3) -> Isometry3<f64> {
    let q = pose.rotation;
    Isometry3::from_parts(
        nalgebra::Translation3::from(vector_from_parry(pose.translation)),
        nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z)),
    )
}

/// parry 3 × 3 matrix (column-major) → nalgebra matrix.
pub(crate) fn matrix_from_parry(m: DMat3) -> Matrix3<f64> {
    Matrix3::from_columns(&[
        vector_from_parry(m.x_axis),
        vector_from_parry(m.y_axis),
        vector_from_parry(m.z_axis),
    ])
}

/// nalgebra 3 × 3 matrix → parry matrix (column-major).
pub(crate) fn matrix_to_parry(m: &Matrix3<f64>) -> DMat3 {
    DMat3::from_cols(
        vector_to_parry(&m.column(0).into_owned()),
        vector_to_parry(&m.column(1).into_owned()),
        vector_to_parry(&m.column(2).into_owned()),
    )
}

/// The turn from a z-axis cylinder's frame (ours) to parry's, whose
/// cylinders lie along y: a quarter turn about x.
pub(crate) fn cylinder_z_to_parry() -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2)
}
