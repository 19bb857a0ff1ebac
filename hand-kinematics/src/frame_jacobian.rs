//! Frame Jacobians, world-aligned at the frame origin.

use nalgebra::Matrix6xX;

use crate::data::Data;
use crate::error::{check_len, Result};
use crate::joint::JointKind;
use crate::model::Model;

/// The 6 × nq Jacobian of frame `frame` at the posture of the last
/// [`crate::forward_kinematics()`] call, rows `[linear; angular]`, expressed in
/// the world frame at the frame origin (Pinocchio's LOCAL_WORLD_ALIGNED):
/// column c sums, over the joints j on the frame's chain driven by qc,
/// ratio_j · [ẑ_j × (p_f − p_j); ẑ_j] (revolute) or ratio_j · [ẑ_j; 0] (prismatic).
/// This is J_joint · S with the coupling matrix S.
pub fn frame_jacobian(
    model: &Model,
    data: &Data,
    frame: usize,
    jacobian: &mut Matrix6xX<f64>,
) -> Result<()> {
    model.check_frame(frame)?;
    data.check_model(model)?;
    check_len("jacobian columns", model.nq(), jacobian.ncols())?;
    jacobian.as_mut_slice().fill(0.0);
    let p_f = data.frame_poses[frame].translation.vector;
    let mut cursor = model.frames[frame].parent;
    while let Some(j) = cursor {
        let joint = &model.joints[j];
        let z = data.joint_axes[j];
        let ratio = joint.coupling.ratio;
        let mut col = jacobian.column_mut(joint.coupling.coordinate);
        match joint.kind {
            JointKind::Revolute => {
                let lin = z.cross(&(p_f - data.body_poses[j].translation.vector));
                col[0] += ratio * lin.x;
                col[1] += ratio * lin.y;
                col[2] += ratio * lin.z;
                col[3] += ratio * z.x;
                col[4] += ratio * z.y;
                col[5] += ratio * z.z;
            }
            JointKind::Prismatic => {
                col[0] += ratio * z.x;
                col[1] += ratio * z.y;
                col[2] += ratio * z.z;
            }
        }
        cursor = joint.parent;
    }
    Ok(())
}
