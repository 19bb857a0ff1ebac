//! Generalised gravity and nonlinear effects.

use hand_kinematics::{forward_kinematics_bodies, JointKind, Model};

use crate::data::DynamicsData;
use crate::error::Result;
use crate::rnea::rnea_core;

/// Generalised gravity G(q) = ∂V/∂q = RNEA(q, 0, 0). Every body carries the
/// force I_k (0, −g) = (m_k c_k × (−g), −m_k g), so the force a joint
/// transmits depends on its subtree's mass m_j and first moment
/// h_j = Σ_{k ∈ subtree(j)} m_k c_k (world centres of mass c_k = ⁰T_k c_body)
/// alone: G_θ(j) = S_jᵀ (h_j × (−g), −m_j g) = ẑ_j · ((h_j − m_j p_j) × (−g))
/// for a revolute joint through p_j about ẑ_j, −m_j ẑ_j · g for a prismatic
/// one; reduced through the couplings (G(c_j) += r_j G_θ(j)). Needs the body
/// poses but no rotational inertia. The result is in `data.gravity`.
pub fn gravity<'a>(model: &Model, data: &'a mut DynamicsData, q: &[f64]) -> Result<&'a [f64]> {
    forward_kinematics_bodies(model, &mut data.kinematics, q)?;
    data.check_model(model)?;
    let joints = model.joints();
    for (j, joint) in joints.iter().enumerate() {
        let pose = &data.kinematics.body_poses[j];
        let body = &joint.inertia;
        let com = pose.translation.vector + pose.rotation * body.com;
        data.mass_moments[j] = (body.mass, com * body.mass);
    }
    let lift = -model.gravity();
    data.gravity.as_mut_slice().fill(0.0);
    for j in (0..joints.len()).rev() {
        let joint = &joints[j];
        let (mass, moment) = data.mass_moments[j];
        let z = &data.kinematics.joint_axes[j];
        let torque = match joint.kind {
            JointKind::Revolute => {
                let p = &data.kinematics.body_poses[j].translation.vector;
                z.dot(&(moment - p * mass).cross(&lift))
            }
            JointKind::Prismatic => mass * z.dot(&lift),
        };
        data.gravity[joint.coupling.coordinate] += joint.coupling.ratio * torque;
        if let Some(p) = joint.parent {
            let parent = &mut data.mass_moments[p];
            parent.0 += mass;
            parent.1 += moment;
        }
    }
    Ok(data.gravity.as_slice())
}

/// Nonlinear effects C(q, q̇) q̇ + G(q) = RNEA(q, q̇, 0), left in `data.tau`.
pub fn nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut DynamicsData,
    q: &[f64],
    qd: &[f64],
) -> Result<&'a [f64]> {
    rnea_core(model, data, q, qd, None, &[])
}
