//! Objects in the view and their contact with the hand over a run: at each
//! sample, which fingers touch an object (a geometry of theirs closer than
//! the tolerance, the `hand_kinematics` collision check) and where (the
//! witness points on the object). The page colours an object white with no
//! finger in contact, yellow with one, green with several.

use hand_kinematics::{forward_kinematics, Data, Model};
use hand_kinematics::{ColliderId, CollisionModel, CollisionOptions, SceneObject};
use serde::Serialize;

use crate::error::Result;

/// The contacts of one object at one sample (a posture of the view or a
/// recorded simulation step).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SampleContacts {
    /// The fingers in contact, each once, in the order found: the count
    /// that colours the object (white none, yellow one, green several), the
    /// rule of the simulation's `ContactStatus`, where the palm is not a
    /// finger.
    pub fingers: Vec<String>,
    /// The bodies on no finger (the palm) in contact, each once: listed
    /// beside the fingers, not counted with them.
    pub other_bodies: Vec<String>,
    /// A witness point on the object (world, m) per geometry in contact.
    pub points: Vec<[f64; 3]>,
    /// The force on the object at each point (world, N), when the contacts
    /// come from a simulation; empty for contacts found by distance.
    pub forces: Vec<[f64; 3]>,
}

impl SampleContacts {
    /// Lists a body in contact once: under its finger when it is on one,
    /// else under its own name in [`SampleContacts::other_bodies`].
    pub fn add_body(&mut self, finger: Option<&str>, body: &str) {
        let (list, name) = match finger {
            Some(finger) => (&mut self.fingers, finger),
            None => (&mut self.other_bodies, body),
        };
        if !list.iter().any(|n| n == name) {
            list.push(name.to_string());
        }
    }
}

/// Per object (outer) and per posture of `postures` (inner): the fingers
/// within `tolerance` (m) of the object and the witness points. Errors name
/// the object (a degenerate shape, a non-finite pose) or the posture.
pub fn sample_contacts(
    model: &Model,
    objects: &[SceneObject],
    postures: &[Vec<f64>],
    tolerance: f64,
) -> Result<Vec<Vec<SampleContacts>>> {
    let mut collision = CollisionModel::new(model)?;
    for o in objects {
        collision.add_object(o.name.clone(), o.shape.clone(), o.pose)?;
    }
    let options = CollisionOptions::with_tolerance(tolerance);
    let mut data = Data::new(model);
    let mut report = collision.new_report();
    let mut states = vec![Vec::with_capacity(postures.len()); objects.len()];
    for q in postures {
        forward_kinematics(model, &mut data, q)?;
        collision.self_collision_into(model, &data, &options, &mut report)?;
        let mut sample = vec![SampleContacts::default(); objects.len()];
        for pair in report.object_pairs().iter().filter(|p| p.colliding) {
            let ColliderId::Object(k) = pair.second else {
                continue;
            };
            let label = collision.label(pair.first)?;
            let state = &mut sample[k];
            state.add_body(label.finger, label.body);
            state
                .points
                .push(pair.separation.point_second.coords.into());
        }
        for (track, state) in states.iter_mut().zip(sample) {
            track.push(state);
        }
    }
    Ok(states)
}

#[cfg(test)]
mod tests {
    use super::*;
    use hand_kinematics::{builtin, Pose, Shape};

    #[test]
    fn a_ball_on_one_fingertip_touches_that_finger_alone() {
        let model = builtin::seed_hand().unwrap();
        let q = model.neutral().as_slice().to_vec();
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &q).unwrap();
        let index = &model.fingers()[1];
        let tip = data.frame_poses[index.tip_frame].translation.vector;
        let ball = SceneObject {
            name: "ball".into(),
            shape: Shape::Sphere { radius: 0.004 },
            pose: Pose::translation(tip.x, tip.y, tip.z),
        };
        let far = SceneObject {
            name: "far".into(),
            shape: Shape::Sphere { radius: 0.004 },
            pose: Pose::translation(1.0, 1.0, 1.0),
        };
        let states = sample_contacts(&model, &[ball, far], &[q], 5e-4).unwrap();
        assert_eq!(states[0][0].fingers, vec![index.name.clone()]);
        assert!(!states[0][0].points.is_empty());
        assert_eq!(states[1][0], SampleContacts::default());
    }

    #[test]
    fn the_palm_is_listed_but_not_counted_as_a_finger() {
        let model = builtin::seed_hand().unwrap();
        let q = model.neutral().as_slice().to_vec();
        // A large ball at the palm frame's origin touches the palm; far
        // enough below it, no finger.
        let palm_ball = SceneObject {
            name: "palm ball".into(),
            shape: Shape::Sphere { radius: 0.01 },
            pose: Pose::identity(),
        };
        let states = sample_contacts(&model, &[palm_ball], &[q], 5e-4).unwrap();
        let state = &states[0][0];
        assert!(state.fingers.is_empty(), "{:?}", state.fingers);
        assert_eq!(state.other_bodies, vec![model.base_name().to_string()]);
        assert!(!state.points.is_empty());
    }
}
