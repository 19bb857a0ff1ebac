//! ^λT_j = placement_j · motion_j(θ_j) of one joint for a lane of angles:
//! the lane form of `Joint::local_pose`.

use hand_kinematics::{Joint, JointKind};
use nalgebra::Matrix3;

use super::lane_sin_cos::sin_cos;
use super::lane_spatial::{M3, V3};
use super::lanes::Lanes;
use crate::local_transform::coordinate_axis;

/// R · R(a, θ) per lane for the rotation R of a frame (`r`) into `out`:
/// for a coordinate axis a = σ e_k, with (i, j) the axes after k, columns i
/// and j mix, c_i' = c_i cos σθ + c_j sin σθ, c_j' = c_j cos σθ − c_i sin σθ;
/// otherwise R (cos θ 1 + sin θ [a]× + (1 − cos θ) a aᵀ). Written entry by
/// entry into its place, as a 3 × 3 matrix of lanes is too large to move
/// without a call to `memcpy`.
#[inline(always)]
pub(crate) fn turned_into<const N: usize>(
    r: &M3<N>,
    joint: &Joint,
    theta: Lanes<N>,
    out: &mut M3<N>,
) {
    let a = joint.axis.into_inner();
    match coordinate_axis(&a) {
        Some((k, sign)) => {
            let (s, c) = sin_cos(theta * sign);
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            for (row, o) in r.m.iter().zip(&mut out.m) {
                let (ri, rj) = (row[i], row[j]);
                o[i] = ri * c + rj * s;
                o[j] = rj * c - ri * s;
                o[k] = row[k];
            }
        }
        None => {
            let (s, c) = sin_cos(theta);
            let one_minus = Lanes::splat(1.0) - c;
            let outer = a * a.transpose();
            let cross = a.cross_matrix();
            let mut rotation = M3 {
                m: [[Lanes::zero(); 3]; 3],
            };
            for (i, row) in rotation.m.iter_mut().enumerate() {
                for (j, x) in row.iter_mut().enumerate() {
                    let identity = if i == j { c } else { Lanes::zero() };
                    *x = identity + s * cross[(i, j)] + one_minus * outer[(i, j)];
                }
            }
            r.mul_into(&rotation, out);
        }
    }
}

/// [`turned_into`] as a value.
#[inline(always)]
pub(crate) fn turned<const N: usize>(r: &M3<N>, joint: &Joint, theta: Lanes<N>) -> M3<N> {
    let mut out = M3 {
        m: [[Lanes::zero(); 3]; 3],
    };
    turned_into(r, joint, theta, &mut out);
    out
}

/// ^λT_j as (R, t) per lane: a revolute joint turns the placement's
/// rotation and keeps its origin, a prismatic one keeps the rotation and
/// moves the origin to t_p + R_p a θ.
#[inline(always)]
pub(crate) fn local_pose<const N: usize>(joint: &Joint, theta: Lanes<N>) -> (M3<N>, V3<N>) {
    let p = &joint.placement;
    let rotation = M3::splat(p.rotation.matrix());
    let origin = V3::splat(&p.translation.vector);
    match joint.kind {
        JointKind::Revolute => (turned(&rotation, joint, theta), origin),
        JointKind::Prismatic => {
            let step = V3::splat(&(p.rotation * joint.axis.into_inner()));
            (rotation, origin + step.scale(theta))
        }
    }
}

/// `true` when the placement of `joint` does not rotate.
#[inline(always)]
pub(crate) fn placement_is_translation(joint: &Joint) -> bool {
    joint.placement.rotation.matrix() == &Matrix3::identity()
}
