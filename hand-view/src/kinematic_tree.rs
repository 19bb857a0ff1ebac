//! The kinematic tree of a model in the form the page's FK kernel
//! (`web/src/kinematics.js`) evaluates: ⁰T_body = ⁰T_parent · placement ·
//! motion(ratio · q_c + offset), ⁰T_frame = ⁰T_body · placement, the same
//! formulas as [`hand_kinematics::forward_kinematics()`].
//!
//! Bodies are numbered 0 for the base (palm) and j + 1 for the body of
//! joint j. Poses are 3 × 4 row-major [R p] arrays, metres.

use hand_kinematics::{FrameKind, JointKind, Model, Pose};
use serde::Serialize;

/// A pose as the 12 numbers of [R p], row-major.
pub(crate) fn pose_rows(pose: &Pose) -> [f64; 12] {
    let r = pose.rotation.matrix();
    let p = pose.translation.vector;
    std::array::from_fn(|k| {
        let (i, j) = (k / 4, k % 4);
        if j == 3 {
            p[i]
        } else {
            r[(i, j)]
        }
    })
}

/// The body index of a joint's parent (`None`: the base, body 0).
pub(crate) fn body_of(parent: Option<usize>) -> usize {
    parent.map_or(0, |j| j + 1)
}

/// One independent coordinate and the range of its slider.
#[derive(Debug, Clone, Serialize)]
pub struct CoordinateRange {
    /// Coordinate name (its leader joint's).
    pub name: String,
    /// Lowest slider value: the lower limit, −π (revolute) or −0.1 m
    /// (prismatic) when unbounded.
    pub lower: f64,
    /// Highest slider value, likewise.
    pub upper: f64,
    /// True for a revolute coordinate (shown in degrees).
    pub revolute: bool,
}

/// One joint as the kernel reads it.
#[derive(Debug, Clone, Serialize)]
pub struct JointRecord {
    /// Joint name.
    pub name: String,
    /// Body the joint carries (the parent body), 0 for the base.
    pub parent: usize,
    /// Joint frame in the parent body frame.
    pub placement: [f64; 12],
    /// `revolute` or `prismatic`.
    pub kind: &'static str,
    /// Unit motion axis in the joint frame.
    pub axis: [f64; 3],
    /// Index of the coordinate that drives it.
    pub coordinate: usize,
    /// θ = ratio · q + offset.
    pub ratio: f64,
    /// θ at q = 0.
    pub offset: f64,
}

/// One named frame.
#[derive(Debug, Clone, Serialize)]
pub struct FrameRecord {
    /// Frame name.
    pub name: String,
    /// Body carrying it, 0 for the base.
    pub body: usize,
    /// Frame pose in the body frame.
    pub placement: [f64; 12],
    /// `body`, `fingertip` or `operational`.
    pub kind: &'static str,
}

/// The model's tree: body names, coordinates, joints and frames.
#[derive(Debug, Clone, Serialize)]
pub struct KinematicTree {
    /// Body names: the base first, then one per joint.
    pub bodies: Vec<String>,
    /// Independent coordinates, in q order.
    pub coordinates: Vec<CoordinateRange>,
    /// Joints in topological order (parents first).
    pub joints: Vec<JointRecord>,
    /// Named frames in model order.
    pub frames: Vec<FrameRecord>,
}

impl KinematicTree {
    /// The tree of `model`.
    pub fn new(model: &Model) -> Self {
        let bodies = std::iter::once(model.base_name().to_string())
            .chain(model.joints().iter().map(|j| j.body_name.clone()))
            .collect();
        let coordinates = model
            .coordinates()
            .iter()
            .map(|c| {
                let revolute = model.joints()[c.joint].kind == JointKind::Revolute;
                let unbounded = if revolute { std::f64::consts::PI } else { 0.1 };
                let finite = |v: f64, fallback: f64| if v.is_finite() { v } else { fallback };
                CoordinateRange {
                    name: c.name.clone(),
                    lower: finite(c.limits.lower, -unbounded),
                    upper: finite(c.limits.upper, unbounded),
                    revolute,
                }
            })
            .collect();
        let joints = model
            .joints()
            .iter()
            .map(|j| JointRecord {
                name: j.name.clone(),
                parent: body_of(j.parent),
                placement: pose_rows(&j.placement),
                kind: match j.kind {
                    JointKind::Revolute => "revolute",
                    JointKind::Prismatic => "prismatic",
                },
                axis: [j.axis.x, j.axis.y, j.axis.z],
                coordinate: j.coupling.coordinate,
                ratio: j.coupling.ratio,
                offset: j.coupling.offset,
            })
            .collect();
        let frames = model
            .frames()
            .iter()
            .map(|f| FrameRecord {
                name: f.name.clone(),
                body: body_of(f.parent),
                placement: pose_rows(&f.placement),
                kind: match f.kind {
                    FrameKind::Body => "body",
                    FrameKind::Fingertip => "fingertip",
                    FrameKind::Operational => "operational",
                },
            })
            .collect();
        Self {
            bodies,
            coordinates,
            joints,
            frames,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hand_kinematics::{builtin, forward_kinematics, Data};

    /// ⁰T_body by the kernel's formula from the exported records alone.
    fn kernel_pose(tree: &KinematicTree, q: &[f64]) -> Vec<Pose> {
        let rows = |m: &[f64; 12]| {
            Pose::from_parts(
                nalgebra::Translation3::new(m[3], m[7], m[11]),
                nalgebra::Rotation3::from_matrix_unchecked(nalgebra::Matrix3::new(
                    m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10],
                )),
            )
        };
        let mut poses = vec![Pose::identity()];
        for j in &tree.joints {
            let theta = j.ratio * q[j.coordinate] + j.offset;
            let axis = nalgebra::Unit::new_normalize(nalgebra::Vector3::from(j.axis));
            let motion = if j.kind == "revolute" {
                Pose::from_parts(
                    nalgebra::Translation3::identity(),
                    nalgebra::Rotation3::from_axis_angle(&axis, theta),
                )
            } else {
                Pose::from_parts(
                    (axis.into_inner() * theta).into(),
                    nalgebra::Rotation3::identity(),
                )
            };
            poses.push(poses[j.parent] * rows(&j.placement) * motion);
        }
        poses
    }

    #[test]
    fn the_exported_tree_reproduces_forward_kinematics() {
        for name in ["seed_finger_coupled", "seed_hand", "modular_hand"] {
            let model = builtin::load(name).unwrap();
            let tree = KinematicTree::new(&model);
            let q: Vec<f64> = tree
                .coordinates
                .iter()
                .map(|c| c.lower + 0.3 * (c.upper - c.lower))
                .collect();
            let mut data = Data::new(&model);
            forward_kinematics(&model, &mut data, &q).unwrap();
            let poses = kernel_pose(&tree, &q);
            for (j, pose) in data.body_poses.iter().enumerate() {
                let error = (pose.to_homogeneous() - poses[j + 1].to_homogeneous())
                    .abs()
                    .max();
                assert!(error < 1e-12, "{name} body {j}: {error:e}");
            }
        }
    }
}
