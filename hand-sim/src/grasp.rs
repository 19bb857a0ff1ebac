//! The grasp protocol: close a hand on an object with a controller, hold it
//! under gravity, then push it with a force of magnitude `push_factor · m`
//! (N) along ±x, ±y, ±z of the world, `push_duration` each. The grasp holds
//! when the object moves less than 5 cm and turns less than 15° from its
//! pose at the end of the hold, and no link ever penetrates it by 1 cm.
//!
//! The palm faces up (its normal against gravity) and the object starts at
//! rest just above the palm, in the hollow the closing fingers enclose
//! ([`GraspPlacement`]); the controller tracks a minimum-jerk path from
//! the open to the closed posture (fingers' flexion joints at their upper
//! limits, abduction joints, whose limits straddle 0, at 0) over the close
//! phase and then holds the closed posture, squeezing where the object
//! stops the fingers. Under [`GraspController::CurrentFeedback`] the
//! fingers' flexion coordinates are driven instead by one DC motor per
//! finger and paper 003's current law ([`crate::finger_motors`]), which
//! close at the motors' no-load speed and squeeze to
//! [`GraspConfig::target_force`]. Under [`GraspController::Hybrid`] the
//! posture PD is paper 000's hybrid law: each fingertip also pushes with
//! F_d = target force towards the object's centre, τ += J_fᵀ F_d, ramped in
//! over the close phase.

use std::str::FromStr;

use hand_dynamics::{DynamicsData, IntegratorKind};
use hand_kinematics::{forward_kinematics, Data, Model};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::contacts::ContactStatus;
use crate::error::{Result, SimError};
use crate::grasp_law::GraspLaw;
use crate::grasp_trial::GraspTrial;
use crate::object::{Part, Primitive, SimObject};
use crate::world::SimWorld;

/// Largest displacement (m) of a held object during the pushes.
pub const MAX_DISPLACEMENT: f64 = 0.05;
/// Largest rotation (degrees) of a held object during the pushes.
pub const MAX_ROTATION_DEG: f64 = 15.0;
/// Largest penetration (m) of a link into the object at any time.
pub const MAX_PENETRATION: f64 = 0.01;

/// The law that closes the hand.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GraspController {
    /// Joint PD with gravity compensation towards the closed posture.
    Pd,
    /// Paper 003's current feedback: a DC motor per finger on its flexion
    /// coordinates, driven by hand-control's `CurrentFeedbackGrasp`
    /// ([`crate::finger_motors`]); the other coordinates as `Pd`.
    CurrentFeedback,
    /// Paper 000's hybrid posture/force law (hand-control's
    /// `HybridPostureForce`): the `Pd` posture plus J_fᵀ F_d per fingertip,
    /// F_d of [`GraspConfig::target_force`] towards the object's centre.
    Hybrid,
}

impl GraspController {
    /// The law's name on the command line (`pd`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Pd => "pd",
            Self::CurrentFeedback => "current-feedback",
            Self::Hybrid => "hybrid",
        }
    }

    /// The close phase a trial with this law needs (s): 0.5 s for `Pd` and
    /// `Hybrid` (their minimum-jerk close); 1.5 s for `CurrentFeedback`, whose motors
    /// close at their no-load speed (1 rad/s at 9 V) and meet paper 003's
    /// cylinder after about 1.6 s of travel, so that the hold starts
    /// with the squeeze ramping.
    pub fn close_duration(self) -> f64 {
        match self {
            Self::Pd | Self::Hybrid => 0.5,
            Self::CurrentFeedback => 1.5,
        }
    }
}

impl FromStr for GraspController {
    type Err = SimError;

    fn from_str(s: &str) -> Result<Self> {
        match s {
            "pd" => Ok(Self::Pd),
            "current-feedback" => Ok(Self::CurrentFeedback),
            "hybrid" => Ok(Self::Hybrid),
            other => Err(SimError::InvalidGrasp {
                what: "controller".into(),
                reason: format!("`{other}` is not one of: pd, current-feedback, hybrid"),
            }),
        }
    }
}

/// The settings of one grasp trial.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspConfig {
    /// The closing law.
    pub controller: GraspController,
    /// Joint stiffness K_p of the PD law (N·m/rad), every coordinate.
    pub stiffness: f64,
    /// Joint damping K_d of the PD law (N·m·s/rad), every coordinate.
    pub damping: f64,
    /// Simulation step (s).
    pub dt: f64,
    /// Time to close the hand (s).
    pub close_duration: f64,
    /// Time to hold under gravity before the pushes (s).
    pub hold_duration: f64,
    /// Duration of each of the six pushes (s).
    pub push_duration: f64,
    /// Push magnitude per kilogram of object (N/kg).
    pub push_factor: f64,
    /// Gravity (m/s², world axes).
    pub gravity: Vector3<f64>,
    /// Record every n-th step in the outcome's samples (≥ 1).
    pub record_every: usize,
    /// Squeeze force F_d of each finger under `CurrentFeedback` and
    /// `Hybrid` (N, > 0).
    pub target_force: f64,
}

impl Default for GraspConfig {
    /// PD with K_p = 1 N·m/rad, K_d = 0.01 N·m·s/rad at 1 ms; 0.5 s close,
    /// 0.5 s hold, six 2 s pushes of 10 N/kg; g = 9.81 m/s² along −z;
    /// a sample every 10 ms; a 1 N squeeze under `CurrentFeedback`.
    fn default() -> Self {
        Self {
            controller: GraspController::Pd,
            stiffness: 1.0,
            damping: 0.01,
            dt: 1e-3,
            close_duration: 0.5,
            hold_duration: 0.5,
            push_duration: 2.0,
            push_factor: 10.0,
            gravity: Vector3::new(0.0, 0.0, -9.81),
            record_every: 10,
            target_force: 1.0,
        }
    }
}

/// The phase of the protocol a sample belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GraspPhase {
    /// The pick protocol's pre-grasp and approach: the object settles on
    /// the table and the open hand moves to the planned palm pose.
    Approach,
    /// Closing the hand.
    Close,
    /// The pick protocol's lift of the palm.
    Lift,
    /// Holding under gravity.
    Hold,
    /// Pushing along +x, −x, +y, −y, +z, −z.
    Push,
}

impl GraspPhase {
    /// The phase's name (`close`, …).
    pub fn name(self) -> &'static str {
        match self {
            Self::Approach => "approach",
            Self::Close => "close",
            Self::Lift => "lift",
            Self::Hold => "hold",
            Self::Push => "push",
        }
    }
}

/// One link's contact with the object in a sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactSample {
    /// The link's body name (`palm` for the base).
    pub link: String,
    /// The finger's name, if the link belongs to one.
    pub finger: Option<String>,
    /// Contact point (world, m): the normal-force weighted centre of the
    /// link's contact points on the object.
    pub point: [f64; 3],
    /// Force of the link on the object over the step (world, N): the
    /// solver's normal and friction impulses of all substeps over dt.
    pub force: [f64; 3],
    /// Torque of that force about the object's centre of mass (world,
    /// N·m).
    #[serde(default)]
    pub torque: [f64; 3],
    /// Sum of the normal forces of the link's contact points (N).
    pub normal_force: f64,
    /// Sum of the friction force magnitudes of its contact points (N).
    pub friction_force: f64,
    /// True when the link presses on the object (normal force above
    /// [`crate::TOUCH_FORCE`]): the links the sample's status counts.
    pub touching: bool,
}

/// The state of a trial at one recorded step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspSample {
    /// Time (s).
    pub time: f64,
    /// Protocol phase.
    pub phase: GraspPhase,
    /// Hand coordinates q.
    pub q: Vec<f64>,
    /// Hand velocities q̇.
    pub qd: Vec<f64>,
    /// Object position (world, m).
    pub object_position: [f64; 3],
    /// Object orientation as a unit quaternion (w, x, y, z).
    pub object_orientation: [f64; 4],
    /// The palm's translation from the outcome's palm pose (world, m):
    /// zero under the palm-up protocol; under the pick protocol the
    /// sample's positions (object, contacts) are in the frame that moves
    /// with the palm, and a world position is the recorded one plus this.
    #[serde(default)]
    pub palm_offset: [f64; 3],
    /// Contact status of the object.
    pub status: ContactStatus,
    /// Normal force of each finger on the object (N), in the model's
    /// finger order.
    pub finger_forces: Vec<f64>,
    /// Normal force of the palm on the object (N).
    pub palm_force: f64,
    /// The links in contact.
    pub contacts: Vec<ContactSample>,
}

/// The result of one grasp trial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspOutcome {
    /// The hand model's name.
    pub model: String,
    /// The object's name.
    pub object: String,
    /// The law's name (`pd`, `current-feedback`, `hybrid` or a caller's
    /// law's).
    pub controller: String,
    /// The joint stiffness K_p used by a ready-made law (N·m/rad): the
    /// configured one, halved with K_d until the step is stable for the
    /// hand; none for a caller's law.
    pub stiffness: Option<f64>,
    /// The joint damping K_d used by a ready-made law (N·m·s/rad).
    pub damping: Option<f64>,
    /// True when the object stayed within [`MAX_DISPLACEMENT`] and
    /// [`MAX_ROTATION_DEG`] through the pushes and no penetration
    /// exceeded [`MAX_PENETRATION`].
    pub held: bool,
    /// Largest displacement from the pose at the end of the hold (m); under
    /// the pick protocol, from the pose at the end of the close, relative
    /// to the palm.
    pub displacement: f64,
    /// Largest rotation from that pose (degrees).
    pub rotation_deg: f64,
    /// Deepest penetration of a link into the object (m).
    pub max_penetration: f64,
    /// The first push the object did not withstand (`+x`, …), or under the
    /// pick protocol the phase it was lost in (`lift`, `hold`), if any.
    pub failed_push: Option<String>,
    /// Names of the fingers, in the order of the samples' forces.
    pub fingers: Vec<String>,
    /// The palm's world position (m); the hand's coordinates q place its
    /// links relative to the palm.
    pub palm_position: [f64; 3],
    /// The palm's world orientation as a unit quaternion (w, x, y, z).
    pub palm_orientation: [f64; 4],
    /// Gravity (m/s², world axes).
    pub gravity: [f64; 3],
    /// The object's convex parts in its own frame.
    pub object_parts: Vec<PartRecord>,
    /// Recorded steps.
    pub samples: Vec<GraspSample>,
}

/// One convex part of the object as an outcome records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PartRecord {
    /// The primitive.
    pub primitive: Primitive,
    /// Its centre in the object frame (m).
    pub position: [f64; 3],
    /// Its orientation in the object frame as a unit quaternion (w, x, y, z).
    pub orientation: [f64; 4],
}

impl From<&Part> for PartRecord {
    fn from(part: &Part) -> Self {
        Self {
            primitive: part.primitive.clone(),
            position: part.pose.translation.vector.into(),
            orientation: quaternion_wxyz(&part.pose.rotation),
        }
    }
}

/// The coefficients (w, x, y, z) of a unit quaternion.
pub(crate) fn quaternion_wxyz(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

/// Where the object starts: its pose in the palm frame, above the palm
/// surface, proximal to the finger bases, its longest extent across the
/// palm, its shortest along the palm normal.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspPlacement {
    /// The palm normal n (palm frame): the way the fingertips close.
    pub normal: Vector3<f64>,
    /// The distal direction d (palm frame): from the palm to the
    /// fingertips of the open hand, ⟂ n.
    pub distal: Vector3<f64>,
    /// The open posture (the model's neutral configuration).
    pub open: Vec<f64>,
    /// The closed posture the controller drives towards.
    pub closed: Vec<f64>,
    /// Per coordinate: true for a flexion coordinate (one that moves the
    /// fingertips along n, closed at a limit), false for one closed at 0
    /// (abduction).
    pub flexion: Vec<bool>,
    /// The object's frame in the palm frame.
    pub object_pose: Isometry3<f64>,
    /// The unit lateral direction away from the opposing fingers (zero
    /// without any), along which [`run_grasp`] shifts an object that
    /// would start inside the open hand.
    pub clear_side: Vector3<f64>,
}

impl GraspPlacement {
    /// The placement of `object` in the hand `model` (see the type).
    pub fn new(model: &Model, object: &SimObject) -> Result<Self> {
        if model.fingers().is_empty() {
            return Err(SimError::InvalidGrasp {
                what: format!("hand `{}`", model.name),
                reason: "has no fingers".into(),
            });
        }
        let open: Vec<f64> = model.neutral().iter().copied().collect();
        let mut data = Data::new(model);
        let tips = |data: &mut Data, q: &[f64]| -> Result<Vec<Vector3<f64>>> {
            forward_kinematics(model, data, q).map_err(|e| kinematics(model, e))?;
            Ok(model
                .fingers()
                .iter()
                .map(|f| data.frame_poses[f.tip_frame].translation.vector)
                .collect())
        };
        let open_tips = tips(&mut data, &open)?;
        let finger_bases = finger_bases(model, &data);
        let mean = |v: &[Vector3<f64>]| v.iter().sum::<Vector3<f64>>() / v.len() as f64;
        // The palm normal: the palm's thinnest axis, towards the side the
        // fingers are mounted on.
        let mut thinnest = (f64::INFINITY, 0, 0.0);
        for k in 0..3 {
            let axis = Vector3::ith(k, 1.0);
            let (hi, lo) = (palm_height(model, &axis)?, -palm_height(model, &-axis)?);
            if hi - lo < thinnest.0 {
                thinnest = (hi - lo, k, 0.5 * (hi + lo));
            }
        }
        let (_, k, centre) = thinnest;
        let side = mean(&finger_bases)[k] - centre;
        let normal = Vector3::ith(k, if side < 0.0 { -1.0 } else { 1.0 });
        // Each coordinate closes towards the limit that moves the
        // fingertips along the normal; one that does not move them along
        // it (abduction) goes to 0.
        let mut closed = open.clone();
        let mut flexion = vec![false; open.len()];
        for (i, c) in model.coordinates().iter().enumerate() {
            let step = 1e-3
                * if open[i] + 1e-3 <= c.limits.upper {
                    1.0
                } else {
                    -1.0
                };
            let mut probe = open.clone();
            probe[i] += step;
            let moved = tips(&mut data, &probe)?;
            let along: f64 = moved
                .iter()
                .zip(&open_tips)
                .map(|(m, o)| (m - o).dot(&normal))
                .sum::<f64>()
                / step;
            let bound = |v: f64| {
                if v.is_finite() {
                    v
                } else {
                    v.signum() * std::f64::consts::FRAC_PI_2
                }
            };
            flexion[i] = along.abs() >= 1e-4;
            closed[i] = if !flexion[i] {
                0.0_f64.clamp(c.limits.lower, c.limits.upper)
            } else if along > 0.0 {
                bound(c.limits.upper)
            } else {
                bound(c.limits.lower)
            };
        }
        let rough_distal = mean(&open_tips) - normal * mean(&open_tips).dot(&normal);
        let rough_distal =
            rough_distal
                .try_normalize(1e-9)
                .ok_or_else(|| SimError::InvalidGrasp {
                    what: format!("hand `{}`", model.name),
                    reason: "its open fingertips lie on the palm normal".into(),
                })?;
        // The fingers whose bases lie at the median distal position or
        // beyond (not an opposing thumb near the wrist) set the object's
        // place.
        let distal_fingers = distal_fingers(&finger_bases, &rough_distal);
        let pick = |v: &[Vector3<f64>]| -> Vec<Vector3<f64>> {
            distal_fingers.iter().map(|&f| v[f]).collect()
        };
        let base_centre = mean(&pick(&finger_bases));
        let distal = (base_centre - normal * base_centre.dot(&normal))
            .try_normalize(1e-9)
            .unwrap_or(rough_distal);
        let lateral = normal.cross(&distal);
        // Object axes sorted by extent: longest across, middle distal,
        // shortest along the normal.
        let extent = object.local_extent();
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| extent[b].total_cmp(&extent[a]));
        let mut axes = nalgebra::Matrix3::zeros();
        axes.set_column(order[0], &lateral);
        axes.set_column(order[1], &distal);
        axes.set_column(order[2], &normal);
        if axes.determinant() < 0.0 {
            axes.set_column(order[0], &-lateral);
        }
        let rotation = UnitQuaternion::from_matrix(&axes);
        let (half_distal, half_normal) = (0.5 * extent[order[1]], 0.5 * extent[order[2]]);
        let palm_top = palm_height(model, &normal)?;
        let base_along = mean(&pick(&finger_bases)).dot(&distal);
        let across = mean(&pick(&finger_bases)).dot(&lateral);
        let centre = distal * (base_along - half_distal - 0.002)
            + lateral * across
            + normal * (palm_top + half_normal + 0.001);
        let object_pose = Isometry3::from_parts(
            Translation3::from(centre - rotation * object.local_centre()),
            rotation,
        );
        // The side away from the other (opposing) fingers, where a wide
        // object has room.
        let others: Vec<Vector3<f64>> = (0..finger_bases.len())
            .filter(|f| !distal_fingers.contains(f))
            .map(|f| finger_bases[f])
            .collect();
        let clear_side = if others.is_empty() {
            Vector3::zeros()
        } else {
            -lateral * (mean(&others).dot(&lateral) - across).signum()
        };
        Ok(Self {
            normal,
            distal,
            clear_side,
            open,
            closed,
            flexion,
            object_pose,
        })
    }

    /// The palm's world pose that turns the palm normal against `gravity`
    /// with the palm origin at the world origin.
    pub fn palm_pose(&self, gravity: &Vector3<f64>) -> Isometry3<f64> {
        let up = -gravity.try_normalize(1e-12).unwrap_or_else(Vector3::z);
        let rotation = UnitQuaternion::rotation_between(&self.normal, &up).unwrap_or_else(|| {
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
        });
        Isometry3::from_parts(Translation3::identity(), rotation)
    }
}

/// Largest sideways shift (m) that [`clear_start`] tries.
const MAX_CLEARING_SHIFT: f64 = 0.03;
/// Largest proximal shift (m) that [`clear_start`] tries.
const MAX_PROXIMAL_SHIFT: f64 = 0.012;
/// Step of the clearing shifts (m).
const CLEARING_STEP: f64 = 0.002;

/// The world with the hand open and the object at its placement, shifted
/// proximally (up to [`MAX_PROXIMAL_SHIFT`]) and towards
/// `placement.clear_side` (up to [`MAX_CLEARING_SHIFT`]) in 2 mm steps,
/// least shift first, until no link penetrates it; the overlap of the
/// unshifted placement is the error otherwise.
pub(crate) fn clear_start(
    model: &Model,
    object: &SimObject,
    placement: &GraspPlacement,
    config: &GraspConfig,
    palm: &Isometry3<f64>,
) -> Result<(
    SimWorld,
    crate::world::ObjectHandle,
    crate::world::HandHandle,
)> {
    let sideways = (MAX_CLEARING_SHIFT / CLEARING_STEP).round() as usize;
    let proximal = (MAX_PROXIMAL_SHIFT / CLEARING_STEP).round() as usize;
    // Candidates are checked against the open hand alone; the trial's world
    // then adds the object before the hand, as rapier's solver order has it.
    let mut probe = SimWorld::new(config.gravity, config.dt)?;
    probe.add_hand(model, palm, &placement.open)?;
    let mut first_error = None;
    for k in 0..=sideways {
        for m in 0..=proximal {
            if k > 0 && placement.clear_side.norm() == 0.0 {
                break;
            }
            let shift = Translation3::from(
                (placement.clear_side * k as f64 - placement.distal * m as f64) * CLEARING_STEP,
            );
            let pose = palm * shift * placement.object_pose;
            match probe.check_overlap_at(object, &pose) {
                Ok(()) => {
                    let mut world = SimWorld::new(config.gravity, config.dt)?;
                    let object_handle = world.add_object(object, &pose)?;
                    let hand = world.add_hand(model, palm, &placement.open)?;
                    return Ok((world, object_handle, hand));
                }
                Err(e) => {
                    first_error.get_or_insert(e);
                }
            }
        }
    }
    Err(first_error.expect("at least one try"))
}

/// The origin of each finger's first joint (palm frame) at the posture of
/// `data`, in the model's finger order.
pub(crate) fn finger_bases(model: &Model, data: &Data) -> Vec<Vector3<f64>> {
    model
        .fingers()
        .iter()
        .map(|f| {
            let first = &model.joints()[f.joints[0]];
            (data.body_pose(first.parent) * first.placement)
                .translation
                .vector
        })
        .collect()
}

/// The fingers whose bases lie at the median position along `distal` or
/// beyond (within 1 cm): all but an opposing thumb near the wrist.
pub(crate) fn distal_fingers(bases: &[Vector3<f64>], distal: &Vector3<f64>) -> Vec<usize> {
    let mut along: Vec<f64> = bases.iter().map(|b| b.dot(distal)).collect();
    along.sort_by(f64::total_cmp);
    let median = along[along.len() / 2];
    (0..bases.len())
        .filter(|&f| bases[f].dot(distal) >= median - 0.01)
        .collect()
}

/// Height of the palm's collision geometry along `normal` (palm frame):
/// max over the base shapes of their support along n; 0 without any.
pub(crate) fn palm_height(model: &Model, normal: &Vector3<f64>) -> Result<f64> {
    let mut top = f64::NEG_INFINITY;
    for geometry in model.geometries().iter().filter(|g| g.parent.is_none()) {
        top = top.max(crate::hand_body::support_along(model, geometry, normal)?);
    }
    Ok(if top.is_finite() { top } else { 0.0 })
}

pub(crate) fn kinematics(model: &Model, e: hand_kinematics::KinematicsError) -> SimError {
    SimError::InvalidHand {
        hand: model.name.clone(),
        what: "kinematics".into(),
        reason: e.to_string(),
    }
}

/// Time (s) a trial goes on after the object has been lost, so that a
/// recorded run shows it go.
const LOST_TAIL: f64 = 0.3;

/// The six push directions and their names.
const PUSHES: [(&str, [f64; 3]); 6] = [
    ("+x", [1.0, 0.0, 0.0]),
    ("-x", [-1.0, 0.0, 0.0]),
    ("+y", [0.0, 1.0, 0.0]),
    ("-y", [0.0, -1.0, 0.0]),
    ("+z", [0.0, 0.0, 1.0]),
    ("-z", [0.0, 0.0, -1.0]),
];

/// Runs one grasp trial of `object` in `model` with `config` (the object
/// at `placement.object_pose` in the palm frame, perturbed by the caller
/// for randomised trials).
pub fn run_grasp(
    model: &Model,
    object: &SimObject,
    placement: &GraspPlacement,
    config: &GraspConfig,
) -> Result<GraspOutcome> {
    let trial = GraspTrial::new(model, object, placement, config)?;
    run_protocol(trial, model, object, config)
}

/// Runs one grasp trial as [`run_grasp`] does, with the caller's `law`
/// instead of `config.controller` (see [`GraspTrial::with_law`]).
pub fn run_grasp_with_law(
    model: &Model,
    object: &SimObject,
    placement: &GraspPlacement,
    config: &GraspConfig,
    law: GraspLaw,
) -> Result<GraspOutcome> {
    let trial = GraspTrial::with_law(model, object, placement, config, law)?;
    run_protocol(trial, model, object, config)
}

/// One stage of a protocol: its phase, its length in steps, the push it
/// applies (an index into the six pushes) and whether the object's pose is
/// checked through it, against its pose at the start of the first checked
/// stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Stage {
    pub phase: GraspPhase,
    pub steps: usize,
    pub push: Option<usize>,
    pub checked: bool,
}

impl Stage {
    pub(crate) fn new(phase: GraspPhase, duration: f64, dt: f64, checked: bool) -> Self {
        Self {
            phase,
            steps: steps(duration, dt),
            push: None,
            checked,
        }
    }

    /// The six pushes of `config`, each checked.
    pub(crate) fn pushes(config: &GraspConfig) -> impl Iterator<Item = Self> {
        let steps = steps(config.push_duration, config.dt);
        (0..PUSHES.len()).map(move |i| Self {
            phase: GraspPhase::Push,
            steps,
            push: Some(i),
            checked: true,
        })
    }

    /// The name of a failure in this stage: the push's (`+x`, …) or the
    /// phase's (`lift`, …).
    fn failure(&self) -> &'static str {
        self.push.map_or(self.phase.name(), |i| PUSHES[i].0)
    }
}

/// Close, hold and the six pushes on `trial`.
fn run_protocol(
    trial: GraspTrial,
    model: &Model,
    object: &SimObject,
    config: &GraspConfig,
) -> Result<GraspOutcome> {
    let stages: Vec<Stage> = [
        Stage::new(GraspPhase::Close, config.close_duration, config.dt, false),
        Stage::new(GraspPhase::Hold, config.hold_duration, config.dt, false),
    ]
    .into_iter()
    .chain(Stage::pushes(config))
    .collect();
    run_stages(trial, model, object, config, &stages)
}

/// Runs `trial` through `stages`: the grasp holds when, through every
/// checked stage, the object stays within [`MAX_DISPLACEMENT`] and
/// [`MAX_ROTATION_DEG`] of its pose at the start of the first, and no link
/// ever penetrates it by [`MAX_PENETRATION`].
pub(crate) fn run_stages(
    mut trial: GraspTrial,
    model: &Model,
    object: &SimObject,
    config: &GraspConfig,
    stages: &[Stage],
) -> Result<GraspOutcome> {
    let fingers: Vec<String> = model.fingers().iter().map(|f| f.name.clone()).collect();
    let total: usize = stages.iter().map(|s| s.steps).sum();
    let mut samples = Vec::with_capacity(total / config.record_every + 1);
    let mut reference_pose = None;
    let (mut displacement, mut rotation, mut penetration) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut failed_push = None;
    let mut stop_at = total.saturating_sub(1);
    let mut k = 0;
    'stages: for stage in stages {
        if stage.checked && reference_pose.is_none() {
            reference_pose = Some(trial.object_pose());
        }
        for _ in 0..stage.steps {
            let force = stage.push.map_or(Vector3::zeros(), |i| {
                Vector3::from(PUSHES[i].1) * (config.push_factor * object.mass)
            });
            trial.step(&force)?;
            penetration = penetration.max(trial.contacts().max_penetration());
            if let Some(held_pose) = reference_pose.filter(|_| stage.checked) {
                let pose = trial.object_pose();
                let moved = (pose.translation.vector - held_pose.translation.vector).norm();
                let turned = (held_pose.rotation.inverse() * pose.rotation)
                    .angle()
                    .to_degrees();
                displacement = displacement.max(moved);
                rotation = rotation.max(turned);
                if failed_push.is_none()
                    && (moved >= MAX_DISPLACEMENT || turned >= MAX_ROTATION_DEG)
                {
                    failed_push = Some(stage.failure().to_string());
                    stop_at = (k + steps(LOST_TAIL, config.dt)).min(total - 1);
                }
            }
            if k % config.record_every == 0 || k == stop_at {
                samples.push(trial.sample(stage.phase));
            }
            if k == stop_at {
                break 'stages;
            }
            k += 1;
        }
    }
    let held = failed_push.is_none() && penetration < MAX_PENETRATION;
    let gains = trial.gains();
    let palm = trial.palm_pose();
    Ok(GraspOutcome {
        model: model.name.clone(),
        object: object.name.clone(),
        controller: trial.law_name().to_string(),
        stiffness: gains.map(|g| g.0),
        damping: gains.map(|g| g.1),
        held,
        displacement,
        rotation_deg: rotation,
        max_penetration: penetration,
        failed_push,
        fingers,
        palm_position: palm.translation.vector.into(),
        palm_orientation: quaternion_wxyz(&palm.rotation),
        gravity: config.gravity.into(),
        object_parts: object.parts.iter().map(PartRecord::from).collect(),
        samples,
    })
}

/// Margin between the stable step of the PD loop and the step used.
const STEP_MARGIN: f64 = 1.5;

/// The configured PD gains, both halved until rapier's semi-implicit step
/// (hand-dynamics' `stable_step` for semi-implicit Euler at the open
/// posture) is at least [`STEP_MARGIN`] times the time step.
pub(crate) fn stable_gains(
    model: &Model,
    open: &[f64],
    config: &GraspConfig,
) -> Result<(f64, f64)> {
    let mut data = DynamicsData::new(model);
    let (mut kp, mut kd) = (config.stiffness, config.damping);
    for _ in 0..40 {
        let bound = hand_dynamics::stable_step(
            model,
            &mut data,
            open,
            kp,
            kd,
            IntegratorKind::SemiImplicitEuler,
        )
        .unwrap_or(0.0);
        if bound >= STEP_MARGIN * config.dt {
            return Ok((kp, kd));
        }
        kp *= 0.5;
        kd *= 0.5;
    }
    Err(SimError::InvalidGrasp {
        what: "PD gains".into(),
        reason: format!(
            "K_p = {}, K_d = {} stay unstable at dt = {} s for hand `{}` after halving 40 times",
            config.stiffness, config.damping, config.dt, model.name
        ),
    })
}

fn steps(duration: f64, dt: f64) -> usize {
    (duration / dt).round() as usize
}

pub(crate) fn check_config(config: &GraspConfig) -> Result<()> {
    let bad = |what: &str, value: f64| SimError::InvalidGrasp {
        what: what.into(),
        reason: format!("{value} is not a finite value > 0"),
    };
    for (what, value) in [
        ("time step", config.dt),
        ("close duration", config.close_duration),
        ("push duration", config.push_duration),
        ("stiffness", config.stiffness),
        ("target force", config.target_force),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(bad(what, value));
        }
    }
    for (what, value) in [
        ("hold duration", config.hold_duration),
        ("damping", config.damping),
        ("push factor", config.push_factor),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(SimError::InvalidGrasp {
                what: what.into(),
                reason: format!("{value} is not a finite value ≥ 0"),
            });
        }
    }
    if config.record_every == 0 {
        return Err(SimError::InvalidGrasp {
            what: "record_every".into(),
            reason: "must be ≥ 1".into(),
        });
    }
    Ok(())
}

pub(crate) fn control(e: hand_control::ControlError) -> SimError {
    SimError::InvalidGrasp {
        what: "controller".into(),
        reason: e.to_string(),
    }
}
