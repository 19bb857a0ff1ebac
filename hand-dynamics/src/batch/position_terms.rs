//! Forward kinematics of the bodies and the world terms RNEA and ABA start
//! from, for a block of states: the lane form of
//! `kinematic_terms::update_position_terms`.

use hand_kinematics::{JointKind, Model};

use super::buffers::Buffers;
use super::lane_spatial::{LaneInertia, LaneMotion, V3};
use super::lanes::Lanes;
use super::local_pose::{local_pose, placement_is_translation, turned_into};
use crate::local_transform::coordinate_axis;

/// Per joint, with θ_j = r_j q[c_j] + θ₀_j from `q` (one lane per
/// coordinate): the world pose ⁰T_j = ⁰T_λ · placement_j · motion_j(θ_j),
/// the world motion subspace S_j = (ẑ_j, p_j × ẑ_j) (revolute) or (0, ẑ_j)
/// (prismatic), and the world inertia from (m, ⁰T_j c, R I_c Rᵀ); also
/// θ̇_j = r_j q̇[c_j] from `qd`.
#[inline(always)]
pub(crate) fn update_position_terms<const N: usize>(
    model: &Model,
    buffers: &mut Buffers<N>,
    q: &[Lanes<N>],
    qd: &[Lanes<N>],
) {
    for (j, joint) in model.joints().iter().enumerate() {
        let coupling = &joint.coupling;
        let theta = q[coupling.coordinate] * coupling.ratio + Lanes::splat(coupling.offset);
        buffers.joint_velocities[j] = qd[coupling.coordinate] * coupling.ratio;
        let (done, rest) = buffers.rotations.split_at_mut(j);
        let rotation = &mut rest[0];
        let translation = match joint.parent {
            None => {
                let (r, t) = local_pose(joint, theta);
                rotation.m = r.m;
                t
            }
            Some(p) => {
                let parent_rotation = &done[p];
                let origin = buffers.translations[p]
                    + parent_rotation.apply(&V3::splat(&joint.placement.translation.vector));
                let rotated;
                let placed = if placement_is_translation(joint) {
                    parent_rotation
                } else {
                    rotated = parent_rotation.mul_constant(joint.placement.rotation.matrix());
                    &rotated
                };
                match joint.kind {
                    JointKind::Revolute => {
                        turned_into(placed, joint, theta, rotation);
                        origin
                    }
                    JointKind::Prismatic => {
                        rotation.m = placed.m;
                        origin
                            + placed
                                .apply(&V3::splat(&joint.axis.into_inner()))
                                .scale(theta)
                    }
                }
            }
        };
        let rotation = &buffers.rotations[j];
        let axis = joint.axis.into_inner();
        let z = match coordinate_axis(&axis) {
            Some((k, sign)) => rotation.column(k).scale(Lanes::splat(sign)),
            None => rotation.apply(&V3::splat(&axis)),
        };
        buffers.subspaces[j] = match joint.kind {
            JointKind::Revolute => LaneMotion {
                angular: z,
                linear: translation.cross(&z),
            },
            JointKind::Prismatic => LaneMotion {
                angular: V3::zero(),
                linear: z,
            },
        };
        let body = &joint.inertia;
        let com = translation + rotation.apply(&V3::splat(&body.com));
        let world_inertia = rotation.congruence(&body.inertia);
        LaneInertia::from_com_into(body.mass, &com, &world_inertia, &mut buffers.inertias[j]);
        buffers.translations[j] = translation;
    }
}
