//! The spatial algebra of [`crate::spatial`] with [`Lanes`] entries
//! (`Motion<Lanes<N>>` and the rest are the same types and formulas), and
//! what only the batch needs: constants splatted into every lane, products
//! with a matrix the same in every lane, and the axis turn of a vector.

use nalgebra::{Matrix3, Vector3};

use super::lanes::Lanes;
use crate::spatial::{Force, Motion, SpatialInertia};
use crate::vector3::mat_mul;
use hand_kinematics::Real;

/// A 3-vector per lane.
pub(crate) type V3<const N: usize> = Vector3<Lanes<N>>;
/// A 3 × 3 matrix per lane.
pub(crate) type M3<const N: usize> = Matrix3<Lanes<N>>;
/// A spatial motion per lane.
pub(crate) type LaneMotion<const N: usize> = Motion<Lanes<N>>;
/// A spatial force per lane.
pub(crate) type LaneForce<const N: usize> = Force<Lanes<N>>;
/// A rigid-body inertia per lane.
pub(crate) type LaneInertia<const N: usize> = SpatialInertia<Lanes<N>>;

/// `v` in every lane.
#[inline(always)]
pub(crate) fn splat_vector<const N: usize>(v: &Vector3<f64>) -> V3<N> {
    V3::new(Lanes::splat(v.x), Lanes::splat(v.y), Lanes::splat(v.z))
}

/// `a` in every lane.
#[inline(always)]
pub(crate) fn splat_matrix<const N: usize>(a: &Matrix3<f64>) -> M3<N> {
    let k = |i: usize, j: usize| Lanes::splat(a[(i, j)]);
    M3::new(
        k(0, 0),
        k(0, 1),
        k(0, 2),
        k(1, 0),
        k(1, 1),
        k(1, 2),
        k(2, 0),
        k(2, 1),
        k(2, 2),
    )
}

/// R(e_k, φ) v with (c, s) = (cos φ, sin φ) ([`crate::local_transform`]'s turn).
#[inline(always)]
pub(crate) fn turned<const N: usize>(v: &V3<N>, k: usize, c: Lanes<N>, s: Lanes<N>) -> V3<N> {
    match k {
        0 => V3::new(v.x, c * v.y - s * v.z, s * v.y + c * v.z),
        1 => V3::new(s * v.z + c * v.x, v.y, c * v.z - s * v.x),
        _ => V3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z),
    }
}

/// A B for a B that is the same in every lane.
#[inline(always)]
pub(crate) fn mul_constant<const N: usize>(a: &M3<N>, b: &Matrix3<f64>) -> M3<N> {
    mat_mul(a, &splat_matrix(b))
}

/// R S Rᵀ for a symmetric S the same in every lane, only the upper
/// triangle formed and mirrored.
#[inline(always)]
pub(crate) fn congruence<const N: usize>(r: &M3<N>, s: &Matrix3<f64>) -> M3<N> {
    symmetric_product(&mul_constant(r, s), r)
}

/// A Rᵀ for an A = R S with S symmetric (so A Rᵀ is symmetric): the upper
/// triangle formed and mirrored.
#[inline(always)]
pub(crate) fn symmetric_product<const N: usize>(a: &M3<N>, r: &M3<N>) -> M3<N> {
    let entry =
        |i: usize, j: usize| a[(i, 0)] * r[(j, 0)] + a[(i, 1)] * r[(j, 1)] + a[(i, 2)] * r[(j, 2)];
    let (xy, xz, yz) = (entry(0, 1), entry(0, 2), entry(1, 2));
    M3::new(
        entry(0, 0),
        xy,
        xz,
        xy,
        entry(1, 1),
        yz,
        xz,
        yz,
        entry(2, 2),
    )
}
