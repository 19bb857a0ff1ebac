//! What a grasp trial records: its phases and its samples.

use nalgebra::UnitQuaternion;
use serde::{Deserialize, Serialize};

use crate::contacts::ContactStatus;

/// The phase of the protocol a sample belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrialPhase {
    /// The pick protocol's pre-grasp and approach: the object settles on
    /// the table and the open hand moves to the planned palm pose.
    Approach,
    /// Closing the hand.
    Close,
    /// The pick protocol's lift of the palm.
    Lift,
    /// Holding under gravity.
    Hold,
    /// Pushing along +x, −x, +y, −y, +z, −z.
    Push,
}

impl TrialPhase {
    /// The phase's name (`close`, …).
    pub fn name(self) -> &'static str {
        match self {
            Self::Approach => "approach",
            Self::Close => "close",
            Self::Lift => "lift",
            Self::Hold => "hold",
            Self::Push => "push",
        }
    }
}

/// One link's contact with the object in a sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactSample {
    /// The link's body name (`palm` for the base).
    pub link: String,
    /// The finger's name, if the link belongs to one.
    pub finger: Option<String>,
    /// Contact point (world, m): the normal-force weighted centre of the
    /// link's contact points on the object.
    pub point: [f64; 3],
    /// Force of the link on the object over the step (world, N): the
    /// solver's normal and friction impulses of all substeps over dt.
    pub force: [f64; 3],
    /// Torque of that force about the object's centre of mass (world,
    /// N·m).
    #[serde(default)]
    pub torque: [f64; 3],
    /// Sum of the normal forces of the link's contact points (N).
    pub normal_force: f64,
    /// Sum of the friction force magnitudes of its contact points (N).
    pub friction_force: f64,
    /// True when the link presses on the object (normal force above
    /// [`crate::TOUCH_FORCE`]): the links the sample's status counts.
    pub touching: bool,
}

/// The state of a trial at one recorded step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialSample {
    /// Time (s).
    pub time: f64,
    /// Protocol phase.
    pub phase: TrialPhase,
    /// Hand coordinates q.
    pub q: Vec<f64>,
    /// Hand velocities q̇.
    pub qd: Vec<f64>,
    /// Object position (world, m).
    pub object_position: [f64; 3],
    /// Object orientation as a unit quaternion (w, x, y, z).
    pub object_orientation: [f64; 4],
    /// The palm's translation from the outcome's palm pose (world, m):
    /// zero under the palm-up protocol; under the pick protocol the
    /// sample's positions (object, contacts) are in the frame that moves
    /// with the palm, and a world position is the recorded one plus this.
    #[serde(default)]
    pub palm_offset: [f64; 3],
    /// Contact status of the object.
    pub status: ContactStatus,
    /// Normal force of each finger on the object (N), in the model's
    /// finger order.
    pub finger_forces: Vec<f64>,
    /// Normal force of the palm on the object (N).
    pub palm_force: f64,
    /// The links in contact.
    pub contacts: Vec<ContactSample>,
}

/// The coefficients (w, x, y, z) of a unit quaternion.
pub(crate) fn quaternion_wxyz(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}
