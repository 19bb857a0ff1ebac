//! What the planner knows about a hand: the palm frame of the grasp
//! protocol ([`GraspPlacement`]: palm normal n, distal direction d,
//! lateral l = n × d, the flexion coordinates and the limit each closes
//! to), the palm's top along n, where the finger bases sit, how far the
//! fingers reach, which finger opposes the others (the thumb: the
//! finger whose base lies farthest towards the wrist), and which closing
//! coordinates of an opposing finger curl it towards the fingers.

use hand_kinematics::{forward_kinematics, Data, Model};
use nalgebra::Vector3;

use crate::error::kinematics;
use crate::error::{Result, SimError};
use crate::grasp::GraspPlacement;
use crate::grasp_placement::{distal_fingers, finger_bases, palm_height, MIN_CLOSING_SPEED};
use crate::object::SimObject;

/// Step (rad, or m) of the finite difference that tells a curling
/// coordinate.
const CURL_PROBE: f64 = 1e-3;

/// The hand's palm frame, fingers and closing directions (see the module).
#[derive(Debug, Clone)]
pub(crate) struct HandFrame {
    /// Palm normal n (palm frame).
    pub normal: Vector3<f64>,
    /// Distal direction d (palm frame, ⟂ n).
    pub distal: Vector3<f64>,
    /// Lateral direction l = n × d.
    pub lateral: Vector3<f64>,
    /// Height of the palm's top along n (m).
    pub palm_top: f64,
    /// Base of each finger's first joint (palm frame).
    pub bases: Vec<Vector3<f64>>,
    /// Mean distance from a finger's base to its tip at the open posture (m).
    pub reach: f64,
    /// The fingers at the distal edge (all but an opposing thumb).
    pub distal_fingers: Vec<usize>,
    /// The finger whose base lies farthest towards the wrist.
    pub thumb: usize,
    /// The open posture: the model's neutral one, abduction coordinates at
    /// their closed value.
    pub open: Vec<f64>,
    /// Per coordinate: the value it closes towards (a limit for a flexion
    /// coordinate) and the sign of the closing motion (0 for abduction).
    pub closed: Vec<f64>,
    pub closing: Vec<f64>,
    /// Per coordinate: true for a closing coordinate of an opposing finger
    /// (one not at the distal edge) that does not move its tip along n at
    /// the open posture (a flexion coordinate through d alone); it closes
    /// after the finger's others (the thumb turns towards the palm, then
    /// curls towards the fingers).
    pub curls: Vec<bool>,
    /// The protocol's placement of the object (for its frame and flexion
    /// flags).
    pub placement: GraspPlacement,
}

impl HandFrame {
    /// The frame of `model` (`object` only sets the placement's default pose).
    pub fn new(model: &Model, object: &SimObject) -> Result<Self> {
        let placement = GraspPlacement::new(model, object)?;
        let normal = placement.normal;
        let distal = placement.distal;
        let mut data = Data::new(model);
        let mut open = placement.open.clone();
        let mut closing = vec![0.0; model.nq()];
        for (i, &flexion) in placement.flexion.iter().enumerate() {
            if flexion {
                closing[i] = (placement.closed[i] - placement.open[i]).signum();
            } else {
                open[i] = placement.closed[i];
            }
        }
        forward_kinematics(model, &mut data, &open).map_err(|e| kinematics(model, e))?;
        let bases = finger_bases(model, &data);
        let reach = model
            .fingers()
            .iter()
            .zip(&bases)
            .map(|(f, b)| (data.frame_poses[f.tip_frame].translation.vector - b).norm())
            .sum::<f64>()
            / bases.len() as f64;
        let distal_set = distal_fingers(&bases, &distal);
        let tips = |data: &Data| -> Vec<Vector3<f64>> {
            model
                .fingers()
                .iter()
                .map(|f| data.frame_poses[f.tip_frame].translation.vector)
                .collect()
        };
        let open_tips = tips(&data);
        let mut curls = vec![false; model.nq()];
        let mut probe = open.clone();
        for (f, finger) in model.fingers().iter().enumerate() {
            if distal_set.contains(&f) {
                continue;
            }
            for &c in &finger.coordinates {
                if closing[c] == 0.0 {
                    continue;
                }
                probe.copy_from_slice(&open);
                probe[c] += closing[c] * CURL_PROBE;
                forward_kinematics(model, &mut data, &probe).map_err(|e| kinematics(model, e))?;
                let v = tips(&data)[f] - open_tips[f];
                curls[c] = (v.dot(&normal) / CURL_PROBE).abs() < MIN_CLOSING_SPEED;
            }
        }
        forward_kinematics(model, &mut data, &open).map_err(|e| kinematics(model, e))?;
        let thumb = (0..bases.len())
            .min_by(|&a, &b| bases[a].dot(&distal).total_cmp(&bases[b].dot(&distal)))
            .ok_or_else(|| SimError::InvalidGrasp {
                what: format!("hand `{}`", model.name),
                reason: "has no fingers".into(),
            })?;
        Ok(Self {
            lateral: normal.cross(&distal),
            palm_top: palm_height(model, &normal)?,
            distal_fingers: distal_set,
            curls,
            normal,
            distal,
            bases,
            reach,
            thumb,
            open,
            closed: placement.closed.clone(),
            closing,
            placement,
        })
    }

    /// The mean of the finger bases of `fingers` (palm frame).
    pub fn base_centre(&self, fingers: &[usize]) -> Vector3<f64> {
        fingers.iter().map(|&f| self.bases[f]).sum::<Vector3<f64>>() / fingers.len().max(1) as f64
    }
}
