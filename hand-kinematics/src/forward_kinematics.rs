//! Forward kinematics of the whole tree.

use crate::data::Data;
use crate::error::{check_finite, check_len, Result};
use crate::joint::JointKind;
use crate::model::Model;
use crate::Pose;

/// World pose of every body and frame at posture `q` (length nq):
/// ⁰T_j = ⁰T_parent(j) · placement_j · motion_j(θ_j), θ_j = ratio_j q_c(j) + offset_j,
/// and ⁰T_f = ⁰T_parent(f) · placement_f for every named frame.
/// Also fills the world joint axes used by the Jacobians.
///
/// ```
/// use hand_kinematics::{builtin, forward_kinematics, Data};
/// let model = builtin::seed_finger().unwrap();
/// let mut data = Data::new(&model);
/// forward_kinematics(&model, &mut data, &[0.0; 4]).unwrap();
/// let tip = data.frame_poses[model.fingers()[0].tip_frame].translation.vector;
/// assert!((tip.x - 0.055).abs() < 1e-12);
/// ```
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    forward_kinematics_bodies(model, data, q)?;
    update_frame_poses(model, data);
    Ok(())
}

/// The body pass of [`forward_kinematics()`] alone: world poses and world axes
/// of every body, not the named frames (what the dynamics algorithms need).
pub fn forward_kinematics_bodies(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    data.check_model(model)?;
    check_posture(model, q)?;
    model.joint_positions_into(q, &mut data.joint_positions)?;
    for (j, joint) in model.joints.iter().enumerate() {
        let local = joint.local_pose(data.joint_positions[j]);
        let world = match joint.parent {
            Some(p) => compose(&data.body_poses[p], &local),
            None => local,
        };
        data.joint_axes[j] = world.rotation * joint.axis.into_inner();
        data.body_poses[j] = world;
    }
    Ok(())
}

/// `Model::check_configuration("q", q)` with the passing test inlined into
/// the caller (length and one finite test per entry); only a failure pays
/// for the call that names the offending entry.
#[inline(always)]
pub(crate) fn check_posture(model: &Model, q: &[f64]) -> Result<()> {
    if q.len() == model.nq() && q.iter().all(|x| x.is_finite()) {
        return Ok(());
    }
    report_bad_posture(model, q)
}

#[cold]
#[inline(never)]
fn report_bad_posture(model: &Model, q: &[f64]) -> Result<()> {
    model.check_configuration("q", q)
}

/// Recomputes the world pose of every named frame from the body poses.
pub fn update_frame_poses(model: &Model, data: &mut Data) {
    let identity = Pose::identity();
    for (pose, frame) in data.frame_poses.iter_mut().zip(&model.frames) {
        *pose = match frame.parent {
            Some(p) if frame.placement == identity => data.body_poses[p],
            Some(p) => compose(&data.body_poses[p], &frame.placement),
            None => frame.placement,
        };
    }
}

/// a · b for rigid transforms: (R_a R_b, R_a t_b + t_a).
#[inline(always)]
fn compose(a: &Pose, b: &Pose) -> Pose {
    Pose::from_parts(
        (a.translation.vector + a.rotation * b.translation.vector).into(),
        a.rotation * b.rotation,
    )
}

/// Forward kinematics plus body velocities at (q, q̇):
/// ω_j = ω_p + ẑ_j θ̇_j (revolute), v_j = v_p + ω_p × (p_j − p_p) + ẑ_j θ̇_j (prismatic),
/// with θ̇_j = ratio_j q̇_c(j). Needed by [`crate::frame_jacobian_time_variation()`].
pub fn forward_kinematics_velocity(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
) -> Result<()> {
    check_len("qd", model.nq(), qd.len())?;
    check_finite("qd", qd)?;
    forward_kinematics(model, data, q)?;
    for (j, joint) in model.joints.iter().enumerate() {
        let rate = joint.coupling.ratio * qd[joint.coupling.coordinate];
        data.joint_velocities[j] = rate;
        let p = data.body_poses[j].translation.vector;
        let (mut w, mut v) = match joint.parent {
            Some(par) => {
                let wp = data.body_angular_velocities[par];
                let pp = data.body_poses[par].translation.vector;
                (wp, data.body_linear_velocities[par] + wp.cross(&(p - pp)))
            }
            None => (nalgebra::Vector3::zeros(), nalgebra::Vector3::zeros()),
        };
        match joint.kind {
            JointKind::Revolute => w += data.joint_axes[j] * rate,
            JointKind::Prismatic => v += data.joint_axes[j] * rate,
        }
        data.body_angular_velocities[j] = w;
        data.body_linear_velocities[j] = v;
    }
    Ok(())
}
