//! `dexhand view MODEL --grasp grasp.json`: the outcome that `dexhand grasp
//! --out` writes, as the page's motion and a recorded object. The hand is
//! drawn at the palm's world pose, the object at its recorded poses,
//! coloured by the recorded contact status (the fingers whose links press
//! on it), with the contact points and the force of each link on it.

use std::path::Path;

use hand_kinematics::{Model, Pose, Shape};
use hand_sim::grasp::{GraspOutcome, PartRecord};
use hand_sim::{ContactStatus, Primitive};
use hand_view::{Motion, MotionOptions, RecordedObject, SampleContacts, Scene};
use nalgebra::{Point3, Quaternion, Translation3, UnitQuaternion, Vector3};

use crate::commands::read_text;
use crate::error::{CliError, CliResult};

/// Reads a grasp outcome of `dexhand grasp --out` and checks that it was
/// recorded with `model` (its name and number of coordinates).
pub fn read_grasp(model: &Model, path: &Path) -> CliResult<GraspOutcome> {
    let text = read_text("grasp", path)?;
    let parse_error = |source: Box<dyn std::error::Error + Send + Sync>| CliError::Parse {
        what: "grasp".into(),
        path: path.display().to_string(),
        source,
    };
    let outcome: GraspOutcome = serde_json::from_str(&text).map_err(|e| parse_error(e.into()))?;
    if outcome.model != model.name {
        return Err(parse_error(
            format!(
                "it was recorded with model {}, not {}",
                outcome.model, model.name
            )
            .into(),
        ));
    }
    if outcome.samples.is_empty() {
        return Err(parse_error("it has no samples".into()));
    }
    Ok(outcome)
}

/// The pose of a position and a unit quaternion (w, x, y, z); `what`
/// names it in the error for a quaternion that is not of unit length.
fn pose(what: &str, position: [f64; 3], wxyz: [f64; 4]) -> CliResult<Pose> {
    let [w, x, y, z] = wxyz;
    let q = Quaternion::new(w, x, y, z);
    let unit = (q.norm() - 1.0).abs() < 1e-6;
    if !unit {
        return Err(CliError::argument(
            "--grasp",
            format!("{what}: the quaternion {wxyz:?} is not of unit length"),
        ));
    }
    Ok(Pose::from_parts(
        Translation3::from(Vector3::from(position)),
        UnitQuaternion::new_unchecked(q).to_rotation_matrix(),
    ))
}

/// The kinematics shape of an object's primitive (cylinders and capsules
/// along z in both; a convex part of a mesh as its hull).
fn shape(primitive: &Primitive) -> Shape {
    match *primitive {
        Primitive::Sphere { radius } => Shape::Sphere { radius },
        Primitive::Cylinder { radius, height } => Shape::Cylinder {
            half_length: 0.5 * height,
            radius,
        },
        Primitive::Cuboid { size } => Shape::Cuboid {
            half_extents: 0.5 * size,
        },
        Primitive::Capsule { radius, length } => Shape::Capsule {
            half_length: 0.5 * length,
            radius,
        },
        Primitive::ConvexHull { ref points } => Shape::ConvexHull {
            vertices: points.iter().map(|p| Point3::from(*p)).collect(),
        },
    }
}

fn part(k: usize, record: &PartRecord) -> CliResult<(Shape, Pose)> {
    Ok((
        shape(&record.primitive),
        pose(
            &format!("object part {k}"),
            record.position,
            record.orientation,
        )?,
    ))
}

/// Adds the grasp's run and its object to `scene`: the hand's motion
/// placed at the palm's pose (thinned by `options`), the object moving with
/// its recorded contacts, and gravity. A sample whose status disagrees with
/// the fingers of its touching links is an error naming the sample.
pub fn add_grasp(
    model: &Model,
    outcome: &GraspOutcome,
    mut options: MotionOptions,
    scene: &mut Scene,
) -> CliResult<()> {
    let time: Vec<f64> = outcome.samples.iter().map(|s| s.time).collect();
    let q: Vec<Vec<f64>> = outcome.samples.iter().map(|s| s.q.clone()).collect();
    options.base_pose = pose("palm", outcome.palm_position, outcome.palm_orientation)?;
    scene.set_motion(Motion::new(model, &time, &q, &options)?);
    let mut object = RecordedObject {
        name: outcome.object.clone(),
        parts: outcome
            .object_parts
            .iter()
            .enumerate()
            .map(|(k, p)| part(k, p))
            .collect::<CliResult<_>>()?,
        poses: Vec::with_capacity(outcome.samples.len()),
        contacts: Vec::with_capacity(outcome.samples.len()),
    };
    for (k, sample) in outcome.samples.iter().enumerate() {
        object.poses.push(pose(
            &format!("object pose of sample {k}"),
            sample.object_position,
            sample.object_orientation,
        )?);
        let mut state = SampleContacts::default();
        for contact in &sample.contacts {
            if contact.touching {
                state.add_body(contact.finger.as_deref(), &contact.link);
            }
            state.points.push(contact.point);
            state.forces.push(contact.force);
        }
        let status = ContactStatus::of_finger_count(state.fingers.len());
        if status != sample.status {
            return Err(CliError::argument(
                "--grasp",
                format!(
                    "sample {k} (t = {} s) has status {:?} but {} fingers with touching links",
                    sample.time,
                    sample.status,
                    state.fingers.len()
                ),
            ));
        }
        object.contacts.push(state);
    }
    scene.add_recorded_object(&object)?;
    scene.set_gravity(outcome.gravity)?;
    Ok(())
}
