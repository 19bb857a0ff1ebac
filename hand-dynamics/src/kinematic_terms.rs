//! The position-level quantities every dynamics algorithm starts from.

use hand_kinematics::{forward_kinematics_bodies, JointKind, Model};

use crate::data::DynamicsData;
use crate::error::Result;
use crate::spatial::{Motion, SpatialInertia};

/// Forward kinematics of the bodies (named frames are not updated), then per joint the world motion subspace at the world
/// origin S_j = (ẑ_j, p_j × ẑ_j) for a revolute joint through p_j, or (0, ẑ_j)
/// for a prismatic one, and per body its world spatial inertia from
/// (m, c = ⁰T_j c_body, I_c = R I_body Rᵀ).
pub(crate) fn update_position_terms(
    model: &Model,
    data: &mut DynamicsData,
    q: &[f64],
) -> Result<()> {
    forward_kinematics_bodies(model, &mut data.kinematics, q)?;
    for (j, joint) in model.joints().iter().enumerate() {
        let pose = &data.kinematics.body_poses[j];
        let z = data.kinematics.joint_axes[j];
        data.subspaces[j] = match joint.kind {
            JointKind::Revolute => Motion {
                angular: z,
                linear: pose.translation.vector.cross(&z),
            },
            JointKind::Prismatic => Motion {
                angular: nalgebra::Vector3::zeros(),
                linear: z,
            },
        };
        let body = &joint.inertia;
        let rotation = pose.rotation;
        let r = rotation.matrix();
        let com = pose.translation.vector + r * body.com;
        data.inertias[j] =
            SpatialInertia::from_com(body.mass, &com, &(r * body.inertia * r.transpose()));
    }
    Ok(())
}

/// θ̇ = ratio · q̇\[c\] for every joint into `out`.
#[inline]
pub(crate) fn joint_rates(model: &Model, qd: &[f64], out: &mut [f64]) {
    for (o, joint) in out.iter_mut().zip(model.joints()) {
        *o = joint.coupling.ratio * qd[joint.coupling.coordinate];
    }
}
