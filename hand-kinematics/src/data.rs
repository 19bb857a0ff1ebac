//! Per-call buffers of the kinematic algorithms, sized once from a [`Model`].

use crate::Pose;
use hand_check::InputError;
use nalgebra::{Matrix6xX, Vector3};

use crate::model::Model;

/// Working memory for one [`Model`]. Algorithms take `(&Model, &mut Data, …)`
/// and allocate nothing; results stay here until the next call.
#[derive(Debug, Clone)]
pub struct Data {
    /// Physical joint positions θ (length nj), from the last FK call.
    pub joint_positions: Vec<f64>,
    /// Physical joint velocities θ̇ (length nj), from the last velocity call.
    pub joint_velocities: Vec<f64>,
    /// World pose of every body ⁰T_j (length nj).
    pub body_poses: Vec<Pose>,
    /// World pose of every named frame (same order as `Model::frames`).
    pub frame_poses: Vec<Pose>,
    /// World motion axis of every joint, ⁰R_j · axis_j.
    pub joint_axes: Vec<Vector3<f64>>,
    /// Angular velocity of every body, world frame.
    pub body_angular_velocities: Vec<Vector3<f64>>,
    /// Linear velocity of every body origin, world frame.
    pub body_linear_velocities: Vec<Vector3<f64>>,
    /// A 6 × nq Jacobian buffer for algorithms that need one (IK, dexterity).
    pub jacobian: Matrix6xX<f64>,
    /// Joint indices of one chain (capacity nj), for chain-only algorithms.
    pub(crate) chain: Vec<usize>,
}

impl Data {
    /// Buffers sized for `model`.
    pub fn new(model: &Model) -> Self {
        let nj = model.nj();
        Self {
            joint_positions: vec![0.0; nj],
            joint_velocities: vec![0.0; nj],
            body_poses: vec![Pose::identity(); nj],
            frame_poses: vec![Pose::identity(); model.frames().len()],
            joint_axes: vec![Vector3::zeros(); nj],
            body_angular_velocities: vec![Vector3::zeros(); nj],
            body_linear_velocities: vec![Vector3::zeros(); nj],
            jacobian: Matrix6xX::zeros(model.nq()),
            chain: Vec::with_capacity(nj),
        }
    }

    /// Checks that this `Data` was sized for `model` (same joint, frame and
    /// coordinate counts), so that algorithms never index out of bounds.
    /// The passing test is inlined; the error is built out of line.
    #[inline]
    pub fn check_model(&self, model: &Model) -> crate::Result<()> {
        if self.sizes() == (model.nj(), model.frames().len(), model.nq()) {
            Ok(())
        } else {
            Err(self.mismatch(model))
        }
    }

    /// (joints, frames, coordinates) these buffers were sized for.
    #[inline]
    fn sizes(&self) -> (usize, usize, usize) {
        (
            self.body_poses.len(),
            self.frame_poses.len(),
            self.jacobian.ncols(),
        )
    }

    #[cold]
    #[inline(never)]
    fn mismatch(&self, model: &Model) -> crate::KinematicsError {
        let sizes = self.sizes();
        let expected = (model.nj(), model.frames().len(), model.nq());
        crate::KinematicsError::Input(InputError::InvalidParameter {
            what: "data".into(),
            reason: format!(
                "sized for another model ({} joints, {} frames, {} coordinates; model `{}` has {}, {}, {})",
                sizes.0, sizes.1, sizes.2, model.name, expected.0, expected.1, expected.2
            ),
        })
    }

    /// World pose of body `parent` (`None`: the base, at the identity).
    #[inline]
    pub fn body_pose(&self, parent: Option<usize>) -> Pose {
        match parent {
            Some(j) => self.body_poses[j],
            None => Pose::identity(),
        }
    }
}
