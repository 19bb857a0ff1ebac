//! [`CollisionModel`]: the parry shapes of a model's geometry, the pairs to
//! check, the objects in the scene and the preallocated query buffers.

use hand_check::InputError;
use nalgebra::Point3;

use super::collision_geometry::CollisionGeometry;
use super::collision_object::CollisionObject;
use super::convex_shape::PreparedShape;
use super::default_pairs::default_pairs;
use super::motion_bound::MotionBounds;
use super::report::{ColliderId, CollisionReport, PairDistance};
use crate::data::Data;
use crate::error::{KinematicsError, Result};
use crate::model::Model;

/// Names of one collider: its own, its body's and its finger's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ColliderLabel<'a> {
    /// Geometry or object name.
    pub name: &'a str,
    /// Body carrying it (the base name for palm geometry, `"world"` for objects).
    pub body: &'a str,
    /// Finger(s) the body belongs to (`a/b` when several fingers share it);
    /// `None` for the palm, bodies on no finger, and objects.
    pub finger: Option<&'a str>,
}

/// Collision checker for one [`Model`]: one parry shape per
/// `model.geometries()` entry, the list of geometry pairs to check, the
/// objects in the scene, and the buffers of the queries.
///
/// Costs: [`CollisionModel::new`] converts every shape once (O(n log n) for a
/// convex hull of n vertices) and builds the default pairs (O(G²) for G
/// geometries). A query ([`CollisionModel::self_collision`]) costs G pose
/// products plus one GJK per checked pair (P self pairs + G per object), and
/// allocates nothing.
///
/// ```
/// use hand_kinematics::{CollisionModel, CollisionOptions};
/// use hand_kinematics::{builtin, forward_kinematics, Data};
/// let model = builtin::seed_hand().unwrap();
/// let mut data = Data::new(&model);
/// forward_kinematics(&model, &mut data, model.neutral().as_slice()).unwrap();
/// let mut collision = CollisionModel::new(&model).unwrap();
/// let report = collision.self_collision(&model, &data, &CollisionOptions::default()).unwrap();
/// println!("closest pair at {:.2} mm", report.min_distance() * 1e3);
/// ```
///
/// papers/001 flags a collision when the minimum distance between two parts,
/// d = min_{p_A ∈ A, p_B ∈ B} ‖p_A − p_B‖, falls below a tolerance ε = 0.5 mm.
/// A [`CollisionModel`] built once from a [`crate::Model`] turns each
/// geometry into a parry shape and picks the pairs to check
/// ([`default_pairs`]); after [`crate::forward_kinematics()`],
/// [`CollisionModel::self_collision`] gives every pair's signed distance,
/// witness points and colliding flag without allocating.
/// [`CollisionModel::add_object`] adds static obstacles, and
/// [`CollisionModel::check_trajectory`] checks a whole joint-space path by
/// conservative advancement, so that a fast motion cannot tunnel through a
/// thin obstacle.
///
/// All nalgebra ↔ parry (glam) conversions live in `parry_conversion.rs`.
#[derive(Debug, Clone)]
pub struct CollisionModel {
    pub(crate) model_name: String,
    pub(crate) nj: usize,
    pub(crate) nq: usize,
    pub(crate) geometries: Vec<CollisionGeometry>,
    pub(crate) pairs: Vec<(usize, usize)>,
    pub(crate) objects: Vec<CollisionObject>,
    pub(crate) motion: MotionBounds,
    pub(crate) report: CollisionReport,
}

impl CollisionModel {
    /// Converts every geometry of `model` to a parry shape (convex hulls are
    /// computed here, once) and selects the default pairs (see
    /// [`super::default_pairs`]). A degenerate shape or hull is an `Err`
    /// naming the geometry.
    pub fn new(model: &Model) -> Result<Self> {
        let mut geometries = Vec::with_capacity(model.geometries().len());
        for g in model.geometries() {
            let shape = PreparedShape::new(&g.name, &g.shape)?;
            let (body, finger) = body_and_finger(model, g.parent);
            geometries.push(CollisionGeometry {
                name: g.name.clone(),
                parent: g.parent,
                body,
                finger,
                placement: g.placement * shape.correction,
                bounding_center: (g.placement * Point3::from(shape.bounding_center)).coords,
                shape,
            });
        }
        let motion = MotionBounds::new(model, &geometries);
        let mut collision = Self {
            model_name: model.name.clone(),
            nj: model.nj(),
            nq: model.nq(),
            geometries,
            pairs: default_pairs(model),
            objects: Vec::new(),
            motion,
            report: CollisionReport::default(),
        };
        let mut report = std::mem::take(&mut collision.report);
        collision.prepare_report(&mut report);
        collision.report = report;
        Ok(collision)
    }

    /// Number of geometries (= `model.geometries().len()`).
    pub fn geometry_count(&self) -> usize {
        self.geometries.len()
    }

    /// Index of the geometry called `name`.
    pub fn geometry_index(&self, name: &str) -> Result<usize> {
        self.geometries
            .iter()
            .position(|g| g.name == name)
            .ok_or_else(|| {
                KinematicsError::Input(InputError::InvalidParameter {
                    what: format!("geometry `{name}`"),
                    reason: format!("model `{}` has no geometry of that name", self.model_name),
                })
            })
    }

    /// Names of a collider (geometry or object). O(1).
    pub fn label(&self, id: ColliderId) -> Result<ColliderLabel<'_>> {
        match id {
            ColliderId::Geometry(g) => {
                let geometry = self.geometries.get(g).ok_or_else(|| {
                    KinematicsError::Input(InputError::InvalidParameter {
                        what: format!("geometry index {g}"),
                        reason: format!("the model has {} geometries", self.geometries.len()),
                    })
                })?;
                Ok(ColliderLabel {
                    name: &geometry.name,
                    body: &geometry.body,
                    finger: geometry.finger.as_deref(),
                })
            }
            ColliderId::Object(o) => {
                let object = self.objects.get(o).ok_or_else(|| {
                    KinematicsError::Input(InputError::InvalidParameter {
                        what: format!("object index {o}"),
                        reason: format!("there are {} objects", self.objects.len()),
                    })
                })?;
                Ok(ColliderLabel {
                    name: &object.name,
                    body: "world",
                    finger: None,
                })
            }
        }
    }

    /// A one-line description of a pair result, e.g.
    /// `index_j2_link (finger index) – middle_j2_link (finger middle): d = -1.234 mm, colliding`.
    /// Allocates; meant for messages, not for loops.
    pub fn describe(&self, pair: &PairDistance) -> String {
        let side = |id| match self.label(id) {
            Ok(l) => match l.finger {
                Some(f) => format!("{} (finger {f}, body {})", l.name, l.body),
                None => format!("{} (body {})", l.name, l.body),
            },
            Err(_) => format!("{id:?}"),
        };
        format!(
            "{} – {}: d = {:.3} mm{}",
            side(pair.first),
            side(pair.second),
            pair.separation.distance * 1e3,
            if pair.colliding { ", colliding" } else { "" }
        )
    }

    /// The internal report, as left by the last query.
    pub fn last_report(&self) -> &CollisionReport {
        &self.report
    }

    /// Checks that `model` and `data` are the ones this checker was built for.
    pub(crate) fn check_model(&self, model: &Model, data: &Data) -> Result<()> {
        if model.geometries().len() != self.geometries.len()
            || model.nj() != self.nj
            || model.nq() != self.nq
        {
            return Err(KinematicsError::Input(InputError::InvalidParameter {
                what: format!("model `{}`", model.name),
                reason: format!(
                    "does not match the collision model built for `{}` ({} joints, {} geometries)",
                    self.model_name,
                    self.nj,
                    self.geometries.len()
                ),
            }));
        }
        if data.body_poses.len() != self.nj {
            return Err(KinematicsError::Input(InputError::LengthMismatch {
                what: "data.body_poses".into(),
                expected: self.nj,
                got: data.body_poses.len(),
                unit: None,
            }));
        }
        Ok(())
    }
}

/// Body name and finger name(s) of the body carried by joint `parent`.
fn body_and_finger(model: &Model, parent: Option<usize>) -> (String, Option<String>) {
    match parent {
        None => (model.base_name().to_string(), None),
        Some(j) => {
            let fingers: Vec<&str> = model
                .fingers()
                .iter()
                .filter(|f| f.joints.contains(&j))
                .map(|f| f.name.as_str())
                .collect();
            let finger = if fingers.is_empty() {
                None
            } else {
                Some(fingers.join("/"))
            };
            (model.joints()[j].body_name.clone(), finger)
        }
    }
}
