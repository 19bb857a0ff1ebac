//! ^λT_j = placement_j · motion_j(θ_j) of one joint for a lane of angles:
//! the lane form of `Joint::local_pose`.

use hand_kinematics::{Joint, JointKind};
use nalgebra::Matrix3;

use super::lane_sin_cos::sin_cos;
use super::lane_spatial::{M3, V3};
use super::lanes::Lanes;
use crate::local_transform::coordinate_axis;

/// R · R(a, θ) per lane for the rotation R of a frame (`r`): for a
/// coordinate axis a = σ e_k, with (i, j) the axes after k, columns i and j
/// mix, c_i' = c_i cos σθ + c_j sin σθ, c_j' = c_j cos σθ − c_i sin σθ;
/// otherwise R (cos θ 1 + sin θ [a]× + (1 − cos θ) a aᵀ).
#[inline(always)]
pub(crate) fn turned<const N: usize>(r: &M3<N>, joint: &Joint, theta: Lanes<N>) -> M3<N> {
    let a = joint.axis.into_inner();
    match coordinate_axis(&a) {
        Some((k, sign)) => {
            let (s, c) = sin_cos(theta * sign);
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let (ci, cj) = (r.column(i), r.column(j));
            let mut out = *r;
            out.set_column(i, &(ci.scale(c) + cj.scale(s)));
            out.set_column(j, &(cj.scale(c) - ci.scale(s)));
            out
        }
        None => {
            let (s, c) = sin_cos(theta);
            let one_minus = Lanes::splat(1.0) - c;
            let outer = a * a.transpose();
            let cross = a.cross_matrix();
            let rotation = M3 {
                m: std::array::from_fn(|i| {
                    std::array::from_fn(|j| {
                        let identity = if i == j { c } else { Lanes::zero() };
                        identity + s * cross[(i, j)] + one_minus * outer[(i, j)]
                    })
                }),
            };
            r.mul(&rotation)
        }
    }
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
