//! The planner's geometry: the hand's collision shapes (the parry shapes of
//! the simulation's colliders, [`crate::hand_body`]) and the object's
//! convex parts, placed in the palm frame, and their distances and
//! contacts at a posture.
//!
//! Distances are parry's: d = min ‖p_link − p_object‖ over the two shapes,
//! 0 when they touch or overlap; a contact query also gives the
//! penetration depth (d < 0) and the witness points and normals. A pair
//! whose bounding spheres lie more than [`FAR`] apart gets their gap
//! ‖c_link − c_part‖ − r_link − r_part instead, a lower bound on d: the
//! planner only compares distances with the touch distance (< [`FAR`]) and
//! steps by them conservatively.

use hand_kinematics::{Data, Model};
use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::math::Pose as ParryPose;
use parry3d_f64::query;
use parry3d_f64::shape::SharedShape;

use crate::error::Result;
use crate::hand_body::{isometry, shape_of};
use crate::object::SimObject;
use crate::parry_conversion::{pose_from_parry, pose_to_parry, vector_from_parry, vector_to_parry};
use crate::plan::SupportPlane;

/// Gap (m) between bounding spheres beyond which a pair's distance is the
/// gap itself, not parry's query.
pub(crate) const FAR: f64 = 0.005;

/// One collision shape of the hand.
#[derive(Debug, Clone)]
pub(crate) struct LinkShape {
    /// The joint whose body carries it, `None` for the palm.
    pub parent: Option<usize>,
    /// The parry shape frame in the body frame.
    local: Isometry3<f64>,
    shape: SharedShape,
    /// Centre (body frame) and radius of a sphere that bounds the shape.
    pub bound_centre: Vector3<f64>,
    pub bound_radius: f64,
}

/// A contact between one hand shape and one object part, in the palm
/// frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ShapeContact {
    /// Signed distance (m): < 0 when they overlap.
    pub distance: f64,
    /// The witness point on the object's surface (palm frame).
    pub point: Vector3<f64>,
    /// The object's inward unit normal there (palm frame): from the link
    /// into the object.
    pub normal: Vector3<f64>,
}

/// The hand's shapes, the object's parts and their poses in the palm
/// frame for the candidate being closed.
#[derive(Debug, Clone)]
pub(crate) struct PlanScene {
    pub links: Vec<LinkShape>,
    /// The object's parts: parry pose in the object frame and shape.
    parts: Vec<(Isometry3<f64>, SharedShape)>,
    /// Each part's bounding sphere: centre (object frame) and radius.
    part_bounds: Vec<(Vector3<f64>, f64)>,
    /// Each part's bounding-sphere centre in the palm frame.
    part_centres: Vec<Vector3<f64>>,
    /// Each link shape's bounding-sphere centre in the palm frame.
    link_centres: Vec<Vector3<f64>>,
    /// Each part's parry pose in the palm frame.
    placed: Vec<ParryPose>,
    /// Each link shape's parry pose in the palm frame.
    link_poses: Vec<ParryPose>,
    /// The table under the object (object frame), if any.
    support: Option<SupportPlane>,
    /// The table's unit normal and the height its clearance reaches along
    /// it, in the palm frame.
    table: Option<(Vector3<f64>, f64)>,
}

impl PlanScene {
    /// The shapes of `model` and `object` (the object at the palm origin
    /// until [`PlanScene::place_object`]).
    pub fn new(model: &Model, object: &SimObject) -> Result<Self> {
        let mut links = Vec::with_capacity(model.geometries().len());
        for geometry in model.geometries() {
            let (shape, correction) = shape_of(model, &geometry.name, &geometry.shape)?;
            let local = isometry(&geometry.placement) * correction;
            let sphere = shape.compute_local_bounding_sphere();
            links.push(LinkShape {
                parent: geometry.parent,
                local,
                bound_centre: (local * Point3::from(vector_from_parry(sphere.center()))).coords,
                bound_radius: sphere.radius(),
                shape,
            });
        }
        let parts: Vec<(Isometry3<f64>, SharedShape)> = object
            .parry_parts()
            .into_iter()
            .map(|(pose, shape)| (pose_from_parry(&pose), shape))
            .collect();
        let placed = parts.iter().map(|(pose, _)| pose_to_parry(pose)).collect();
        let part_bounds: Vec<(Vector3<f64>, f64)> = parts
            .iter()
            .map(|(pose, shape)| {
                let sphere = shape.compute_local_bounding_sphere();
                (
                    (pose * Point3::from(vector_from_parry(sphere.center()))).coords,
                    sphere.radius(),
                )
            })
            .collect();
        Ok(Self {
            link_poses: vec![ParryPose::IDENTITY; links.len()],
            link_centres: vec![Vector3::zeros(); links.len()],
            part_centres: part_bounds.iter().map(|(c, _)| *c).collect(),
            links,
            parts,
            part_bounds,
            placed,
            support: None,
            table: None,
        })
    }

    /// Adds the table `support` under the object (none removes it): from
    /// then on [`PlanScene::distance`] is also a shape's height above the
    /// table's clearance.
    pub fn set_support(&mut self, support: Option<SupportPlane>) {
        self.support = support;
        self.table = None;
    }

    /// Places the object with its frame at `object_in_palm` (palm frame).
    pub fn place_object(&mut self, object_in_palm: &Isometry3<f64>) {
        for (placed, (pose, _)) in self.placed.iter_mut().zip(&self.parts) {
            *placed = pose_to_parry(&(object_in_palm * pose));
        }
        for (centre, (local, _)) in self.part_centres.iter_mut().zip(&self.part_bounds) {
            *centre = (object_in_palm * Point3::from(*local)).coords;
        }
        // A plane {up · x = h} of the object frame is
        // {R up · x = h + R up · t} in the palm frame.
        self.table = self.support.map(|plane| {
            let up = object_in_palm.rotation * plane.up;
            let offset =
                plane.height + plane.clearance + up.dot(&object_in_palm.translation.vector);
            (up, offset)
        });
    }

    /// Sets the palm-frame pose of link shape `link` from the body poses
    /// in `data` (after forward kinematics).
    pub fn update_link(&mut self, data: &Data, link: usize) {
        let shape = &self.links[link];
        let body = isometry(&data.body_pose(shape.parent));
        self.link_poses[link] = pose_to_parry(&(body * shape.local));
        self.link_centres[link] = (body * Point3::from(shape.bound_centre)).coords;
    }

    /// Sets the palm-frame poses of every link shape.
    pub fn update_all(&mut self, data: &Data) {
        for link in 0..self.links.len() {
            self.update_link(data, link);
        }
    }

    /// The distance d ≥ 0 of link shape `link` to the object (0 when they
    /// touch or overlap), at the pose of the last update; beyond [`FAR`]
    /// a lower bound (see the module). With a table, the smaller of that
    /// and the shape's height above the table's clearance (≥ 0).
    pub fn distance(&self, link: usize) -> f64 {
        let shape = &self.links[link];
        let (pose, centre) = (&self.link_poses[link], &self.link_centres[link]);
        let mut nearest = self.table.map_or(f64::INFINITY, |(up, offset)| {
            (self.shape_lowest(link, &up) - offset).max(0.0)
        });
        for part in 0..self.parts.len() {
            let gap = (centre - self.part_centres[part]).norm()
                - shape.bound_radius
                - self.part_bounds[part].1;
            let d = if gap > FAR {
                gap
            } else {
                query::distance(
                    pose,
                    shape.shape.as_ref(),
                    &self.placed[part],
                    self.parts[part].1.as_ref(),
                )
                .map_or(0.0, |d| d.distance)
            };
            nearest = nearest.min(d);
        }
        nearest
    }

    /// The contact of link shape `link` with object part `part` when their
    /// signed distance is at most `within` (m), at the pose of the last
    /// update.
    pub fn contact(&self, link: usize, part: usize, within: f64) -> Option<ShapeContact> {
        let gap = (self.link_centres[link] - self.part_centres[part]).norm()
            - self.links[link].bound_radius
            - self.part_bounds[part].1;
        if gap > within {
            return None;
        }
        let contact = query::contact(
            &self.link_poses[link],
            self.links[link].shape.as_ref(),
            &self.placed[part],
            self.parts[part].1.as_ref(),
            within,
        )
        .ok()
        .flatten()?;
        Some(ShapeContact {
            distance: contact.dist,
            point: vector_from_parry(contact.point2),
            normal: -vector_from_parry(contact.normal2),
        })
    }

    /// The lowest point of the hand's shapes along the unit `up` (palm
    /// frame) at the pose of the last update: min over their points x of
    /// x · up (a shape without a support map by the corners of its
    /// bounding box, which lie no higher).
    pub fn hand_lowest(&self, up: &Vector3<f64>) -> f64 {
        (0..self.links.len())
            .map(|link| self.shape_lowest(link, up))
            .fold(f64::INFINITY, f64::min)
    }

    /// The lowest point of link shape `link` along the unit `up` (palm
    /// frame), as [`PlanScene::hand_lowest`].
    fn shape_lowest(&self, link: usize, up: &Vector3<f64>) -> f64 {
        let (shape, pose) = (&self.links[link].shape, &self.link_poses[link]);
        match shape.as_support_map() {
            Some(support) => {
                let pose = pose_from_parry(pose);
                let local = pose.rotation.inverse() * -up;
                let point = vector_from_parry(support.local_support_point(vector_to_parry(&local)));
                (pose * Point3::from(point)).coords.dot(up)
            }
            None => {
                let aabb = shape.compute_aabb(pose);
                let (lo, hi) = (vector_from_parry(aabb.mins), vector_from_parry(aabb.maxs));
                let corner = Vector3::new(
                    if up.x >= 0.0 { lo.x } else { hi.x },
                    if up.y >= 0.0 { lo.y } else { hi.y },
                    if up.z >= 0.0 { lo.z } else { hi.z },
                );
                corner.dot(up)
            }
        }
    }

    /// Number of object parts.
    pub fn part_count(&self) -> usize {
        self.parts.len()
    }

    /// The object's support along the unit `direction` of its own frame,
    /// measured from `origin` (object frame): max over its points x of
    /// (x − origin) · direction.
    pub fn object_support(&self, direction: &Vector3<f64>, origin: &Vector3<f64>) -> f64 {
        self.parts
            .iter()
            .filter_map(|(pose, shape)| {
                let local = pose.rotation.inverse() * direction;
                let support = shape
                    .as_support_map()?
                    .local_support_point(vector_to_parry(&local));
                Some((pose * Point3::from(vector_from_parry(support))).coords)
            })
            .map(|p| (p - origin).dot(direction))
            .fold(f64::NEG_INFINITY, f64::max)
    }
}
