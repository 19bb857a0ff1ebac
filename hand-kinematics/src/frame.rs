//! Named frames attached to bodies, and fingers.

use crate::Pose;
use serde::{Deserialize, Serialize};

/// What a frame stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum FrameKind {
    /// The frame of a body (link), at the body origin.
    Body,
    /// A fingertip (tool) frame.
    Fingertip,
    /// Any other operational frame (sensor, contact point, the palm centre).
    Operational,
}

/// A named frame rigidly attached to a body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Unique name.
    pub name: String,
    /// Joint whose body carries the frame; `None` for the base.
    pub parent: Option<usize>,
    /// Frame pose in the body frame.
    pub placement: Pose,
    /// What it stands for.
    pub kind: FrameKind,
}

/// One finger: the chain of joints from the palm to a fingertip frame.
///
/// What counts as a finger in a URDF, and where its tip is put, is the rule
/// of [`crate::fingertip`]; [`crate::Model::set_fingertip`] moves a tip.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Finger {
    /// Finger name (`thumb`, `index`, …).
    pub name: String,
    /// Index of the fingertip frame.
    pub tip_frame: usize,
    /// Physical joints from the palm to the tip, in order.
    pub joints: Vec<usize>,
    /// Independent coordinates that move the tip, ascending.
    pub coordinates: Vec<usize>,
    /// True when the tip was estimated from the distal link's geometry
    /// because the description gives no tip link (see [`crate::fingertip`]);
    /// false for a tip the description or [`crate::Model::set_fingertip`]
    /// names.
    #[serde(default)]
    pub tip_estimated: bool,
}
