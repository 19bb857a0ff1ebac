//! Forward kinematics of the bodies and the world terms RNEA and ABA start
//! from, for a block of states: the lane form of
//! `kinematic_terms::update_position_terms`.

use hand_kinematics::{JointKind, Model, Real};

use super::buffers::Buffers;
use super::lane_spatial::{congruence, mul_constant, splat_vector, LaneInertia, LaneMotion, V3};
use super::lanes::Lanes;
use super::local_pose::{local_pose, placement_is_translation, turned_into};
use crate::local_transform::coordinate_axis;
use crate::vector3::{add, column, cross, mat_vec, scale};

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
                *rotation = r;
                t
            }
            Some(p) => {
                let parent_rotation = &done[p];
                let origin = add(
                    &buffers.translations[p],
                    &mat_vec(
                        parent_rotation,
                        &splat_vector(&joint.placement.translation.vector),
                    ),
                );
                let rotated;
                let placed = if placement_is_translation(joint) {
                    parent_rotation
                } else {
                    rotated = mul_constant(parent_rotation, joint.placement.rotation.matrix());
                    &rotated
                };
                match joint.kind {
                    JointKind::Revolute => {
                        turned_into(placed, joint, theta, rotation);
                        origin
                    }
                    JointKind::Prismatic => {
                        *rotation = *placed;
                        let axis = mat_vec(placed, &splat_vector(&joint.axis.into_inner()));
                        add(&origin, &scale(&axis, theta))
                    }
                }
            }
        };
        let rotation = &buffers.rotations[j];
        let axis = joint.axis.into_inner();
        let z = match coordinate_axis(&axis) {
            Some((k, sign)) => scale(&column(rotation, k), Lanes::splat(sign)),
            None => mat_vec(rotation, &splat_vector(&axis)),
        };
        buffers.subspaces[j] = match joint.kind {
            JointKind::Revolute => LaneMotion {
                angular: z,
                linear: cross(&translation, &z),
            },
            JointKind::Prismatic => LaneMotion {
                angular: V3::zeros(),
                linear: z,
            },
        };
        let body = &joint.inertia;
        let com = add(&translation, &mat_vec(rotation, &splat_vector(&body.com)));
        let world_inertia = congruence(rotation, &body.inertia);
        buffers.inertias[j] = LaneInertia::from_com(Lanes::splat(body.mass), &com, &world_inertia);
        buffers.translations[j] = translation;
    }
}
