//! The loads a protocol puts on a held object, which plans are ranked by:
//! its weight m g and, with pushes, the weight plus each push of magnitude
//! P along ±x, ±y, ±z of the world, turned into the object frame of each
//! candidate. The world's axes are the object's for an object resting
//! upright on a table (the pick protocol); under the palm-up protocol the
//! world is the palm frame turned so that its normal opposes gravity
//! ([`crate::grasp::GraspPlacement::palm_pose`]), so its axes in the object
//! frame depend on the candidate's palm pose.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use crate::grasp_config::GraspConfig;
use crate::object::SimObject;

/// How the world sits relative to a candidate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WorldFrame {
    /// The world's axes are the object's.
    Object,
    /// The palm's normal against gravity (the palm-up protocol).
    PalmUp,
}

/// The loads of a protocol (see the module).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProtocolLoads {
    /// The object's weight m g (N, world axes; non-zero).
    pub weight: Vector3<f64>,
    /// Magnitude P (N, ≥ 0) of the pushes along ±x, ±y, ±z of the world;
    /// 0 for the weight alone.
    pub push: f64,
    /// Where the world's axes are.
    pub world: WorldFrame,
}

impl ProtocolLoads {
    /// The palm-up protocol's loads on `object` under `config`: its weight
    /// m g and the six pushes of magnitude `push_factor` · m.
    pub fn palm_up(object: &SimObject, config: &GraspConfig) -> Self {
        Self {
            weight: config.gravity * object.mass,
            push: config.push_factor * object.mass,
            world: WorldFrame::PalmUp,
        }
    }

    /// The loads as forces in the object frame of a candidate whose palm
    /// is at `palm` (object frame), `palm_in_world` the palm's world
    /// rotation under [`WorldFrame::PalmUp`]: m g, then m g ± P e_k.
    pub(crate) fn in_object_frame(
        &self,
        palm: &Isometry3<f64>,
        palm_in_world: &UnitQuaternion<f64>,
    ) -> Vec<Vector3<f64>> {
        let world_to_object = match self.world {
            WorldFrame::Object => UnitQuaternion::identity(),
            WorldFrame::PalmUp => palm.rotation * palm_in_world.inverse(),
        };
        let mut loads = vec![world_to_object * self.weight];
        if self.push > 0.0 {
            for k in 0..3 {
                for sign in [1.0, -1.0] {
                    let push = Vector3::ith(k, sign * self.push);
                    loads.push(world_to_object * (self.weight + push));
                }
            }
        }
        loads
    }
}
