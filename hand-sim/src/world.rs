//! Objects under gravity on a table, in rapier: the contact dynamics the
//! grasp simulation builds on.
//!
//! The table is a fixed box whose top face is the plane z = 0 of the world
//! frame; gravity g is any vector (tilting it turns the table into an
//! incline). Each [`SimObject`] becomes a dynamic rigid body with one
//! compound collider of its convex parts at the uniform density m / V, so
//! rapier's mass properties are the object's ([`SimObject::mass_properties`]),
//! with the object's friction and restitution. The table's coefficients are
//! 0 and every object combines with the larger of the two, so at each
//! object's table contact its own μ and e hold, however many objects lie
//! there.

use nalgebra::{Isometry3, Vector3};
use rapier3d_f64::prelude::{
    CoefficientCombineRule, ColliderBuilder, ColliderHandle, PhysicsWorld, RigidBodyBuilder,
    RigidBodyHandle,
};

use crate::error::{Result, SimError};
use crate::object::SimObject;
use crate::parry_conversion::{pose_from_parry, pose_to_parry, vector_from_parry, vector_to_parry};

/// Half extents of the table box (m): a 10 m square, 0.1 m thick.
const TABLE_HALF_EXTENTS: [f64; 3] = [5.0, 5.0, 0.05];

/// An object in a [`TableWorld`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ObjectHandle {
    body: RigidBodyHandle,
    collider: ColliderHandle,
}

/// A table and objects under gravity, stepped by rapier at a fixed step.
pub struct TableWorld {
    world: PhysicsWorld,
    table: ColliderHandle,
    dt: f64,
}

impl TableWorld {
    /// A world with gravity `gravity` (m/s², world axes) and time step `dt`
    /// (s, finite and > 0); the table top is z = 0.
    pub fn new(gravity: Vector3<f64>, dt: f64) -> Result<Self> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(invalid(
                "time step",
                format!("{dt} s is not a finite step > 0"),
            ));
        }
        if !gravity.iter().all(|g| g.is_finite()) {
            return Err(invalid("gravity", format!("{gravity:?} is not finite")));
        }
        let mut world = PhysicsWorld::new();
        world.gravity = vector_to_parry(&gravity);
        world.integration_parameters.dt = dt;
        let [hx, hy, hz] = TABLE_HALF_EXTENTS;
        let table = world.insert_collider(
            ColliderBuilder::cuboid(hx, hy, hz)
                .translation(vector_to_parry(&Vector3::new(0.0, 0.0, -hz)))
                .friction(0.0)
                .restitution(0.0),
            None,
        );
        Ok(Self { world, table, dt })
    }

    /// Adds `object` at `pose` (its frame in the world), at rest; its
    /// friction and restitution hold at its table contact (the larger of
    /// its coefficient and the table's 0).
    pub fn add_object(
        &mut self,
        object: &SimObject,
        pose: &Isometry3<f64>,
    ) -> Result<ObjectHandle> {
        if !pose.translation.vector.iter().all(|v| v.is_finite()) {
            return Err(invalid(
                "object pose",
                format!("`{}` is placed at a non-finite position", object.name),
            ));
        }
        let shapes = object.parry_parts();
        let density = object.mass / object.volume();
        // Never put to sleep: a slow slide must not stop by deactivation.
        let body = RigidBodyBuilder::dynamic()
            .pose(pose_to_parry(pose))
            .can_sleep(false);
        let collider = ColliderBuilder::compound(shapes)
            .density(density)
            .friction(object.friction)
            .friction_combine_rule(CoefficientCombineRule::Max)
            .restitution(object.restitution)
            .restitution_combine_rule(CoefficientCombineRule::Max);
        let (body, collider) = self.world.insert(body, collider);
        Ok(ObjectHandle { body, collider })
    }

    /// Advances the world by one step.
    pub fn step(&mut self) {
        self.world.step();
    }

    /// The time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The object's frame in the world.
    pub fn pose(&self, object: ObjectHandle) -> Isometry3<f64> {
        pose_from_parry(self.world.bodies[object.body].position())
    }

    /// The object's linear velocity (m/s).
    pub fn velocity(&self, object: ObjectHandle) -> Vector3<f64> {
        vector_from_parry(self.world.bodies[object.body].linvel())
    }

    /// The force the table exerts on the object over the last step (N,
    /// world axes): the contact impulses of the step divided by dt; zero
    /// without contact.
    pub fn table_force(&self, object: ObjectHandle) -> Vector3<f64> {
        self.world
            .narrow_phase
            .contact_pair(self.table, object.collider)
            .map(|pair| {
                // The pair's impulse acts on its first collider's partner
                // along the normal from collider 1 to collider 2.
                let impulse = vector_from_parry(pair.total_impulse()) / self.dt;
                if pair.collider1 == self.table {
                    impulse
                } else {
                    -impulse
                }
            })
            .unwrap_or_else(Vector3::zeros)
    }
}

fn invalid(what: &str, reason: String) -> SimError {
    SimError::InvalidObject {
        object: "table world".into(),
        what: what.into(),
        reason,
    }
}
