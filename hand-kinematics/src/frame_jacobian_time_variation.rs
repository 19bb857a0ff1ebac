//! Time derivative of a frame Jacobian.

use nalgebra::Matrix6xX;

use crate::data::Data;
use crate::error::{check_len, Result};
use crate::joint::JointKind;
use crate::model::Model;

/// J̇ of frame `frame` (6 × nq, same convention as [`crate::frame_jacobian()`])
/// at the (q, q̇) of the last [`crate::forward_kinematics_velocity`] call.
/// For a revolute joint j, with ż_j = ω_j × ẑ_j and v_f = v_b + ω_b × (p_f − p_b)
/// the velocity of the frame origin on body b:
/// d/dt [ẑ × (p_f − p_j); ẑ] = [ż × (p_f − p_j) + ẑ × (v_f − v_j); ż];
/// for a prismatic joint, [ż; 0]. J̇ q̇ is the velocity-product acceleration.
pub fn frame_jacobian_time_variation(
    model: &Model,
    data: &Data,
    frame: usize,
    jacobian_dot: &mut Matrix6xX<f64>,
) -> Result<()> {
    model.check_frame(frame)?;
    data.check_model(model)?;
    check_len("jacobian_dot columns", model.nq(), jacobian_dot.ncols())?;
    jacobian_dot.as_mut_slice().fill(0.0);
    let Some(body) = model.frames[frame].parent else {
        return Ok(());
    };
    let p_f = data.frame_poses[frame].translation.vector;
    let w_b = data.body_angular_velocities[body];
    let v_f = data.body_linear_velocities[body]
        + w_b.cross(&(p_f - data.body_poses[body].translation.vector));
    let mut cursor = Some(body);
    while let Some(j) = cursor {
        let joint = &model.joints[j];
        let z = data.joint_axes[j];
        let z_dot = data.body_angular_velocities[j].cross(&z);
        let ratio = joint.coupling.ratio;
        let mut col = jacobian_dot.column_mut(joint.coupling.coordinate);
        match joint.kind {
            JointKind::Revolute => {
                let p_j = data.body_poses[j].translation.vector;
                let lin =
                    z_dot.cross(&(p_f - p_j)) + z.cross(&(v_f - data.body_linear_velocities[j]));
                for k in 0..3 {
                    col[k] += ratio * lin[k];
                    col[k + 3] += ratio * z_dot[k];
                }
            }
            JointKind::Prismatic => {
                for k in 0..3 {
                    col[k] += ratio * z_dot[k];
                }
            }
        }
        cursor = joint.parent;
    }
    Ok(())
}
