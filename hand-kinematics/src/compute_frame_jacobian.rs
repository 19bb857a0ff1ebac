//! A frame Jacobian straight from q, computing only the frame's own chain.

use nalgebra::Matrix6xX;

use crate::data::Data;
use crate::error::Result;
use crate::forward_kinematics::check_posture;
use crate::frame_jacobian::frame_jacobian;
use crate::model::Model;

/// The Jacobian of frame `frame` at posture `q` (as [`frame_jacobian()`] after
/// [`crate::forward_kinematics()`]) computing the poses of the joints on the
/// frame's chain only: ⁰T_j = ⁰T_parent(j) · placement_j · motion_j(θ_j) for
/// the d joints from the base to the frame, then the frame pose. Costs O(d)
/// instead of O(nj); the other bodies and frames in `data` are left as they
/// were (Pinocchio's `computeFrameJacobian`).
pub fn compute_frame_jacobian(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    jacobian: &mut Matrix6xX<f64>,
) -> Result<()> {
    check_posture(model, q)?;
    model.check_frame(frame)?;
    data.check_model(model)?;
    let joints = model.joints();
    data.chain.clear();
    let mut cursor = model.frames()[frame].parent;
    while let Some(j) = cursor {
        data.chain.push(j);
        cursor = joints[j].parent;
    }
    for k in (0..data.chain.len()).rev() {
        let j = data.chain[k];
        let joint = &joints[j];
        let theta = joint.coupling.position(q[joint.coupling.coordinate]);
        data.joint_positions[j] = theta;
        let local = joint.local_pose(theta);
        let world = match joint.parent {
            Some(p) => data.body_poses[p] * local,
            None => local,
        };
        data.joint_axes[j] = world.rotation * joint.axis.into_inner();
        data.body_poses[j] = world;
    }
    let f = &model.frames()[frame];
    data.frame_poses[frame] = data.body_pose(f.parent) * f.placement;
    frame_jacobian(model, data, frame, jacobian)
}
