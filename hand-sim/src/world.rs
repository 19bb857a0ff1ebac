//! The simulated world: hands, objects and an optional table under gravity,
//! stepped by rapier at a fixed step.
//!
//! The table is a box whose top face is the plane z = 0 of the world
//! frame, on a kinematic body that [`SimWorld::move_table`] can translate;
//! gravity g is any vector (tilting it turns the table into an incline)
//! and may change from step to step ([`SimWorld::set_gravity`]). Each [`SimObject`] becomes a dynamic rigid body with one
//! compound collider of its convex parts at the uniform density m / V, so
//! rapier's mass properties are the object's ([`SimObject::mass_properties`]),
//! with the object's friction and restitution. Each hand is a multibody in
//! reduced coordinates ([`crate::hand_body`]). The table's and the hand's
//! coefficients are 0 and every object combines with the larger of the two,
//! so at each of an object's contacts its own μ and e hold.

use hand_check::{check_finite, check_len, check_positive, check_slice, invalid};
use hand_kinematics::Model;
use nalgebra::{Isometry3, Vector3};
use rapier3d_f64::prelude::{
    CoefficientCombineRule, ColliderBuilder, ColliderHandle, PhysicsWorld, RigidBodyBuilder,
    RigidBodyHandle,
};

use crate::collider_role::ColliderRole;
use crate::contacts::{LinkContact, ObjectContacts};
use crate::error::{Result, SimError};
use crate::hand_body::HandBody;
use crate::object::SimObject;
use crate::parry_conversion::{
    matrix_to_parry, pose_from_parry, pose_to_parry, vector_from_parry, vector_to_parry,
};
use crate::solver_wrench::pair_wrench;
use parry3d_f64::mass_properties::MassProperties as ParryMassProperties;

/// Half extents of the table box (m): a 10 m square, 0.1 m thick.
const TABLE_HALF_EXTENTS: [f64; 3] = [5.0, 5.0, 0.05];

/// Penetration (m) of a hand link into an object that the start check
/// tolerates.
const START_OVERLAP: f64 = 1e-4;

/// Speed (m/s) beyond which a body is said to have blown up: no grasp
/// moves anything at 100 m/s.
pub const BLOW_UP_SPEED: f64 = 100.0;

/// An object in a [`SimWorld`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ObjectHandle {
    body: RigidBodyHandle,
    collider: ColliderHandle,
}

/// A hand in a [`SimWorld`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HandHandle(usize);

/// Hands, objects and an optional table under gravity.
pub struct SimWorld {
    world: PhysicsWorld,
    table: Option<(RigidBodyHandle, ColliderHandle)>,
    objects: Vec<(String, ObjectHandle)>,
    hands: Vec<HandBody>,
    dt: f64,
    time: f64,
}

impl SimWorld {
    /// An empty world with gravity `gravity` (m/s², world axes) and time
    /// step `dt` (s, finite and > 0).
    pub fn new(gravity: Vector3<f64>, dt: f64) -> Result<Self> {
        check_positive("time step", dt)?;
        check_finite("gravity", gravity.as_slice())?;
        let mut world = PhysicsWorld::new();
        world.gravity = vector_to_parry(&gravity);
        world.integration_parameters.dt = dt;
        Ok(Self {
            world,
            table: None,
            objects: Vec::new(),
            hands: Vec::new(),
            dt,
            time: 0.0,
        })
    }

    /// A world with a table whose top is z = 0 ([`SimWorld::new`] and
    /// [`SimWorld::add_table`]).
    pub fn with_table(gravity: Vector3<f64>, dt: f64) -> Result<Self> {
        let mut world = Self::new(gravity, dt)?;
        world.add_table();
        Ok(world)
    }

    /// Adds the table (a box with its top face at z = 0 on a kinematic
    /// body at rest, friction and restitution 0 so that each object's own
    /// hold at its contact); a second call does nothing.
    pub fn add_table(&mut self) {
        if self.table.is_some() {
            return;
        }
        let [hx, hy, hz] = TABLE_HALF_EXTENTS;
        let body = self
            .world
            .bodies
            .insert(RigidBodyBuilder::kinematic_position_based().can_sleep(false));
        let collider = self.world.colliders.insert_with_parent(
            ColliderBuilder::cuboid(hx, hy, hz)
                .translation(vector_to_parry(&Vector3::new(0.0, 0.0, -hz)))
                .friction(0.0)
                .restitution(0.0)
                .user_data(ColliderRole::Table.encode()),
            body,
            &mut self.world.bodies,
        );
        self.table = Some((body, collider));
    }

    /// Moves the table to `offset` from its home (top at z = 0) by the end
    /// of the next step: rapier moves
    /// the kinematic body there over the step, at velocity
    /// (offset − offset_now) / dt, which its contacts carry.
    pub fn move_table(&mut self, offset: &Vector3<f64>) -> Result<()> {
        let body = self.table_body(offset)?;
        self.world.bodies[body].set_next_kinematic_translation(vector_to_parry(offset));
        Ok(())
    }

    /// The table's body, for a move to the finite `offset`.
    fn table_body(&self, offset: &Vector3<f64>) -> Result<RigidBodyHandle> {
        let Some((body, _)) = self.table else {
            return Err(invalid("table", "the world has no table to move").into());
        };
        check_finite("table offset", offset.as_slice())?;
        Ok(body)
    }

    /// Puts the table at `offset` from its home now, at rest.
    pub fn place_table(&mut self, offset: &Vector3<f64>) -> Result<()> {
        let body = self.table_body(offset)?;
        let body = &mut self.world.bodies[body];
        body.set_translation(vector_to_parry(offset), true);
        body.set_next_kinematic_translation(vector_to_parry(offset));
        Ok(())
    }

    /// The table's translation from its home, where its top is z = 0
    /// (zero without a table).
    pub fn table_offset(&self) -> Vector3<f64> {
        self.table.map_or_else(Vector3::zeros, |(body, _)| {
            vector_from_parry(self.world.bodies[body].translation())
        })
    }

    /// Sets gravity (m/s², world axes, finite) for the next steps.
    pub fn set_gravity(&mut self, gravity: &Vector3<f64>) -> Result<()> {
        check_finite("gravity", gravity.as_slice())?;
        self.world.gravity = vector_to_parry(gravity);
        Ok(())
    }

    /// Adds `object` at `pose` (its frame in the world), at rest; its
    /// friction and restitution hold at its contacts (the larger of its
    /// coefficient and the table's or hand's 0).
    pub fn add_object(
        &mut self,
        object: &SimObject,
        pose: &Isometry3<f64>,
    ) -> Result<ObjectHandle> {
        check_finite(
            &format!("the position of object `{}`", object.name),
            pose.translation.vector.as_slice(),
        )?;
        let index = self.objects.len();
        let shapes = object.parry_parts();
        let density = object.mass / object.volume();
        // Never put to sleep: a slow slide must not stop by deactivation.
        let body = RigidBodyBuilder::dynamic()
            .pose(pose_to_parry(pose))
            .can_sleep(false);
        let collider = ColliderBuilder::compound(shapes);
        let collider = if object.is_mesh() {
            let m = object.mass_properties();
            collider.mass_properties(ParryMassProperties::with_inertia_matrix(
                vector_to_parry(&m.center_of_mass),
                m.mass,
                matrix_to_parry(&m.inertia),
            ))
        } else {
            collider.density(density)
        };
        let collider = collider
            .friction(object.friction)
            .friction_combine_rule(CoefficientCombineRule::Max)
            .restitution(object.restitution)
            .restitution_combine_rule(CoefficientCombineRule::Max)
            .user_data(ColliderRole::Object(index).encode());
        let (body, collider) = self.world.insert(body, collider);
        let handle = ObjectHandle { body, collider };
        self.objects.push((object.name.clone(), handle));
        Ok(handle)
    }

    /// Adds the hand `model` with its palm at `base_pose` and its
    /// coordinates at `q` (length nq, within limits), at rest.
    pub fn add_hand(
        &mut self,
        model: &Model,
        base_pose: &Isometry3<f64>,
        q: &[f64],
    ) -> Result<HandHandle> {
        let index = self.hands.len();
        let hand = HandBody::build(&mut self.world, index, model, base_pose, q)?;
        self.hands.push(hand);
        Ok(HandHandle(index))
    }

    /// The hand's body: its model and links.
    pub fn hand(&self, hand: HandHandle) -> &HandBody {
        &self.hands[hand.0]
    }

    /// Writes the hand's coordinates q and velocities q̇ (length nq each).
    pub fn hand_state(&self, hand: HandHandle, q: &mut [f64], qd: &mut [f64]) -> Result<()> {
        let body = &self.hands[hand.0];
        let nq = body.model().nq();
        check_len("hand state q", nq, q.len())?;
        check_len("hand state q̇", nq, qd.len())?;
        body.read_state(&self.world, q, qd);
        Ok(())
    }

    /// Sets the hand's coordinate torques τ (length nq, finite; N·m or N)
    /// for the next steps.
    pub fn set_hand_torques(&mut self, hand: HandHandle, tau: &[f64]) -> Result<()> {
        let body = &self.hands[hand.0];
        let nq = body.model().nq();
        check_slice("hand torques", nq, tau)?;
        self.hands[hand.0].apply_torques(&mut self.world, tau);
        Ok(())
    }

    /// The world pose of the hand's palm.
    pub fn hand_base_pose(&self, hand: HandHandle) -> Isometry3<f64> {
        self.hands[hand.0].base_pose(&self.world)
    }

    /// The world pose of the body of the hand's model joint `joint`.
    pub fn hand_link_pose(&self, hand: HandHandle, joint: usize) -> Result<Isometry3<f64>> {
        let body = &self.hands[hand.0];
        if joint >= body.model().nj() {
            return Err(invalid(
                "hand joint",
                format!("{joint} is not below nj = {}", body.model().nj()),
            )
            .into());
        }
        Ok(body.link_pose(&self.world, joint))
    }

    /// Advances the world by one step. A body whose state turns
    /// non-finite or faster than [`BLOW_UP_SPEED`] stops the simulation
    /// with an error naming the time and the body.
    pub fn step(&mut self) -> Result<()> {
        self.world.step();
        self.time += self.dt;
        for (name, object) in &self.objects {
            let rb = &self.world.bodies[object.body];
            let speed = vector_from_parry(rb.linvel()).norm();
            let position_finite = vector_from_parry(rb.translation())
                .iter()
                .all(|v| v.is_finite());
            if !(position_finite && speed <= BLOW_UP_SPEED) {
                return Err(self.blew_up(format!("object `{name}`"), speed));
            }
        }
        for hand in &self.hands {
            let (speed, joint) = hand.fastest_link(&self.world);
            if speed > BLOW_UP_SPEED {
                let link = &hand.model().joints()[joint].body_name;
                return Err(self.blew_up(
                    format!("link `{link}` of hand `{}`", hand.model().name),
                    speed,
                ));
            }
        }
        Ok(())
    }

    fn blew_up(&self, body: String, speed: f64) -> SimError {
        SimError::BlewUp {
            time: self.time,
            body,
            reason: format!("speed {speed:.3e} m/s (bound {BLOW_UP_SPEED} m/s, or not finite)"),
        }
    }

    /// Sets the number of rapier solver iterations (sub-steps) per step
    /// (≥ 1; rapier's default is 4).
    pub fn set_solver_iterations(&mut self, iterations: usize) -> Result<()> {
        if iterations == 0 {
            return Err(invalid("solver iterations", "must be ≥ 1").into());
        }
        self.world.integration_parameters.num_solver_iterations = iterations;
        Ok(())
    }

    /// The time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The simulated time (s): the number of steps times dt.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The object's frame in the world.
    pub fn pose(&self, object: ObjectHandle) -> Isometry3<f64> {
        pose_from_parry(self.world.bodies[object.body].position())
    }

    /// The object's linear velocity (m/s).
    pub fn velocity(&self, object: ObjectHandle) -> Vector3<f64> {
        vector_from_parry(self.world.bodies[object.body].linvel())
    }

    /// Applies the force `force` (N) at the object's centre of mass and
    /// the torque `torque` (N·m), world axes, over the next steps,
    /// replacing any earlier ones.
    pub fn push_object(
        &mut self,
        object: ObjectHandle,
        force: &Vector3<f64>,
        torque: &Vector3<f64>,
    ) {
        let rb = &mut self.world.bodies[object.body];
        rb.reset_forces(false);
        rb.reset_torques(false);
        rb.add_force(vector_to_parry(force), false);
        rb.add_torque(vector_to_parry(torque), false);
    }

    /// The object's angular velocity (rad/s, world axes).
    pub fn angular_velocity(&self, object: ObjectHandle) -> Vector3<f64> {
        vector_from_parry(self.world.bodies[object.body].angvel())
    }

    /// The normal force the table exerts on the object over the last step
    /// (N, world axes): the normal impulses of the step divided by dt;
    /// zero without contact or without a table. The table's friction is
    /// not included: rapier's rigid-body friction model (one constraint
    /// per manifold with a twist term) keeps no per-step total of it.
    pub fn table_force(&self, object: ObjectHandle) -> Vector3<f64> {
        let Some((_, table)) = self.table else {
            return Vector3::zeros();
        };
        self.world
            .narrow_phase
            .contact_pair(table, object.collider)
            .map(|pair| {
                // The pair's impulse pushes its second collider along the
                // normal from collider 1 to collider 2.
                let impulse = vector_from_parry(pair.total_impulse()) / self.dt;
                if pair.collider1 == table {
                    impulse
                } else {
                    -impulse
                }
            })
            .unwrap_or_else(Vector3::zeros)
    }

    /// The object's centre of mass (world, m).
    pub fn centre_of_mass(&self, object: ObjectHandle) -> Vector3<f64> {
        vector_from_parry(self.world.bodies[object.body].center_of_mass())
    }

    /// The contacts of the hands' links with `object` over the last step,
    /// one entry per touching link, written into `out` (cleared first; its
    /// capacity is reused, so a caller that keeps `out` allocates nothing
    /// once it has grown). Each link's force and torque are those the
    /// solver applied to the object over the whole step, normal and
    /// friction, all substeps (`solver_wrench`); the deepest penetration
    /// of a link into the object is exact (`penetration_depth`).
    pub fn object_contacts(&self, object: ObjectHandle, out: &mut ObjectContacts) {
        out.clear();
        let centre = self.centre_of_mass(object);
        for pair in self.world.narrow_phase.contact_pairs_with(object.collider) {
            let other = if pair.collider2 == object.collider {
                pair.collider1
            } else {
                pair.collider2
            };
            let Some(ColliderRole::Hand(part)) = self
                .world
                .colliders
                .get(other)
                .and_then(|c| ColliderRole::decode(c.user_data))
            else {
                continue;
            };
            let wrench = pair_wrench(pair, object.collider, &centre, self.dt);
            let mut contact = LinkContact::new(part);
            contact.force = wrench.force;
            contact.torque = wrench.torque;
            contact.normal_force = wrench.normal_force;
            contact.friction_force = wrench.friction_force;
            contact.point = wrench.point;
            let graph = self.hands[part.hand].hull_graph(other);
            out.depth
                .add(&self.world.colliders, other, graph, object.collider, pair);
            out.push(contact);
        }
        let deepest = out
            .depth
            .deepest(&self.world.colliders, |link| self.hull_graph(link));
        out.set_max_penetration(deepest);
    }

    /// The deepest penetration of a hand link into `object` by parry's
    /// `contact` query of every hand collider against the whole object:
    /// the reference of `penetration_depth`'s query.
    #[cfg(test)]
    pub(crate) fn reference_max_penetration(&self, object: ObjectHandle) -> f64 {
        let object = &self.world.colliders[object.collider];
        self.hands
            .iter()
            .flat_map(|hand| hand.colliders())
            .map(|&handle| {
                let link = &self.world.colliders[handle];
                parry3d_f64::query::contact(
                    link.position(),
                    link.shape(),
                    object.position(),
                    object.shape(),
                    0.0,
                )
                .ok()
                .flatten()
                .map_or(0.0, |c| (-c.dist).max(0.0))
            })
            .fold(0.0, f64::max)
    }

    /// The vertex graph of the hand collider `collider` when it is a convex
    /// hull.
    fn hull_graph(&self, collider: ColliderHandle) -> Option<&crate::hull_support::HullGraph> {
        let Some(ColliderRole::Hand(part)) =
            ColliderRole::decode(self.world.colliders[collider].user_data)
        else {
            return None;
        };
        self.hands[part.hand].hull_graph(collider)
    }

    /// Checks that no hand link penetrates `object` (named `name`) by more
    /// than 0.1 mm at the current poses: an error names the link.
    pub fn check_start_overlap(&self, object: ObjectHandle, name: &str) -> Result<()> {
        let collider = &self.world.colliders[object.collider];
        self.check_shape_overlap(collider.shape(), collider.position(), name)
    }

    /// [`SimWorld::check_start_overlap`] for `object` at `pose` before it
    /// is added.
    pub(crate) fn check_overlap_at(&self, object: &SimObject, pose: &Isometry3<f64>) -> Result<()> {
        let shape = rapier3d_f64::prelude::SharedShape::compound(object.parry_parts());
        self.check_shape_overlap(shape.as_ref(), &pose_to_parry(pose), &object.name)
    }

    fn check_shape_overlap(
        &self,
        shape: &dyn parry3d_f64::shape::Shape,
        pose: &parry3d_f64::math::Pose,
        name: &str,
    ) -> Result<()> {
        for hand in &self.hands {
            for &handle in hand.colliders() {
                let collider = &self.world.colliders[handle];
                let contact = parry3d_f64::query::contact(
                    collider.position(),
                    collider.shape(),
                    pose,
                    shape,
                    0.0,
                )
                .ok()
                .flatten();
                if let Some(contact) = contact.filter(|c| c.dist < -START_OVERLAP) {
                    let part = match ColliderRole::decode(collider.user_data) {
                        Some(ColliderRole::Hand(part)) => part,
                        _ => continue,
                    };
                    let link = part
                        .joint
                        .map_or("palm", |j| hand.model().joints()[j].body_name.as_str());
                    return Err(SimError::InvalidGrasp {
                        what: format!("start pose of `{name}`"),
                        reason: format!(
                            "interpenetrates link `{link}` of hand `{}` by {:.2} mm",
                            hand.model().name,
                            -contact.dist * 1e3
                        ),
                    });
                }
            }
        }
        Ok(())
    }
}
