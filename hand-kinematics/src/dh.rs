//! Denavit–Hartenberg rows, standard and modified (Craig) conventions.

use crate::Pose;
use nalgebra::{Rotation3, Translation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::joint::JointKind;

/// Which D-H convention a table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DhConvention {
    /// Standard (distal) D-H: A_i = Rot_z(θ_i) · Trans_z(d_i) · Trans_x(a_i) · Rot_x(α_i).
    #[default]
    Standard,
    /// Modified (proximal, Craig) D-H: A_i = Rot_x(α_{i−1}) · Trans_x(a_{i−1}) · Rot_z(θ_i) · Trans_z(d_i),
    /// with row i holding α_{i−1}, a_{i−1}, θ_i, d_i.
    Modified,
}

/// One D-H row in SI units. For a revolute joint θ = q + theta_offset; for a
/// prismatic joint d = q + d and θ = theta_offset.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DhRow {
    /// Constant part of θ (rad).
    pub theta_offset: f64,
    /// Offset along z (m).
    pub d: f64,
    /// Length along x (m).
    pub a: f64,
    /// Twist about x (rad).
    pub alpha: f64,
    /// Which parameter the joint varies.
    pub kind: JointKind,
}

fn rot_z(angle: f64) -> Pose {
    Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::z_axis(), angle),
    )
}

fn rot_x(angle: f64) -> Pose {
    Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::x_axis(), angle),
    )
}

impl DhRow {
    /// The homogeneous transform A_i(q) of this row, by the textbook formula
    /// (used as the reference in tests).
    pub fn transform(&self, convention: DhConvention, q: f64) -> Pose {
        let (theta, d) = match self.kind {
            JointKind::Revolute => (q + self.theta_offset, self.d),
            JointKind::Prismatic => (self.theta_offset, self.d + q),
        };
        match convention {
            DhConvention::Standard => {
                rot_z(theta)
                    * Pose::translation(0.0, 0.0, d)
                    * Pose::translation(self.a, 0.0, 0.0)
                    * rot_x(self.alpha)
            }
            DhConvention::Modified => {
                rot_x(self.alpha)
                    * Pose::translation(self.a, 0.0, 0.0)
                    * rot_z(theta)
                    * Pose::translation(0.0, 0.0, d)
            }
        }
    }

    /// Splits A_i(q) = before · motion_z(q) · after into the constant parts
    /// around the joint motion about (or along) z.
    pub fn split(&self, convention: DhConvention) -> (Pose, Pose) {
        match (convention, self.kind) {
            (DhConvention::Standard, JointKind::Revolute) => (
                rot_z(self.theta_offset),
                Pose::translation(self.a, 0.0, self.d) * rot_x(self.alpha),
            ),
            (DhConvention::Standard, JointKind::Prismatic) => (
                rot_z(self.theta_offset) * Pose::translation(0.0, 0.0, self.d),
                Pose::translation(self.a, 0.0, 0.0) * rot_x(self.alpha),
            ),
            (DhConvention::Modified, JointKind::Revolute) => (
                rot_x(self.alpha)
                    * Pose::translation(self.a, 0.0, self.d)
                    * rot_z(self.theta_offset),
                Pose::identity(),
            ),
            (DhConvention::Modified, JointKind::Prismatic) => (
                rot_x(self.alpha)
                    * Pose::translation(self.a, 0.0, 0.0)
                    * rot_z(self.theta_offset)
                    * Pose::translation(0.0, 0.0, self.d),
                Pose::identity(),
            ),
        }
    }
}

/// Product A_1(q_1) ⋯ A_n(q_n) of a chain: the textbook forward kinematics of
/// one D-H table, an independent reference for the tree algorithm.
pub fn dh_chain_transform(convention: DhConvention, rows: &[DhRow], q: &[f64]) -> Pose {
    rows.iter()
        .zip(q)
        .fold(Pose::identity(), |acc, (row, &qi)| {
            acc * row.transform(convention, qi)
        })
}
