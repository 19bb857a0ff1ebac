//! [`Scene`]: everything the page shows, serialised into it as JSON.

use hand_check::check_finite;
use hand_check::invalid;
use hand_kinematics::urdf::visual::{Visual, VisualShape};
use hand_kinematics::Model;
use serde::Serialize;

use crate::contacts::SampleContacts;
use crate::error::{Result, ViewError};
use crate::kinematic_tree::{body_of, pose_rows, KinematicTree};
use crate::motion::Motion;
use crate::recorded_object::RecordedObject;
use crate::shapes::ViewShape;
use hand_kinematics::{PairRecord, SceneObject};

/// One collision geometry on its body.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct ViewGeometry {
    /// Geometry name.
    pub name: String,
    /// Body carrying it (0: the base).
    pub body: usize,
    /// Shape frame in the body frame.
    pub placement: [f64; 12],
    /// The shape.
    pub shape: ViewShape,
}

/// One finger and its tip frame.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct ViewFinger {
    /// Finger name (the fingertip's label).
    pub name: String,
    /// Index of its tip frame in [`KinematicTree::frames`].
    pub tip_frame: usize,
}

/// One convex part of an object, in the object frame.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct ViewPart {
    /// Part frame in the object frame.
    pub placement: [f64; 12],
    /// The shape.
    pub shape: ViewShape,
}

/// One object with its pose and contact state per motion sample.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct ViewObject {
    /// Object name.
    pub name: String,
    /// Its parts.
    pub parts: Vec<ViewPart>,
    /// World pose of the object frame (at the first sample of a moving one).
    pub pose: [f64; 12],
    /// World pose per sample of the motion (empty: fixed at `pose`).
    pub poses: Vec<[f64; 12]>,
    /// Contact per sample of the motion (empty without one).
    pub contacts: Vec<SampleContacts>,
}

/// A pair of a collision report: its witness points and distance.
#[derive(Debug, Clone, Serialize)]
pub struct WitnessPair {
    /// The two colliders, as the report names them.
    pub label: String,
    /// Signed distance (mm).
    pub distance_mm: f64,
    /// Witness point on the first collider (world, m).
    pub first: [f64; 3],
    /// Witness point on the second collider (world, m).
    pub second: [f64; 3],
    /// Closer than the tolerance.
    pub colliding: bool,
}

impl From<&PairRecord> for WitnessPair {
    /// The pair of a collision summary, its witness points in metres.
    fn from(p: &PairRecord) -> Self {
        let metres = |p: &[f64; 3]| p.map(|v| 1e-3 * v);
        Self {
            label: p.label(),
            distance_mm: p.distance_mm,
            first: metres(&p.witness_first_mm),
            second: metres(&p.witness_second_mm),
            colliding: p.colliding,
        }
    }
}

/// The page's data: the model's tree, collision geometry and visuals, the posture the sliders
/// start at, and optionally a run, objects and a collision report.
#[derive(Debug, Clone, Serialize)]
pub struct Scene {
    model: String,
    tree: KinematicTree,
    geometries: Vec<ViewGeometry>,
    visuals: Vec<ViewGeometry>,
    fingers: Vec<ViewFinger>,
    posture: Vec<f64>,
    motion: Option<Motion>,
    objects: Vec<ViewObject>,
    witness_pairs: Vec<WitnessPair>,
    gravity: Option<[f64; 3]>,
}

impl Scene {
    /// The view of `model` at its neutral posture, with no run.
    pub fn new(model: &Model) -> Result<Self> {
        let geometries = model
            .geometries()
            .iter()
            .map(|g| {
                Ok(ViewGeometry {
                    name: g.name.clone(),
                    body: body_of(g.parent),
                    placement: pose_rows(&g.placement),
                    shape: ViewShape::new(&g.name, &g.shape)?,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let fingers = model
            .fingers()
            .iter()
            .map(|f| ViewFinger {
                name: f.name.clone(),
                tip_frame: f.tip_frame,
            })
            .collect();
        Ok(Self {
            model: model.name.clone(),
            tree: KinematicTree::new(model),
            geometries,
            visuals: Vec::new(),
            fingers,
            posture: model.neutral().as_slice().to_vec(),
            motion: None,
            objects: Vec::new(),
            witness_pairs: Vec::new(),
            gravity: None,
        })
    }

    /// Draws `visuals` (of `model`'s URDF) instead of the collision
    /// geometry, which the page then shows on demand; each sits on the body
    /// of the model's frame named after its link (an `Err` naming a link the
    /// model has no frame for).
    pub fn set_visuals(&mut self, model: &Model, visuals: &[Visual]) -> Result<()> {
        self.visuals = visuals
            .iter()
            .enumerate()
            .map(|(k, v)| {
                let frame = &model.frames()[model.frame_index(&v.link)?];
                let name = format!("{}/visual{k}", v.link);
                let shape = match &v.shape {
                    VisualShape::Primitive(shape) => ViewShape::new(&name, shape)?,
                    VisualShape::Mesh(mesh) => ViewShape::from_mesh(mesh),
                };
                Ok(ViewGeometry {
                    name,
                    body: body_of(frame.parent),
                    placement: pose_rows(&(frame.placement * v.origin)),
                    shape,
                })
            })
            .collect::<Result<_>>()?;
        Ok(())
    }

    /// Starts the sliders at posture `q` (checked against `model`).
    pub fn set_posture(&mut self, model: &Model, q: &[f64]) -> Result<()> {
        model.check_configuration("posture", q)?;
        self.posture = q.to_vec();
        Ok(())
    }

    /// Plays `motion`; the sliders start at its first posture.
    pub fn set_motion(&mut self, motion: Motion) {
        self.posture = motion.q[0].clone();
        self.motion = Some(motion);
    }

    /// Adds `objects`, coloured by their contact with `model`'s geometry
    /// (closer than `tolerance`, m) at every sample of the motion (set the
    /// motion first), or at the starting posture without one.
    pub fn add_objects(
        &mut self,
        model: &Model,
        objects: &[SceneObject],
        tolerance: f64,
    ) -> Result<()> {
        let postures = match &self.motion {
            Some(m) => m.q.clone(),
            None => vec![self.posture.clone()],
        };
        let states = crate::contacts::sample_contacts(model, objects, &postures, tolerance)?;
        for (o, contacts) in objects.iter().zip(states) {
            self.objects.push(ViewObject {
                name: o.name.clone(),
                parts: vec![ViewPart {
                    placement: pose_rows(&hand_kinematics::Pose::identity()),
                    shape: ViewShape::new(&o.name, &o.shape)?,
                }],
                pose: pose_rows(&o.pose),
                poses: Vec::new(),
                contacts,
            });
        }
        Ok(())
    }

    /// Adds an object of the motion's run (set the motion first) that moves
    /// and is coloured by its recorded contacts, at the motion's samples;
    /// errors name the object (no motion, lengths other than the run's,
    /// non-finite values, degenerate parts).
    pub fn add_recorded_object(&mut self, object: &RecordedObject) -> Result<()> {
        let motion = self.motion.as_ref().ok_or_else(|| {
            ViewError::from(invalid(
                format!("object `{}`", object.name),
                "a recorded object needs the run it was recorded in",
            ))
        })?;
        object.check(motion.run_length)?;
        let parts = object
            .parts
            .iter()
            .enumerate()
            .map(|(k, (shape, pose))| {
                Ok(ViewPart {
                    placement: pose_rows(pose),
                    shape: ViewShape::new(&format!("{} part {k}", object.name), shape)?,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let poses: Vec<[f64; 12]> = motion
            .run_samples
            .iter()
            .map(|&k| pose_rows(&object.poses[k]))
            .collect();
        self.objects.push(ViewObject {
            name: object.name.clone(),
            parts,
            pose: poses[0],
            poses,
            contacts: motion
                .run_samples
                .iter()
                .map(|&k| object.contacts[k].clone())
                .collect(),
        });
        Ok(())
    }

    /// Draws the direction of `gravity` (m/s², world axes) beside the hand;
    /// an `Err` if it is not finite.
    pub fn set_gravity(&mut self, gravity: [f64; 3]) -> Result<()> {
        check_finite("gravity", &gravity)?;
        self.gravity = Some(gravity);
        Ok(())
    }

    /// Shows the witness points of collision-report pairs at the starting
    /// posture; a non-finite point is an `Err` naming the pair.
    pub fn add_witness_pairs(&mut self, pairs: Vec<WitnessPair>) -> Result<()> {
        for p in &pairs {
            if !p.first.iter().chain(&p.second).all(|v| v.is_finite()) {
                return Err(ViewError::from(invalid(
                    format!("witness points of `{}`", p.label),
                    "not finite",
                )));
            }
        }
        self.witness_pairs.extend(pairs);
        Ok(())
    }

    /// The model's name.
    pub fn model_name(&self) -> &str {
        &self.model
    }

    /// The scene as JSON that can sit inside a `<script>` element (`</` is
    /// written `<\/`).
    pub fn to_embedded_json(&self) -> Result<String> {
        let json = serde_json::to_string(self).map_err(|e| ViewError::Unusable {
            what: "scene JSON".into(),
            reason: e.to_string(),
        })?;
        Ok(json.replace("</", "<\\/"))
    }
}
