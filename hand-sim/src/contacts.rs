//! What touches an object: the contact force of each hand link on it, and
//! the object's contact status (paper 000's colours).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::collider_role::HandPart;
use crate::penetration_depth::DeepestPenetration;

/// Normal force (N) above which a link counts as touching.
pub const TOUCH_FORCE: f64 = 1e-3;

/// The contact of one hand link (or the palm) with an object over one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkContact {
    /// The hand part.
    pub part: HandPart,
    /// Sum of the normal forces of the link's contact points (N).
    pub normal_force: f64,
    /// Sum of the friction force magnitudes of the contact points (N).
    pub friction_force: f64,
    /// Total force of the link on the object over the step (N, world
    /// axes): the solver's normal and friction impulses of every substep
    /// divided by dt.
    pub force: Vector3<f64>,
    /// Total torque of the link's contact forces on the object about its
    /// centre of mass (N·m, world axes).
    pub torque: Vector3<f64>,
    /// The normal-force weighted centre of the contact points (world, m).
    pub point: Vector3<f64>,
}

impl LinkContact {
    pub(crate) fn new(part: HandPart) -> Self {
        Self {
            part,
            normal_force: 0.0,
            friction_force: 0.0,
            force: Vector3::zeros(),
            torque: Vector3::zeros(),
            point: Vector3::zeros(),
        }
    }

    /// True when the link presses on the object (normal force above
    /// [`TOUCH_FORCE`]).
    pub fn touching(&self) -> bool {
        self.normal_force > TOUCH_FORCE
    }
}

/// An object's contact status: paper 000's white (none), yellow (one
/// finger) and green (several fingers). The palm is not a finger.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactStatus {
    /// No finger touches the object.
    None,
    /// Exactly one finger touches it.
    OneFinger,
    /// Two or more fingers touch it.
    SeveralFingers,
}

impl ContactStatus {
    /// The status of an object that `fingers` distinct fingers touch.
    pub fn of_finger_count(fingers: usize) -> Self {
        match fingers {
            0 => Self::None,
            1 => Self::OneFinger,
            _ => Self::SeveralFingers,
        }
    }
}

/// The hand contacts of one object over one step, one entry per link
/// that has contact points, and the deepest penetration of a link into it
/// at the step's end.
#[derive(Debug, Clone, Default)]
pub struct ObjectContacts {
    links: Vec<LinkContact>,
    max_penetration: f64,
    pub(crate) depth: DeepestPenetration,
}

impl ObjectContacts {
    /// An empty report.
    pub fn new() -> Self {
        Self::default()
    }

    pub(crate) fn clear(&mut self) {
        self.links.clear();
        self.max_penetration = 0.0;
        self.depth.clear();
    }

    pub(crate) fn set_max_penetration(&mut self, depth: f64) {
        self.max_penetration = depth;
    }

    pub(crate) fn push(&mut self, contact: LinkContact) {
        self.links.push(contact);
    }

    /// The links with contact points.
    pub fn links(&self) -> &[LinkContact] {
        &self.links
    }

    /// The number of distinct fingers that touch the object.
    pub fn fingers_touching(&self) -> usize {
        let mut seen = 0u64;
        let mut count = 0;
        for link in self.links.iter().filter(|l| l.touching()) {
            if let Some(f) = link.part.finger {
                let bit = 1u64 << (f % 64);
                if seen & bit == 0 {
                    seen |= bit;
                    count += 1;
                }
            }
        }
        count
    }

    /// none / one finger / several fingers.
    pub fn status(&self) -> ContactStatus {
        ContactStatus::of_finger_count(self.fingers_touching())
    }

    /// The deepest penetration of any link into the object at the step's
    /// end (m; 0 without contact): exact, parry's depth query
    /// (`crate::penetration_depth`).
    pub fn max_penetration(&self) -> f64 {
        self.max_penetration
    }

    /// The total force of the hand on the object (N, world axes).
    pub fn total_force(&self) -> Vector3<f64> {
        self.links.iter().map(|l| l.force).sum()
    }

    /// The total torque of the hand on the object about its centre of mass
    /// (N·m, world axes).
    pub fn total_torque(&self) -> Vector3<f64> {
        self.links.iter().map(|l| l.torque).sum()
    }
}
