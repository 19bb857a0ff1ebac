//! Randomised grasp trials: the protocol of [`crate::grasp`] repeated with
//! the object's start pose, mass and friction perturbed, giving a success
//! rate per object (paper 003's Table 3 reports one per object).
//!
//! Each trial shifts the object by up to ±3 mm along the palm's distal and
//! lateral axes and turns it by up to ±10° about the palm normal, and
//! scales its mass and friction by independent uniform factors in
//! [0.8, 1.2]; trials are seeded, so a bench is reproducible.

use hand_kinematics::Model;
use nalgebra::{Translation3, Unit, UnitQuaternion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::error::{Result, SimError};
use crate::finger_motors::FingerMotors;
use crate::grasp::{run_grasp_trial, GraspConfig, GraspController, GraspOutcome, GraspPlacement};
use crate::grasp_config::check_config;
use crate::object::SimObject;
use crate::pick::{jittered, plan_pick, run_pick, PickPlan, PickProtocol};
use crate::plan::PlanOptions;

/// Largest start shift along the palm (m).
pub const POSITION_JITTER: f64 = 0.003;
/// Largest start turn about the palm normal (degrees).
pub const YAW_JITTER_DEG: f64 = 10.0;
/// Largest relative change of mass and friction.
pub const PARAMETER_JITTER: f64 = 0.2;

/// The success of one object over its trials.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObjectSuccess {
    /// The object's name.
    pub object: String,
    /// Trials run.
    pub trials: usize,
    /// Trials in which the grasp held.
    pub held: usize,
    /// held / trials.
    pub rate: f64,
    /// The rate paper 003 reports for the object, if it is one of Table 3's.
    pub paper_rate: Option<f64>,
    /// Mean largest displacement during the pushes over the trials that
    /// ran to the end (m).
    pub mean_displacement: f64,
    /// The first failing push of each failed trial (`+x`, …,
    /// `penetration`, or `error`).
    pub failures: Vec<String>,
    /// Trials that could not run to the end: a start pose overlapping the
    /// hand, or a simulation that blew up (counted as not held).
    pub errors: usize,
    /// The first such error's message.
    pub first_error: Option<String>,
}

/// One randomised trial `index` of `object` in `model` (seeded by `seed`
/// and the index); samples are not recorded beyond the last step.
pub fn randomised_trial(
    model: &Model,
    object: &SimObject,
    config: &GraspConfig,
    seed: u64,
    index: usize,
) -> Result<GraspOutcome> {
    let placement = GraspPlacement::new(model, object)?;
    randomised_trial_from(model, object, &placement, config, seed, index)
}

/// One randomised trial `index` of `object` from `placement` (the object's
/// nominal start in the palm frame), jittered as [`randomised_trial`]
/// jitters the default placement.
pub fn randomised_trial_from(
    model: &Model,
    object: &SimObject,
    placement: &GraspPlacement,
    config: &GraspConfig,
    seed: u64,
    index: usize,
) -> Result<GraspOutcome> {
    let mut rng = trial_rng(seed, index);
    let jittered = jittered_parameters(object, &mut rng);
    jittered_trial(model, &jittered, placement.clone(), config, &mut rng)
}

/// The random numbers of trial `index` of a bench seeded by `seed`.
fn trial_rng(seed: u64, index: usize) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed ^ (index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15))
}

/// `object` with its mass and friction scaled by independent factors in
/// [1 − PARAMETER_JITTER, 1 + PARAMETER_JITTER].
fn jittered_parameters(object: &SimObject, rng: &mut ChaCha8Rng) -> SimObject {
    let mut jittered = object.clone();
    let mut factor = || 1.0 + rng.random_range(-PARAMETER_JITTER..=PARAMETER_JITTER);
    jittered.mass *= factor();
    jittered.friction *= factor();
    jittered
}

/// The start pose of `placement` shifted and turned by `rng`, then the
/// protocol.
fn jittered_trial(
    model: &Model,
    jittered: &SimObject,
    mut placement: GraspPlacement,
    config: &GraspConfig,
    rng: &mut ChaCha8Rng,
) -> Result<GraspOutcome> {
    let lateral = placement.normal.cross(&placement.distal);
    let shift = placement.distal * rng.random_range(-POSITION_JITTER..=POSITION_JITTER)
        + lateral * rng.random_range(-POSITION_JITTER..=POSITION_JITTER);
    let yaw = UnitQuaternion::from_axis_angle(
        &Unit::new_normalize(placement.normal),
        rng.random_range(-YAW_JITTER_DEG..=YAW_JITTER_DEG)
            .to_radians(),
    );
    let centre = placement.object_pose.translation.vector;
    placement.object_pose = Translation3::from(centre + shift)
        * yaw
        * Translation3::from(-centre)
        * placement.object_pose;
    run_grasp_trial(model, jittered, &placement, config)
}

/// Runs `trials` randomised trials of each object, calling `progress`
/// after each trial with (trials done, trials in all). A bad configuration
/// (or, under `CurrentFeedback`, finger motors that cannot be built for
/// the hand) is an error before any trial, not a failed trial.
pub fn grasp_bench(
    model: &Model,
    objects: &[SimObject],
    trials: usize,
    config: &GraspConfig,
    seed: u64,
    progress: impl FnMut(usize, usize),
) -> Result<Vec<ObjectSuccess>> {
    grasp_bench_with(model, objects, trials, config, seed, None, progress)
}

/// Where a bench's trials start: per object, the nominal placement (a
/// planned one) or the error that stops every trial of that object (such
/// as [`SimError::NoGrasp`]).
pub type StartPlacement<'a> = &'a dyn Fn(&SimObject) -> Result<GraspPlacement>;

/// [`grasp_bench`] with the trials of each object starting, jittered, from
/// `start(object)` ([`randomised_trial_from`]) instead of the default
/// placement when `start` is given; an error of `start` fails every trial
/// of that object with its message.
pub fn grasp_bench_with(
    model: &Model,
    objects: &[SimObject],
    trials: usize,
    config: &GraspConfig,
    seed: u64,
    start: Option<StartPlacement>,
    progress: impl FnMut(usize, usize),
) -> Result<Vec<ObjectSuccess>> {
    check_config(config)?;
    if config.controller == GraspController::CurrentFeedback {
        if let Some(object) = objects.first() {
            let placement = GraspPlacement::new(model, object)?;
            FingerMotors::new(model, &placement, config.target_force, config.dt)?;
        }
    }
    let config = GraspConfig {
        record_every: usize::MAX,
        ..config.clone()
    };
    let mut placement = None;
    bench_objects(objects, trials, progress, |object, index| {
        if index == 0 {
            placement = start.map(|start| start(object));
        }
        match &placement {
            None => randomised_trial(model, object, &config, seed, index),
            Some(Ok(placement)) => {
                randomised_trial_from(model, object, placement, &config, seed, index)
            }
            Some(Err(e)) => Err(SimError::InvalidGrasp {
                what: format!("the planned start of `{}`", object.name),
                reason: e.to_string(),
            }),
        }
    })
}

/// [`grasp_bench`] under the pick protocol ([`crate::pick`]): each object
/// planned once on the table ([`plan_pick`] with `options`), then
/// `trials` trials with its mass and friction scaled as in
/// [`randomised_trial`] and its rest pose shifted by up to ±3 mm along x and
/// y and turned by up to ±10° about the vertical; an object without a plan
/// fails every trial with the planner's message.
#[allow(clippy::too_many_arguments)]
pub fn pick_bench(
    model: &Model,
    objects: &[SimObject],
    trials: usize,
    config: &GraspConfig,
    protocol: &PickProtocol,
    options: &PlanOptions,
    seed: u64,
    progress: impl FnMut(usize, usize),
) -> Result<Vec<ObjectSuccess>> {
    check_config(config)?;
    let config = GraspConfig {
        record_every: usize::MAX,
        ..config.clone()
    };
    let mut pick = None;
    bench_objects(objects, trials, progress, |object, index| {
        if index == 0 {
            pick = None;
        }
        let planned =
            pick.get_or_insert_with(|| plan_pick(model, object, options, protocol, &config));
        let nominal = match planned {
            Ok(pick) => pick,
            Err(e) => {
                return Err(SimError::InvalidGrasp {
                    what: format!("the planned pick of `{}`", object.name),
                    reason: e.to_string(),
                })
            }
        };
        randomised_pick(model, object, nominal, &config, protocol, seed, index)
    })
}

/// One randomised pick trial `index` (seeded by `seed` and the index) of
/// `object` from the planned `pick`: its mass and friction scaled as in
/// [`randomised_trial`], its rest pose shifted by up to ±3 mm along x and y
/// and turned by up to ±10° about the vertical, as [`pick_bench`] runs it.
pub fn randomised_pick(
    model: &Model,
    object: &SimObject,
    pick: &PickPlan,
    config: &GraspConfig,
    protocol: &PickProtocol,
    seed: u64,
    index: usize,
) -> Result<GraspOutcome> {
    let mut rng = trial_rng(seed, index);
    let jittered_object = jittered_parameters(object, &mut rng);
    let mut shift = || rng.random_range(-POSITION_JITTER..=POSITION_JITTER);
    let offset = nalgebra::Vector3::new(shift(), shift(), 0.0);
    let yaw = rng
        .random_range(-YAW_JITTER_DEG..=YAW_JITTER_DEG)
        .to_radians();
    let start = jittered(pick, &offset, yaw);
    run_pick(model, &jittered_object, &start, config, protocol)
}

/// `trials` trials of each object by `trial(object, index)`, counted into
/// their success rates; a trial whose start overlaps the hand or whose
/// simulation blows up is a failed trial (the first such error kept),
/// any other error stops the bench.
fn bench_objects(
    objects: &[SimObject],
    trials: usize,
    mut progress: impl FnMut(usize, usize),
    mut trial: impl FnMut(&SimObject, usize) -> Result<GraspOutcome>,
) -> Result<Vec<ObjectSuccess>> {
    let total = trials * objects.len();
    let mut done = 0;
    let mut results = Vec::with_capacity(objects.len());
    for object in objects {
        let mut held = 0;
        let mut displacement = 0.0;
        let mut failures = Vec::new();
        let mut first_error = None;
        let mut errors = 0;
        for index in 0..trials {
            match trial(object, index) {
                Ok(outcome) => {
                    held += outcome.held as usize;
                    displacement += outcome.displacement;
                    if !outcome.held {
                        failures.push(
                            outcome
                                .failed_push
                                .clone()
                                .unwrap_or_else(|| "penetration".into()),
                        );
                    }
                }
                Err(e @ (SimError::InvalidGrasp { .. } | SimError::BlewUp { .. })) => {
                    errors += 1;
                    failures.push("error".into());
                    first_error.get_or_insert_with(|| e.to_string());
                }
                Err(e) => return Err(e),
            }
            done += 1;
            progress(done, total);
        }
        results.push(ObjectSuccess {
            object: object.name.clone(),
            trials,
            held,
            rate: held as f64 / trials.max(1) as f64,
            paper_rate: crate::builtin_objects::TABLE3
                .iter()
                .find(|(name, _)| *name == object.name)
                .map(|(_, rate)| *rate),
            mean_displacement: displacement / (trials - errors).max(1) as f64,
            failures,
            errors,
            first_error,
        });
    }
    Ok(results)
}
