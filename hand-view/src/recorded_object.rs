//! [`RecordedObject`]: an object that moves through a run, with the
//! contacts a simulation recorded on it (the grasp view).

use hand_check::invalid;
use hand_kinematics::{Pose, Shape};

use crate::contacts::SampleContacts;
use crate::error::{Result, ViewError};

/// An object of a simulated run: convex parts in its own frame, its world
/// pose and its contacts at every sample of the run (before the motion's
/// thinning; [`crate::Scene::add_recorded_object`] keeps the motion's
/// samples).
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedObject {
    /// Name shown in the page and used in errors.
    pub name: String,
    /// The parts: each shape and its pose in the object frame.
    pub parts: Vec<(Shape, Pose)>,
    /// World pose of the object frame per run sample.
    pub poses: Vec<Pose>,
    /// Contact per run sample: the fingers that count for its colour, the
    /// contact points and the forces on the object.
    pub contacts: Vec<SampleContacts>,
}

impl RecordedObject {
    /// Checks that there is a part, that poses and contacts cover the
    /// `run_length` samples of the run, that every pose, point and force is
    /// finite and that each point has its force; errors name the object and
    /// the sample.
    pub(crate) fn check(&self, run_length: usize) -> Result<()> {
        let what = || format!("object `{}`", self.name);
        if self.parts.is_empty() {
            return Err(ViewError::from(invalid(what(), "no parts")));
        }
        if self.poses.len() != run_length || self.contacts.len() != run_length {
            return Err(ViewError::from(invalid(
                what(),
                format!(
                    "{} poses and {} contact states for a run of {run_length} samples",
                    self.poses.len(),
                    self.contacts.len()
                ),
            )));
        }
        let finite = |pose: &Pose| pose.to_homogeneous().iter().all(|v| v.is_finite());
        if let Some(k) = self.parts.iter().position(|(_, pose)| !finite(pose)) {
            return Err(ViewError::from(invalid(
                what(),
                format!("part {k} has a non-finite pose"),
            )));
        }
        for (k, (pose, contact)) in self.poses.iter().zip(&self.contacts).enumerate() {
            let points_finite = contact
                .points
                .iter()
                .chain(&contact.forces)
                .flatten()
                .all(|v| v.is_finite());
            if !finite(pose) || !points_finite {
                return Err(ViewError::from(invalid(
                    what(),
                    format!("sample {k} has a non-finite pose, point or force"),
                )));
            }
            if contact.forces.len() != contact.points.len() {
                return Err(ViewError::from(invalid(
                    what(),
                    format!(
                        "sample {k} has {} contact points and {} forces",
                        contact.points.len(),
                        contact.forces.len()
                    ),
                )));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Motion, MotionOptions, Scene};
    use hand_kinematics::builtin;

    fn ball(run_length: usize) -> RecordedObject {
        RecordedObject {
            name: "ball".into(),
            parts: vec![(Shape::Sphere { radius: 0.01 }, Pose::identity())],
            poses: (0..run_length)
                .map(|k| Pose::translation(k as f64, 0.0, 0.0))
                .collect(),
            contacts: (0..run_length)
                .map(|k| SampleContacts {
                    fingers: vec![format!("finger{k}")],
                    points: vec![[k as f64, 0.0, 0.0]],
                    forces: vec![[0.0, 0.0, -(k as f64)]],
                    ..SampleContacts::default()
                })
                .collect(),
        }
    }

    fn scene_with_run(run_length: usize, max_samples: usize) -> Scene {
        let model = builtin::seed_finger().unwrap();
        let time: Vec<f64> = (0..run_length).map(|k| 0.1 * k as f64).collect();
        let q = vec![vec![0.0; model.nq()]; run_length];
        let options = MotionOptions {
            max_samples,
            ..MotionOptions::default()
        };
        let mut scene = Scene::new(&model).unwrap();
        scene.set_motion(Motion::new(&model, &time, &q, &options).unwrap());
        scene
    }

    #[test]
    fn the_object_keeps_the_motion_s_samples() {
        let mut scene = scene_with_run(10, 4);
        scene.add_recorded_object(&ball(10)).unwrap();
        let json: serde_json::Value =
            serde_json::from_str(&scene.to_embedded_json().unwrap()).unwrap();
        let object = &json["objects"][0];
        let x: Vec<f64> = (0..4)
            .map(|i| object["poses"][i][3].as_f64().unwrap())
            .collect();
        assert_eq!(x, vec![0.0, 3.0, 6.0, 9.0]);
        assert_eq!(object["contacts"][3]["fingers"][0], "finger9");
        assert_eq!(
            object["contacts"][1]["forces"][0],
            serde_json::json!([0.0, 0.0, -3.0])
        );
        assert_eq!(object["pose"], object["poses"][0]);
    }

    #[test]
    fn bad_recordings_are_errors_naming_the_object() {
        let model = builtin::seed_finger().unwrap();
        let e = Scene::new(&model)
            .unwrap()
            .add_recorded_object(&ball(3))
            .unwrap_err();
        assert!(e.to_string().contains("`ball`"), "{e}");
        let mut scene = scene_with_run(3, 10);
        let e = scene.add_recorded_object(&ball(4)).unwrap_err();
        assert!(e.to_string().contains("run of 3 samples"), "{e}");
        let mut unbalanced = ball(3);
        unbalanced.contacts[2].forces.clear();
        let e = scene.add_recorded_object(&unbalanced).unwrap_err();
        assert!(e.to_string().contains("sample 2"), "{e}");
        let mut diverged = ball(3);
        diverged.contacts[1].points[0][2] = f64::NAN;
        let e = scene.add_recorded_object(&diverged).unwrap_err();
        assert!(e.to_string().contains("sample 1"), "{e}");
        let mut empty = ball(3);
        empty.parts.clear();
        assert!(scene.add_recorded_object(&empty).is_err());
        let mut flat = ball(3);
        flat.parts[0].0 = Shape::Sphere { radius: 0.0 };
        assert!(scene.add_recorded_object(&flat).is_err());
    }
}
