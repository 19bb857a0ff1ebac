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
/// **The rule** (applied by the URDF loader, [`crate::Model::from_urdf_str`]):
///
/// - After fixed joints are merged, every *body* is the child link of a
///   movable joint plus the links hung on it by fixed joints. A **finger** is
///   the chain from the base to a *leaf body*: a body that carries no other
///   movable joint. So a finger always contains a movable joint, and a
///   wrist's bodies (which carry the palm and its fingers) end no finger.
/// - Links hung on the base by fixed joints only (an `ee_link`, an `imu`
///   sensor frame on the palm), and leaf links on fixed joints of a body that
///   goes on into further movable joints (a sensor on a middle phalanx), are
///   **frames, not fingers** ([`FrameKind::Operational`]).
/// - **Tip link**: the leaf links merged into the leaf body through fixed
///   joints (a fixed child link past the last movable joint) are the
///   candidates. The first (depth-first, children in file order) whose name
///   contains `tip` (any case) is the tip; failing that, the one farthest
///   from the body origin. The finger is named after the tip link without a
///   trailing `_tip_head` or `_tip`.
/// - **Estimated tip** (no such link): the tip is put at the far end of the
///   distal body's geometry along the finger, flagged
///   [`crate::Finger::tip_estimated`], in a new frame `<distal link>_tip` (or
///   `<distal link>_estimated_tip` when that name is taken) on the distal body,
///   with the body's orientation.
///   The geometry is the body's collision geometry, or, when it has none,
///   its `<visual>` geometry. With no geometry at all the tip is the distal
///   link's own frame (the last joint's axis), still flagged as estimated.
///
/// [`crate::Model::set_fingertip`] overrides either choice.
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
    /// because the description gives no tip link (see [`Finger`]);
    /// false for a tip the description or [`crate::Model::set_fingertip`]
    /// names.
    #[serde(default)]
    pub tip_estimated: bool,
}
