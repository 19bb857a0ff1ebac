//! A hand [`Model`] as a rapier multibody in reduced coordinates.
//!
//! The palm (the model's base) is a fixed body at the hand's base pose
//! (rapier 0.36 integrates a multibody twice per step when its root is
//! kinematic, so the palm does not move), and each branch off the palm (a
//! finger) is a multibody rooted on it ([`branch_anchors`]); every model joint becomes a one-degree-of-freedom
//! multibody joint whose child body frame is the model's body frame:
//! `frame₁ = placement · R_x→axis`, `frame₂ = R_x→axis`, so rapier's free
//! axis (its local x) is the model's joint axis and the joint coordinate is
//! θ. Each link carries the model's mass, centre of mass and inertia (its
//! colliders are massless), the joint's damping (implicit in rapier),
//! armature and dry friction, and its position limits; a mimic joint is
//! rapier's dof coupling θ = ratio · θ_leader + offset. A coordinate's
//! torque τᵢ acts on its leader joint as the pair +τ a / −τ a on the child
//! and parent bodies (a force pair through one point for a prismatic
//! joint), which is the generalised force τᵢ on qᵢ and nothing else.

use hand_check::check_finite;
use hand_kinematics::{JointKind, Model, Shape};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::{
    CoefficientCombineRule, ColliderBuilder, ColliderHandle, GenericJointBuilder, Group,
    InteractionGroups, InteractionTestMode, JointAxesMask, JointAxis, MassProperties,
    MultibodyDofCoupling, MultibodyJointHandle, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle,
    SharedShape,
};

use crate::collider_role::{ColliderRole, HandPart};
use crate::error::{invalid_hand, kinematics, Result};
use crate::hull_reduction::{reduced_hull, HULL_TOLERANCE};
use crate::hull_support::HullGraph;
use crate::parry_conversion::{
    cylinder_z_to_parry, matrix_to_parry, pose_from_parry, pose_to_parry, vector_from_parry,
    vector_to_parry,
};

/// The hand's colliders touch everything but hands: the links of one
/// hand do not collide with each other or the palm (self-collision is
/// hand-kinematics' distance check, not a contact).
const HAND_GROUPS: InteractionGroups = InteractionGroups::new(
    Group::GROUP_1,
    Group::GROUP_1.complement(),
    InteractionTestMode::And,
);

/// Index of the angular x axis in rapier's spatial coordinates.
const ANGULAR_X: usize = 3;
/// Index of the linear x axis in rapier's spatial coordinates.
const LINEAR_X: usize = 0;

/// One hand in a [`crate::SimWorld`]: its model and the rapier bodies of its palm
/// and links.
#[derive(Debug, Clone)]
pub struct HandBody {
    model: Model,
    base: RigidBodyHandle,
    /// Body of each model joint.
    links: Vec<RigidBodyHandle>,
    /// Multibody joint of each model joint.
    joints: Vec<MultibodyJointHandle>,
    /// Finger of each model joint (index into `model.fingers()`).
    finger_of_joint: Vec<Option<usize>>,
    /// Colliders of the palm and links.
    colliders: Vec<ColliderHandle>,
    /// The vertex graph of each collider that is a convex hull.
    hull_graphs: Vec<Option<HullGraph>>,
}

impl HandBody {
    /// Builds the hand `model` in the rapier sets `physics` with its base at `base_pose` and
    /// its coordinates at `q` (length nq, finite). `hand` is the index the
    /// world gives it.
    pub(crate) fn build(
        physics: &mut PhysicsWorld,
        hand: usize,
        model: &Model,
        base_pose: &Isometry3<f64>,
        q: &[f64],
    ) -> Result<Self> {
        model
            .check_configuration("hand start configuration", q)
            .map_err(|e| kinematics(model, e))?;
        check_finite(
            "hand base position",
            base_pose.translation.vector.as_slice(),
        )?;
        let base = physics.bodies.insert(
            RigidBodyBuilder::fixed()
                .pose(pose_to_parry(base_pose))
                .can_sleep(false),
        );
        let anchors = branch_anchors(model);
        let mut anchor_bodies = vec![base; model.nj()];
        for (j, &anchor) in anchors.iter().enumerate() {
            if anchor == j && j != anchors[0] {
                anchor_bodies[j] = physics.bodies.insert(
                    RigidBodyBuilder::fixed()
                        .pose(pose_to_parry(base_pose))
                        .can_sleep(false),
                );
            }
        }
        let mut links: Vec<RigidBodyHandle> = Vec::with_capacity(model.nj());
        let mut joints = Vec::with_capacity(model.nj());
        for joint in model.joints() {
            let parent_pose = match joint.parent {
                None => *base_pose,
                Some(p) => pose_from_parry(physics.bodies[links[p]].position()),
            };
            let inertia = &joint.inertia;
            let body_pose = parent_pose * isometry(&joint.placement);
            let body = physics.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .pose(pose_to_parry(&body_pose))
                    .additional_mass_properties(MassProperties::with_inertia_matrix(
                        vector_to_parry(&inertia.com),
                        inertia.mass,
                        matrix_to_parry(&inertia.inertia),
                    ))
                    .can_sleep(false),
            );
            let align = x_to(&joint.axis);
            let frame1 = isometry(&joint.placement) * align;
            let locked = match joint.kind {
                JointKind::Revolute => JointAxesMask::LOCKED_REVOLUTE_AXES,
                JointKind::Prismatic => JointAxesMask::LOCKED_PRISMATIC_AXES,
            };
            let free_axis = match joint.kind {
                JointKind::Revolute => JointAxis::AngX,
                JointKind::Prismatic => JointAxis::LinX,
            };
            let mut builder = GenericJointBuilder::new(locked)
                .local_frame1(pose_to_parry(&frame1))
                .local_frame2(pose_to_parry(&Isometry3::from_parts(
                    nalgebra::Translation3::identity(),
                    align,
                )))
                .contacts_enabled(false);
            let limits = joint.limits;
            if limits.lower.is_finite() || limits.upper.is_finite() {
                builder = builder.limits(free_axis, [limits.lower, limits.upper]);
            }
            let j = links.len();
            let parent_body = joint.parent.map_or(anchor_bodies[anchors[j]], |p| links[p]);
            let handle = physics
                .multibody_joints
                .insert(parent_body, body, builder.build(), true)
                .ok_or_else(|| {
                    invalid_hand(model, &joint.name, "closes a kinematic loop".into())
                })?;
            links.push(body);
            joints.push(handle);
        }
        let mut finger_of_joint = vec![None; model.nj()];
        for (f, finger) in model.fingers().iter().enumerate() {
            for &j in &finger.joints {
                finger_of_joint[j].get_or_insert(f);
            }
        }
        let mut colliders = Vec::with_capacity(model.geometries().len());
        let mut hull_graphs = Vec::with_capacity(model.geometries().len());
        for geometry in model.geometries() {
            let (shape, correction) = shape_of(model, &geometry.name, &geometry.shape)?;
            hull_graphs.push(shape.as_convex_polyhedron().map(HullGraph::new));
            let body = geometry.parent.map_or(base, |j| links[j]);
            let role = ColliderRole::Hand(HandPart {
                hand,
                joint: geometry.parent,
                finger: geometry.parent.and_then(|j| finger_of_joint[j]),
            });
            let collider = ColliderBuilder::new(shape)
                .position(pose_to_parry(&(isometry(&geometry.placement) * correction)))
                .density(0.0)
                .friction(0.0)
                .friction_combine_rule(CoefficientCombineRule::Max)
                .restitution(0.0)
                .restitution_combine_rule(CoefficientCombineRule::Max)
                .collision_groups(HAND_GROUPS)
                .user_data(role.encode());
            colliders.push(physics.colliders.insert_with_parent(
                collider,
                body,
                &mut physics.bodies,
            ));
        }
        let mut hand_body = Self {
            model: model.clone(),
            base,
            links,
            joints,
            finger_of_joint,
            colliders,
            hull_graphs,
        };
        hand_body.configure_multibody(physics, q)?;
        Ok(hand_body)
    }

    /// Sets the joint dynamics, couplings and start configuration of the
    /// multibody, and disables contacts between the hand's own links.
    fn configure_multibody(&mut self, physics: &mut PhysicsWorld, q: &[f64]) -> Result<()> {
        let model = &self.model;
        let mut theta = vec![0.0; model.nj()];
        model
            .joint_positions_into(q, &mut theta)
            .map_err(|e| kinematics(model, e))?;
        // The multibody, link id and dof of each joint.
        let mut place = Vec::with_capacity(model.nj());
        for handle in &self.joints {
            let (mb, link) = physics
                .multibody_joints
                .get_mut(*handle)
                .ok_or_else(|| invalid_hand(model, "multibody", "was not created".into()))?;
            if link == 1 {
                // A multibody's first link: settle its fixed root (its dofs
                // leave the assembly) once, before reading assembly ids.
                mb.set_self_contacts_enabled(false);
                mb.forward_kinematics(&physics.bodies, true);
            }
            let link = mb.link(link).expect("a link of its multibody");
            let (body, link_id, dof) =
                (link.rigid_body_handle(), link.link_id(), link.assembly_id());
            let index = physics
                .multibody_joints
                .rigid_body_link(body)
                .expect("a multibody link")
                .multibody;
            place.push((index, link_id, dof));
        }
        let mut indices: Vec<_> = place.iter().map(|p| p.0).collect();
        indices.dedup();
        for index in indices {
            let multibody = physics
                .multibody_joints
                .get_multibody_mut(index)
                .expect("a multibody of this hand");
            let mut displacement = vec![0.0; multibody.ndofs()];
            for (j, joint) in model.joints().iter().enumerate() {
                let (mb, link, dof) = place[j];
                if mb != index {
                    continue;
                }
                multibody.damping_mut()[dof] = joint.dynamics.damping;
                multibody.armature_mut()[dof] = joint.dynamics.armature;
                multibody.frictions_mut()[dof] = joint.dynamics.friction;
                displacement[dof] = theta[j];
                let coupling = joint.coupling;
                let leader = model.coordinates()[coupling.coordinate].joint;
                if leader != j {
                    multibody.add_dof_coupling(MultibodyDofCoupling {
                        link1: place[leader].1,
                        dof1: 0,
                        axis1: spatial_axis(model.joints()[leader].kind),
                        link2: link,
                        dof2: 0,
                        axis2: spatial_axis(joint.kind),
                        coeff: coupling.ratio,
                        offset: coupling.offset,
                    });
                }
            }
            multibody.apply_displacements(&displacement);
            multibody.forward_kinematics(&physics.bodies, true);
            multibody.update_rigid_bodies(&mut physics.bodies, true);
        }
        Ok(())
    }

    /// The hand's model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The colliders of the palm and links.
    pub(crate) fn colliders(&self) -> &[ColliderHandle] {
        &self.colliders
    }

    /// The vertex graph of the hand's collider `collider` when it is a
    /// convex hull.
    pub(crate) fn hull_graph(&self, collider: ColliderHandle) -> Option<&HullGraph> {
        let i = self.colliders.iter().position(|&c| c == collider)?;
        self.hull_graphs[i].as_ref()
    }

    /// The finger of model joint `joint`, if any.
    pub fn finger_of_joint(&self, joint: usize) -> Option<usize> {
        self.finger_of_joint.get(joint).copied().flatten()
    }

    /// Writes the coordinates q and velocities q̇ (length nq each) of the
    /// hand in `world`.
    pub(crate) fn read_state(&self, physics: &PhysicsWorld, q: &mut [f64], qd: &mut [f64]) {
        for (i, coordinate) in self.model.coordinates().iter().enumerate() {
            let kind = self.model.joints()[coordinate.joint].kind;
            let (mb, link) = physics
                .multibody_joints
                .get(self.joints[coordinate.joint])
                .expect("a joint of this hand");
            let link = mb.link(link).expect("a link of its multibody");
            q[i] = link.joint().coords()[spatial_axis(kind)];
            qd[i] = mb.joint_velocity(link)[0];
        }
    }

    /// Sets the user forces of the hand's links to the coordinate torques
    /// `tau` (length nq, finite): τᵢ about (along) the leader joint's axis
    /// on its body, the opposite on the parent body.
    pub(crate) fn apply_torques(&self, physics: &mut PhysicsWorld, tau: &[f64]) {
        for &body in &self.links {
            let rb = &mut physics.bodies[body];
            rb.reset_forces(false);
            rb.reset_torques(false);
        }
        for (coordinate, &torque) in self.model.coordinates().iter().zip(tau) {
            let joint = &self.model.joints()[coordinate.joint];
            let body = self.links[coordinate.joint];
            let pose = pose_from_parry(physics.bodies[body].position());
            let axis = pose.rotation * joint.axis.into_inner();
            let load = vector_to_parry(&(axis * torque));
            let parent = joint.parent.map(|p| self.links[p]);
            match joint.kind {
                JointKind::Revolute => {
                    physics.bodies[body].add_torque(load, false);
                    if let Some(parent) = parent {
                        physics.bodies[parent].add_torque(-load, false);
                    }
                }
                JointKind::Prismatic => {
                    let point = vector_to_parry(&pose.translation.vector);
                    physics.bodies[body].add_force_at_point(load, point, false);
                    if let Some(parent) = parent {
                        physics.bodies[parent].add_force_at_point(-load, point, false);
                    }
                }
            }
        }
    }

    /// The world pose of model joint `joint`'s body.
    pub(crate) fn link_pose(&self, physics: &PhysicsWorld, joint: usize) -> Isometry3<f64> {
        pose_from_parry(physics.bodies[self.links[joint]].position())
    }

    /// The world pose of the palm.
    pub(crate) fn base_pose(&self, physics: &PhysicsWorld) -> Isometry3<f64> {
        pose_from_parry(physics.bodies[self.base].position())
    }

    /// Largest link speed (m/s at the centre of mass) and the joint whose
    /// body it is, for the blow-up check.
    pub(crate) fn fastest_link(&self, physics: &PhysicsWorld) -> (f64, usize) {
        let bodies = &physics.bodies;
        self.links
            .iter()
            .enumerate()
            .map(|(j, &b)| {
                let rb = &bodies[b];
                let speed = vector_from_parry(rb.linvel())
                    .norm()
                    .max(vector_from_parry(rb.angvel()).norm() * 0.1);
                (
                    if speed.is_finite() {
                        speed
                    } else {
                        f64::INFINITY
                    },
                    j,
                )
            })
            .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a })
    }
}

/// The branch anchor of each joint: the top ancestor of its branch off
/// the palm, with branches joined when a mimic coupling spans two of them
/// (rapier couples dofs within one multibody only). Each anchor becomes
/// one multibody on its own fixed copy of the palm: the palm is fixed, so
/// the branches' dynamics are independent and rapier factorises small
/// mass matrices instead of one of size nj.
fn branch_anchors(model: &Model) -> Vec<usize> {
    let joints = model.joints();
    let mut anchor: Vec<usize> = (0..joints.len()).collect();
    for (j, joint) in joints.iter().enumerate() {
        if let Some(p) = joint.parent {
            anchor[j] = anchor[p];
        }
    }
    let find = |anchor: &[usize], mut j: usize| {
        while anchor[j] != j {
            j = anchor[j];
        }
        j
    };
    for (j, joint) in joints.iter().enumerate() {
        let leader = model.coordinates()[joint.coupling.coordinate].joint;
        let (a, b) = (find(&anchor, j), find(&anchor, leader));
        if a != b {
            anchor[a.max(b)] = a.min(b);
        }
    }
    (0..joints.len()).map(|j| find(&anchor, j)).collect()
}

/// The support of `geometry` along the unit `direction` of its body
/// frame: max over the shape's points p of p · direction.
pub(crate) fn support_along(
    model: &Model,
    geometry: &hand_kinematics::Geometry,
    direction: &Vector3<f64>,
) -> Result<f64> {
    let (shape, correction) = shape_of(model, &geometry.name, &geometry.shape)?;
    let pose = isometry(&geometry.placement) * correction;
    let local = pose.rotation.inverse() * direction;
    let support = shape
        .as_support_map()
        .map(|s| vector_from_parry(s.local_support_point(vector_to_parry(&local))))
        .unwrap_or_else(Vector3::zeros);
    Ok((pose * nalgebra::Point3::from(support))
        .coords
        .dot(direction))
}

/// The model's pose type as an isometry.
pub(crate) fn isometry(pose: &hand_kinematics::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        pose.translation,
        UnitQuaternion::from_rotation_matrix(&pose.rotation),
    )
}

/// The rotation that maps the x axis onto `axis`.
fn x_to(axis: &nalgebra::Unit<Vector3<f64>>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        // axis = −x: a half turn about z.
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}

/// rapier's spatial axis of a joint's coordinate.
fn spatial_axis(kind: JointKind) -> usize {
    match kind {
        JointKind::Revolute => ANGULAR_X,
        JointKind::Prismatic => LINEAR_X,
    }
}

/// A model collision shape as a parry shape (a convex hull reduced to
/// within [`HULL_TOLERANCE`], see [`crate::hull_reduction`]) and the pose of parry's shape
/// frame in the model's (a quarter turn about x for a cylinder: parry's
/// cylinders lie along y, the model's along z).
pub(crate) fn shape_of(
    model: &Model,
    name: &str,
    shape: &Shape,
) -> Result<(SharedShape, UnitQuaternion<f64>)> {
    let identity = UnitQuaternion::identity();
    let positive = |what: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(invalid_hand(
                model,
                name,
                format!("{what} {v} is not a finite length > 0"),
            ))
        }
    };
    Ok(match shape {
        Shape::Sphere { radius } => (SharedShape::ball(positive("radius", *radius)?), identity),
        Shape::Capsule {
            half_length,
            radius,
        } => (
            SharedShape::capsule_z(half_length.max(0.0), positive("radius", *radius)?),
            identity,
        ),
        Shape::Cuboid { half_extents } => (
            SharedShape::cuboid(
                positive("half extent x", half_extents.x)?,
                positive("half extent y", half_extents.y)?,
                positive("half extent z", half_extents.z)?,
            ),
            identity,
        ),
        Shape::Cylinder {
            half_length,
            radius,
        } => (
            SharedShape::cylinder(
                positive("half length", *half_length)?,
                positive("radius", *radius)?,
            ),
            cylinder_z_to_parry(),
        ),
        Shape::ConvexHull { vertices } => {
            let points: Vec<_> = vertices
                .iter()
                .map(|p: &Point3<f64>| vector_to_parry(&p.coords))
                .collect();
            let (hull, _) = reduced_hull(&points, HULL_TOLERANCE).ok_or_else(|| {
                invalid_hand(
                    model,
                    name,
                    format!("the hull of its {} vertices is degenerate", vertices.len()),
                )
            })?;
            (SharedShape::new(hull), identity)
        }
    })
}
