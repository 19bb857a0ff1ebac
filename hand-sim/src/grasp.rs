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

use hand_kinematics::Model;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::error::Result;
pub use crate::grasp_config::{GraspConfig, GraspController};
use crate::grasp_law::GraspLaw;
pub use crate::grasp_placement::GraspPlacement;
use crate::grasp_record::quaternion_wxyz;
pub use crate::grasp_record::{ContactSample, TrialPhase, TrialSample};
use crate::grasp_trial::GraspTrial;
use crate::object::{Part, Primitive, SimObject};

/// Largest displacement (m) of a held object during the pushes.
pub const MAX_DISPLACEMENT: f64 = 0.05;
/// Largest rotation (degrees) of a held object during the pushes.
pub const MAX_ROTATION_DEG: f64 = 15.0;
/// Largest penetration (m) of a link into the object at any time.
pub const MAX_PENETRATION: f64 = 0.01;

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
    pub samples: Vec<TrialSample>,
}

impl GraspOutcome {
    /// The outcome with every `every`-th sample (0 counts as 1) and the
    /// last one.
    pub fn thinned(&self, every: usize) -> Self {
        let every = every.max(1);
        let last = self.samples.len().saturating_sub(1);
        Self {
            samples: self
                .samples
                .iter()
                .enumerate()
                .filter(|(k, _)| k % every == 0 || *k == last)
                .map(|(_, s)| s.clone())
                .collect(),
            ..self.clone()
        }
    }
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
pub fn run_grasp_trial(
    model: &Model,
    object: &SimObject,
    placement: &GraspPlacement,
    config: &GraspConfig,
) -> Result<GraspOutcome> {
    let trial = GraspTrial::new(model, object, placement, config)?;
    run_protocol(trial, model, object, config)
}

/// Runs one grasp trial as [`run_grasp_trial`] does, with the caller's `law`
/// instead of `config.controller` (see [`GraspTrial::with_law`]).
pub fn run_grasp_trial_with_law(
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
    pub phase: TrialPhase,
    pub steps: usize,
    pub push: Option<usize>,
    pub checked: bool,
}

impl Stage {
    pub(crate) fn new(phase: TrialPhase, duration: f64, dt: f64, checked: bool) -> Self {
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
            phase: TrialPhase::Push,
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
        Stage::new(TrialPhase::Close, config.close_duration, config.dt, false),
        Stage::new(TrialPhase::Hold, config.hold_duration, config.dt, false),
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

fn steps(duration: f64, dt: f64) -> usize {
    (duration / dt).round() as usize
}
