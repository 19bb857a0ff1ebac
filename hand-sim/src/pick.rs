//! The pick protocol, beside the palm-up one of [`crate::grasp`]: the
//! object rests on the table upright (its own z axis up, its bounding box
//! on the table top z = 0), the hand waits open at the pre-grasp, the
//! planned palm pose backed off [`PickProtocol::approach_distance`] along
//! the palm normal, while the object settles; the palm approaches to the
//! planned pose (minimum jerk), the fingers close (the law starts here),
//! the palm lifts [`PickProtocol::lift_height`] against gravity (minimum
//! jerk), holds, and the six pushes of the palm-up protocol follow. The
//! grasp holds when, from the end of the close through the lift, the hold
//! and the pushes, the object stays within 5 cm and 15° of its pose
//! relative to the palm, and no link penetrates it by 1 cm; so a held
//! object came up with the hand by at least the lift less 5 cm.
//!
//! The palm is a kinematic body that translates ([`crate::palm_path`]: the
//! trial runs in the frame that moves with it, which is exact for a palm
//! that does not turn). The plan comes from [`crate::plan::plan_grasps`]
//! with the table as its [`SupportPlane`]: no hand shape reaches below the
//! table, open at the pre-grasp and at the planned pose, or closed.
//!
//! ```no_run
//! use hand_sim::pick::{plan_pick, run_pick, PickProtocol};
//! let hand = hand_kinematics::builtin::modular_hand()?;
//! let cylinder = hand_sim::builtin_objects::by_name("plastic-cylinder").unwrap();
//! let protocol = PickProtocol::default();
//! let config = hand_sim::grasp::GraspConfig::default();
//! let pick = plan_pick(&hand, &cylinder, &Default::default(), &protocol, &config)?;
//! let outcome = run_pick(&hand, &cylinder, &pick, &config, &protocol)?;
//! println!("held: {}", outcome.held);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use hand_kinematics::Model;
use nalgebra::{Isometry3, Translation3, Vector3};

use crate::error::{Result, SimError};
use crate::grasp::{run_stages, GraspConfig, GraspOutcome, GraspPlacement, Stage, TrialPhase};
use crate::grasp_law::GraspLaw;
use crate::grasp_trial::GraspTrial;
use crate::object::SimObject;
use crate::palm_path::PalmPath;
use crate::pick_scene::PickScene;
use crate::plan::{
    plan_grasps, GraspPlan, PlanOptions, ProtocolLoads, SupportPlane, WorldFrame, DEFAULT_SQUEEZE,
};

/// Gap (m) between the resting object's bounding box and the table at the
/// start.
const REST_GAP: f64 = 1e-4;

/// The pick protocol's timing and distances (the close and the pushes are
/// the [`GraspConfig`]'s).
#[derive(Debug, Clone, PartialEq)]
pub struct PickProtocol {
    /// Time the object settles on the table before the approach (s, ≥ 0).
    pub settle_duration: f64,
    /// Distance of the pre-grasp from the planned palm pose, back along
    /// the palm normal (m, ≥ 0).
    pub approach_distance: f64,
    /// Time of the approach (s, > 0).
    pub approach_duration: f64,
    /// Height of the lift (m, ≥ 0).
    pub lift_height: f64,
    /// Time of the lift (s, > 0).
    pub lift_duration: f64,
    /// Time of the hold after the lift (s, ≥ 0).
    pub hold_duration: f64,
    /// Least height of the planned hand above the table (m, ≥ 0).
    pub clearance: f64,
}

impl Default for PickProtocol {
    /// 0.2 s settle; a 4 cm approach in 0.5 s; a 10 cm lift in 1 s; a 1 s
    /// hold; 2 mm clearance.
    fn default() -> Self {
        Self {
            settle_duration: 0.2,
            approach_distance: 0.04,
            approach_duration: 0.5,
            lift_height: 0.1,
            lift_duration: 1.0,
            hold_duration: 1.0,
            clearance: 0.002,
        }
    }
}

impl PickProtocol {
    fn check(&self) -> Result<()> {
        for (what, value, positive) in [
            ("settle duration", self.settle_duration, false),
            ("approach distance", self.approach_distance, false),
            ("approach duration", self.approach_duration, true),
            ("lift height", self.lift_height, false),
            ("lift duration", self.lift_duration, true),
            ("hold duration", self.hold_duration, false),
            ("table clearance", self.clearance, false),
        ] {
            let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
            if !ok {
                return Err(SimError::InvalidGrasp {
                    what: format!("pick {what}"),
                    reason: format!(
                        "{value} is not a finite value {}",
                        if positive { "> 0" } else { "≥ 0" }
                    ),
                });
            }
        }
        Ok(())
    }

    /// World time (s) at which the close starts: after the settle and the
    /// approach.
    pub fn close_start(&self) -> f64 {
        self.settle_duration + self.approach_duration
    }
}

/// A planned pick: the protocol's placement (the hand's open and closed
/// postures, its palm normal), the plan it came from and the trial's
/// start.
#[derive(Debug, Clone, PartialEq)]
pub struct PickPlan {
    /// The placement: the pre-shape open, the closed posture the plan's
    /// squeeze beyond its contacts.
    pub placement: GraspPlacement,
    /// The plan.
    pub plan: GraspPlan,
    /// The object at rest on the table, the palm at the grasp and its
    /// path.
    pub scene: PickScene,
}

/// The object's pose at rest on the table: upright (its own axes the
/// world's), its bounding box centred over the origin, REST_GAP above
/// z = 0.
pub fn rest_pose(object: &SimObject) -> Isometry3<f64> {
    let (centre, extent) = (object.local_centre(), object.local_extent());
    Isometry3::translation(-centre.x, -centre.y, 0.5 * extent.z - centre.z + REST_GAP)
}

/// The table under `object` at [`rest_pose`], in the object frame, as
/// the planner's support plane.
pub fn table_plane(object: &SimObject, protocol: &PickProtocol) -> SupportPlane {
    let (centre, extent) = (object.local_centre(), object.local_extent());
    SupportPlane {
        up: Vector3::z(),
        height: centre.z - 0.5 * extent.z - REST_GAP,
        clearance: protocol.clearance,
        approach: protocol.approach_distance,
    }
}

/// Plans a pick of `object` by `model` ([`plan_grasps`] with `options`,
/// the table of [`table_plane`] and, unless `options` has them, the
/// protocol's loads to rank the plans by: the weight m g and m g plus
/// each push of `config`) and sets up
/// its trial from the best plan; [`SimError::NoGrasp`] when no plan keeps
/// clear of the table.
pub fn plan_pick(
    model: &Model,
    object: &SimObject,
    options: &PlanOptions,
    protocol: &PickProtocol,
    config: &GraspConfig,
) -> Result<PickPlan> {
    protocol.check()?;
    let loads = ProtocolLoads {
        weight: config.gravity * object.mass,
        push: config.push_factor * object.mass,
        world: WorldFrame::Object,
    };
    let options = PlanOptions {
        support: Some(table_plane(object, protocol)),
        loads: options.loads.or(Some(loads)),
        ..options.clone()
    };
    let mut plans = plan_grasps(model, object, &options)?;
    let plan = plans.plans.swap_remove(0);
    pick_from_plan(model, object, plan, &rest_pose(object), protocol, config)
}

/// The pick of `object` resting at `rest` (world) by `plan`: the palm at
/// `rest · plan.palm_pose`, its pre-grasp back along the palm normal, the
/// lift against `config.gravity`.
pub fn pick_from_plan(
    model: &Model,
    object: &SimObject,
    plan: GraspPlan,
    rest: &Isometry3<f64>,
    protocol: &PickProtocol,
    config: &GraspConfig,
) -> Result<PickPlan> {
    protocol.check()?;
    let mut placement = plan.placement(model, object, DEFAULT_SQUEEZE)?;
    placement.open = plan.open.clone();
    let palm = rest * plan.palm_pose;
    let retreat = -(palm.rotation * placement.normal) * protocol.approach_distance;
    let up = -config
        .gravity
        .try_normalize(1e-12)
        .unwrap_or_else(|| -Vector3::z());
    let close_start = protocol.close_start();
    let path = PalmPath::new(
        &retreat,
        protocol.settle_duration,
        protocol.approach_duration,
        &(up * protocol.lift_height),
        close_start + config.close_duration,
        protocol.lift_duration,
    )?;
    Ok(PickPlan {
        placement,
        plan,
        scene: PickScene {
            palm,
            object: *rest,
            path,
        },
    })
}

/// `pick` with the object's rest pose moved by `shift` (world) and turned
/// by `yaw` (rad) about the vertical through its centre: a randomised
/// trial's start.
pub fn jittered(pick: &PickPlan, shift: &Vector3<f64>, yaw: f64) -> PickPlan {
    let mut jittered = pick.clone();
    let centre = pick.scene.object.translation.vector;
    jittered.scene.object = Translation3::from(centre + shift)
        * nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
        * Translation3::from(-centre)
        * pick.scene.object;
    jittered
}

/// Runs the pick protocol on `pick` with the ready-made law
/// `config.controller`.
pub fn run_pick(
    model: &Model,
    object: &SimObject,
    pick: &PickPlan,
    config: &GraspConfig,
    protocol: &PickProtocol,
) -> Result<GraspOutcome> {
    protocol.check()?;
    let trial = GraspTrial::picking(
        model,
        object,
        &pick.placement,
        &pick.scene,
        config,
        protocol.close_start(),
    )?;
    run_stages(trial, model, object, config, &stages(config, protocol))
}

/// Runs the pick protocol on `pick` with the caller's `law`.
pub fn run_pick_with_law(
    model: &Model,
    object: &SimObject,
    pick: &PickPlan,
    config: &GraspConfig,
    protocol: &PickProtocol,
    law: GraspLaw,
) -> Result<GraspOutcome> {
    protocol.check()?;
    let trial = GraspTrial::picking_with_law(
        model,
        object,
        &pick.placement,
        &pick.scene,
        config,
        protocol.close_start(),
        law,
    )?;
    run_stages(trial, model, object, config, &stages(config, protocol))
}

/// Approach, close, lift, hold and the six pushes; checked from the lift.
fn stages(config: &GraspConfig, protocol: &PickProtocol) -> Vec<Stage> {
    let dt = config.dt;
    [
        Stage::new(TrialPhase::Approach, protocol.close_start(), dt, false),
        Stage::new(TrialPhase::Close, config.close_duration, dt, false),
        Stage::new(TrialPhase::Lift, protocol.lift_duration, dt, true),
        Stage::new(TrialPhase::Hold, protocol.hold_duration, dt, true),
    ]
    .into_iter()
    .chain(Stage::pushes(config))
    .collect()
}
