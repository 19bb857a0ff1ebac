//! 3-vector and 3 × 3 matrix arithmetic over any [`Real`], entry by entry
//! and always inlined: a lane type then stays in vector registers inside
//! the batch's per-instruction-set functions, where nalgebra's generic
//! operators (loops over storage, calls the optimiser does not always
//! inline, compiled for the baseline target) would not. For `f64` each is
//! nalgebra's operator with the same operations in the same order.

use hand_kinematics::Real;
use nalgebra::{Matrix3, Vector3};

/// a + b.
#[inline(always)]
pub(crate) fn add<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> Vector3<T> {
    Vector3::new(a.x + b.x, a.y + b.y, a.z + b.z)
}

/// a − b.
#[inline(always)]
pub(crate) fn sub<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> Vector3<T> {
    Vector3::new(a.x - b.x, a.y - b.y, a.z - b.z)
}

/// a s.
#[inline(always)]
pub(crate) fn scale<T: Real>(a: &Vector3<T>, s: T) -> Vector3<T> {
    Vector3::new(a.x * s, a.y * s, a.z * s)
}

/// a × b.
#[inline(always)]
pub(crate) fn cross<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        a.y * b.z - a.z * b.y,
        a.z * b.x - a.x * b.z,
        a.x * b.y - a.y * b.x,
    )
}

/// a · b = (a_x b_x + a_y b_y) + a_z b_z.
#[inline(always)]
pub(crate) fn dot<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> T {
    a.x * b.x + a.y * b.y + a.z * b.z
}

/// M v, row by row (M_i0 v_0 + M_i1 v_1) + M_i2 v_2.
#[inline(always)]
pub(crate) fn mat_vec<T: Real>(m: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
    Vector3::new(row_dot(m, 0, v), row_dot(m, 1, v), row_dot(m, 2, v))
}

/// A B, entry by entry (A_i0 B_0j + A_i1 B_1j) + A_i2 B_2j.
#[inline(always)]
pub(crate) fn mat_mul<T: Real>(a: &Matrix3<T>, b: &Matrix3<T>) -> Matrix3<T> {
    let (b0, b1, b2) = (column(b, 0), column(b, 1), column(b, 2));
    Matrix3::new(
        row_dot(a, 0, &b0),
        row_dot(a, 0, &b1),
        row_dot(a, 0, &b2),
        row_dot(a, 1, &b0),
        row_dot(a, 1, &b1),
        row_dot(a, 1, &b2),
        row_dot(a, 2, &b0),
        row_dot(a, 2, &b1),
        row_dot(a, 2, &b2),
    )
}

/// Row i of M dotted with v: (M_i0 v_0 + M_i1 v_1) + M_i2 v_2.
#[inline(always)]
pub(crate) fn row_dot<T: Real>(m: &Matrix3<T>, i: usize, v: &Vector3<T>) -> T {
    m[(i, 0)] * v.x + m[(i, 1)] * v.y + m[(i, 2)] * v.z
}

/// Column j of M.
#[inline(always)]
pub(crate) fn column<T: Real>(m: &Matrix3<T>, j: usize) -> Vector3<T> {
    Vector3::new(m[(0, j)], m[(1, j)], m[(2, j)])
}

/// A + B.
#[inline(always)]
pub(crate) fn mat_add<T: Real>(a: &Matrix3<T>, b: &Matrix3<T>) -> Matrix3<T> {
    Matrix3::new(
        a.m11 + b.m11,
        a.m12 + b.m12,
        a.m13 + b.m13,
        a.m21 + b.m21,
        a.m22 + b.m22,
        a.m23 + b.m23,
        a.m31 + b.m31,
        a.m32 + b.m32,
        a.m33 + b.m33,
    )
}
