//! Where a pick trial starts and how its palm moves: the palm at its
//! planned pose at the grasp and the object resting on the table (world
//! frame, the table's top at z = 0, the palm at the grasp), and the
//! palm's [`PalmPath`] from the pre-grasp through the lift.

use nalgebra::Isometry3;

use crate::palm_path::PalmPath;

/// The start of a pick trial (see the module).
#[derive(Debug, Clone, PartialEq)]
pub struct PickScene {
    /// The palm's world pose at the grasp (d = 0).
    pub palm: Isometry3<f64>,
    /// The object's world pose at rest on the table.
    pub object: Isometry3<f64>,
    /// The palm's translation d(t) from `palm`.
    pub path: PalmPath,
}
