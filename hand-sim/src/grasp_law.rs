//! The law a grasp trial runs: any `hand_control::Controller`, which turns
//! the reference into coordinate torques τ, and a [`ReferenceSchedule`],
//! which writes the reference (q_d, q̇_d, q̈_d, fingertip references) before
//! every step. [`ClosingSchedule`] is the protocol's own schedule: the
//! minimum-jerk close from the open to the closed posture, then the hold,
//! optionally with a fingertip squeeze. The three ready-made laws of
//! [`GraspController`] are a [`GraspLaw`] each.
//!
//! ```
//! use hand_control::{ComputedTorque, Controller};
//! use hand_sim::grasp::{run_grasp_trial_with_law, GraspConfig, GraspPlacement};
//! use hand_sim::grasp_law::{ClosingSchedule, GraspLaw};
//! let model = hand_kinematics::builtin::seed_hand()?;
//! let ball: hand_sim::SimObject = "sphere:r=15mm,m=20g".parse()?;
//! let placement = GraspPlacement::new(&model, &ball)?;
//! let mut config = GraspConfig::default();
//! config.push_duration = 0.05;
//! let n = model.nq();
//! let law = ComputedTorque::new(&model, &vec![400.0; n], &vec![40.0; n]).unwrap();
//! let schedule = ClosingSchedule::new(&model, &placement, config.close_duration)?;
//! let law = GraspLaw::new(Box::new(law), Box::new(schedule));
//! let outcome = run_grasp_trial_with_law(&model, &ball, &placement, &config, law)?;
//! assert_eq!(outcome.controller, "computed-torque");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use hand_check::{check_non_negative, check_positive};
use hand_control::trajectory::JointTrajectory;
use hand_control::{Controller, HybridPostureForce, Pid, Reference};
use hand_kinematics::{forward_kinematics, Data, Model};
use nalgebra::{Isometry3, Vector3};

use crate::error::Result;
use crate::error::{control, kinematics};
use crate::finger_motors::FingerMotors;
use crate::grasp_config::{GraspConfig, GraspController};
use crate::grasp_placement::GraspPlacement;

/// What a [`ReferenceSchedule`] sees before a step.
#[derive(Debug, Clone, Copy)]
pub struct ScheduleView<'a> {
    /// The law's time t (s) at the start of the step: the simulated time
    /// since the close began (0 before it, under the pick protocol).
    pub time: f64,
    /// Hand coordinates q.
    pub q: &'a [f64],
    /// Hand velocities q̇.
    pub qd: &'a [f64],
    /// The hand model the controller is called with: gravity in the palm
    /// frame, so that its frames are the palm's.
    pub model: &'a Model,
    /// The trial's placement (open and closed postures, palm normal).
    pub placement: &'a GraspPlacement,
    /// The object's pose in the palm frame.
    pub object_in_palm: Isometry3<f64>,
}

/// Sets a grasp law's reference before each step.
///
/// Any `FnMut(&ScheduleView, &mut Reference) -> Result<()>` is one.
pub trait ReferenceSchedule {
    /// Writes the reference for the step that starts at `view.time`.
    fn update(&mut self, view: &ScheduleView<'_>, reference: &mut Reference) -> Result<()>;
}

impl<F> ReferenceSchedule for F
where
    F: FnMut(&ScheduleView<'_>, &mut Reference) -> Result<()>,
{
    fn update(&mut self, view: &ScheduleView<'_>, reference: &mut Reference) -> Result<()> {
        self(view, reference)
    }
}

/// The protocol's schedule: q_d(t) the minimum-jerk path from the open to
/// the closed posture over the close duration, then the closed posture at
/// rest; with a squeeze of F, each fingertip's force reference
/// F_d = F min(t / T_ramp, 1) (c − p_f) / ‖c − p_f‖ towards the object's
/// centre c from the tip p_f (palm frame).
pub struct ClosingSchedule {
    closing: JointTrajectory,
    squeeze: Option<(f64, f64)>,
    frames: Data,
}

impl ClosingSchedule {
    /// The close of `placement` over `duration` (s, > 0), no squeeze.
    pub fn new(model: &Model, placement: &GraspPlacement, duration: f64) -> Result<Self> {
        let closing =
            JointTrajectory::rest_to_rest(model, &placement.open, &placement.closed, 0.0, duration)
                .map_err(control)?;
        Ok(Self {
            closing,
            squeeze: None,
            frames: Data::new(model),
        })
    }

    /// Adds the fingertip squeeze of `force` (N, finite ≥ 0) ramped in over
    /// `ramp` (s, > 0).
    pub fn with_squeeze(mut self, force: f64, ramp: f64) -> Result<Self> {
        check_non_negative("squeeze force", force)?;
        check_positive("squeeze ramp", ramp)?;
        self.squeeze = Some((force, ramp));
        Ok(self)
    }
}

impl ReferenceSchedule for ClosingSchedule {
    fn update(&mut self, view: &ScheduleView<'_>, reference: &mut Reference) -> Result<()> {
        self.closing
            .trajectory()
            .sample(
                view.time,
                &mut reference.q,
                &mut reference.qd,
                &mut reference.qdd,
            )
            .map_err(control)?;
        let Some((force, ramp)) = self.squeeze else {
            return Ok(());
        };
        let force = force * (view.time / ramp).min(1.0);
        forward_kinematics(view.model, &mut self.frames, view.q)
            .map_err(|e| kinematics(view.model, e))?;
        let centre = view.object_in_palm.translation.vector;
        for (tip, finger) in reference.tips.iter_mut().zip(view.model.fingers()) {
            let towards = centre - self.frames.frame_poses[finger.tip_frame].translation.vector;
            tip.force = towards
                .try_normalize(1e-9)
                .map_or(Vector3::zeros(), |u| force * u);
        }
        Ok(())
    }
}

/// A controller and its schedule, run by a grasp trial: each step
/// τ = controller(q, q̇, reference), the reference written by the
/// schedule first, τ clamped to the joints' effort limits.
pub struct GraspLaw {
    name: String,
    pub(crate) controller: Box<dyn Controller + Send>,
    pub(crate) schedule: Box<dyn ReferenceSchedule + Send>,
    /// Under `CurrentFeedback`: the finger motors, whose torques replace
    /// the controller's on the flexion coordinates.
    pub(crate) motors: Option<FingerMotors>,
    /// The PD gains (K_p, K_d) of a ready-made law.
    pub(crate) gains: Option<(f64, f64)>,
}

impl GraspLaw {
    /// `controller` tracking `schedule`, named by the controller.
    pub fn new(
        controller: Box<dyn Controller + Send>,
        schedule: Box<dyn ReferenceSchedule + Send>,
    ) -> Self {
        Self {
            name: controller.name().to_string(),
            controller,
            schedule,
            motors: None,
            gains: None,
        }
    }

    /// The same law under another name (the outcome's `controller`).
    pub fn named(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// The law's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The ready-made law `kind` on `control_model` (gravity in the palm
    /// frame) with the stable PD gains `gains`: a gravity-compensated PD on
    /// every coordinate (paper 000's hybrid law under `Hybrid`, squeezing
    /// with the configured target force over the close; paper 003's motors
    /// on the flexion coordinates under `CurrentFeedback`), tracking the
    /// [`ClosingSchedule`].
    pub(crate) fn ready_made(
        kind: GraspController,
        control_model: &Model,
        placement: &GraspPlacement,
        config: &GraspConfig,
        gains: (f64, f64),
    ) -> Result<Self> {
        let nq = control_model.nq();
        let (kp, kd) = (vec![gains.0; nq], vec![gains.1; nq]);
        let schedule = ClosingSchedule::new(control_model, placement, config.close_duration)?;
        let (controller, schedule): (Box<dyn Controller + Send>, _) = match kind {
            GraspController::Hybrid => (
                Box::new(HybridPostureForce::new(control_model, &kp, &kd, true).map_err(control)?),
                schedule.with_squeeze(config.target_force, config.close_duration)?,
            ),
            GraspController::Pd | GraspController::CurrentFeedback => (
                Box::new(Pid::pd_gravity(control_model, &kp, &kd).map_err(control)?),
                schedule,
            ),
        };
        let motors = match kind {
            GraspController::CurrentFeedback => Some(FingerMotors::new(
                control_model,
                placement,
                config.target_force,
                config.dt,
            )?),
            GraspController::Pd | GraspController::Hybrid => None,
        };
        Ok(Self {
            name: kind.name().to_string(),
            controller,
            schedule: Box::new(schedule),
            motors,
            gains: Some(gains),
        })
    }
}

/// `model` with gravity in the palm frame of `placement` under
/// `config.gravity`: the model a trial's law is called with.
pub fn control_model(
    model: &Model,
    placement: &GraspPlacement,
    config: &GraspConfig,
) -> Result<Model> {
    gravity_in_palm(
        model,
        &placement.palm_pose(&config.gravity),
        &config.gravity,
    )
}

/// `model` with the world's `gravity` in the frame of the palm at `palm`.
pub(crate) fn gravity_in_palm(
    model: &Model,
    palm: &Isometry3<f64>,
    gravity: &Vector3<f64>,
) -> Result<Model> {
    let mut control_model = model.clone();
    control_model
        .set_gravity(palm.rotation.inverse() * gravity)
        .map_err(|e| kinematics(model, e))?;
    Ok(control_model)
}
