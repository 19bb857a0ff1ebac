//! Paper 003's Table 3 bench: randomised grasp trials of each object
//! (hand-sim's [`grasp_bench_with`] and [`pick_bench`]: start pose, mass
//! and friction perturbed), the success rate of each beside the rate the
//! paper reports. The objects are Table 3's five and paper 000's card and
//! cup ([`table3_objects`]); each object's trials start from the default
//! placement in the upturned palm, from its best grasp plan (optionally
//! verified by rollouts and ranked by the loads it resists), or under the
//! pick protocol from the table.
//!
//! ```no_run
//! use hand_experiments::grasp_bench::{run_grasp_bench, table3_objects, GraspBenchConfig};
//! let hand = hand_kinematics::builtin::modular_hand()?;
//! let report = run_grasp_bench(&hand, &table3_objects(), &GraspBenchConfig::default(), |_, _| {})?;
//! println!("{report}");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod report;

use hand_kinematics::Model;
use hand_sim::grasp::GraspConfig;
use hand_sim::grasp_bench::{grasp_bench_with, pick_bench, StartPlacement};
use hand_sim::pick::PickProtocol;
use hand_sim::plan::{
    planned_placement, verified_placement, PlanOptions, PlanVerification, ProtocolLoads,
    DEFAULT_VERIFICATION_SEED,
};
use hand_sim::{builtin_objects, SimError, SimObject};

use crate::error::{ExperimentError, Result};
pub use report::GraspBenchReport;

/// Where each object's trials start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum BenchStart {
    /// The object dropped into the upturned palm, jittered.
    #[default]
    PalmUp,
    /// The object's best grasp plan, jittered as the default start is.
    Planned {
        /// Roll the K best plans out once each through the protocol and
        /// start from the one held most often with the least displacement.
        verify: Option<usize>,
        /// With `verify`: also roll each plan out P times from perturbed
        /// starts (the verifier's own seed).
        perturb: usize,
        /// Rank the plans by the least of the protocol's loads they
        /// resist instead of by ε.
        rank_by_load: bool,
    },
    /// The pick protocol: each object planned once on the table, then
    /// picked with its rest pose jittered.
    Pick,
}

/// The bench's settings.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct GraspBenchConfig {
    /// Randomised trials per object (≥ 1).
    pub trials: usize,
    /// Seed of the randomised trials.
    pub seed: u64,
    /// The closing law and the protocol's phases.
    pub grasp: GraspConfig,
    /// Where each object's trials start.
    pub start: BenchStart,
}

impl Default for GraspBenchConfig {
    /// 10 trials per object, seed 2026, the default protocol from the
    /// palm-up start.
    fn default() -> Self {
        Self {
            trials: 10,
            seed: 2026,
            grasp: GraspConfig::default(),
            start: BenchStart::PalmUp,
        }
    }
}

/// Table 3's five objects of paper 003 and paper 000's card and cup, in
/// that order (hand-sim's built-in objects).
pub fn table3_objects() -> Vec<SimObject> {
    builtin_objects::NAMES
        .iter()
        .filter_map(|name| builtin_objects::by_name(name))
        .collect()
}

/// Runs `config.trials` randomised trials of each of `objects` by `model`,
/// calling `progress` after each with (trials done, trials in all). Errors:
/// [`ExperimentError::Input`] about `trials` or `verify` when it is 0,
/// [`ExperimentError::Sim`] for a configuration or hand the protocol
/// refuses.
pub fn run_grasp_bench(
    model: &Model,
    objects: &[SimObject],
    config: &GraspBenchConfig,
    progress: impl FnMut(usize, usize),
) -> Result<GraspBenchReport> {
    if config.trials == 0 {
        return Err(ExperimentError::input_error("trials", "must be ≥ 1"));
    }
    let sim = |source: SimError| ExperimentError::Sim {
        input: "grasp",
        source: Box::new(source),
    };
    let grasp = &config.grasp;
    let objects_held = match config.start {
        BenchStart::Pick => pick_bench(
            model,
            objects,
            config.trials,
            grasp,
            &PickProtocol::default(),
            &PlanOptions::default(),
            config.seed,
            progress,
        ),
        BenchStart::PalmUp => grasp_bench_with(
            model,
            objects,
            config.trials,
            grasp,
            config.seed,
            None,
            progress,
        ),
        BenchStart::Planned {
            verify,
            perturb,
            rank_by_load,
        } => {
            if verify == Some(0) {
                return Err(ExperimentError::input_error("verify", "must be ≥ 1"));
            }
            let verification = verify.map(|k| {
                PlanVerification::new(k, grasp.clone())
                    .with_perturbations(perturb, DEFAULT_VERIFICATION_SEED)
            });
            let planned = |object: &SimObject| {
                let options = {
                    let mut c = PlanOptions::default();
                    c.loads = rank_by_load.then(|| ProtocolLoads::palm_up(object, grasp));
                    c
                };
                match &verification {
                    Some(v) => verified_placement(model, object, &options, v).map(|v| v.placement),
                    None => planned_placement(model, object, &options).map(|(p, _)| p),
                }
            };
            let start: StartPlacement = &planned;
            grasp_bench_with(
                model,
                objects,
                config.trials,
                grasp,
                config.seed,
                Some(start),
                progress,
            )
        }
    }
    .map_err(sim)?;
    Ok(GraspBenchReport {
        model: model.name.clone(),
        controller: grasp.controller.name().to_string(),
        start: config.start,
        trials: config.trials,
        objects: objects_held,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_objects_are_table_3s_then_the_card_and_the_cup() {
        let names: Vec<String> = table3_objects()
            .iter()
            .map(|o| o.name().to_string())
            .collect();
        let table3: Vec<&str> = builtin_objects::TABLE3.iter().map(|(n, _)| *n).collect();
        assert_eq!(names[..5], table3[..]);
        assert_eq!(names[5..], ["card", "cup"]);
    }

    #[test]
    fn no_trials_and_no_verified_plans_are_errors_naming_the_field() {
        let hand = hand_kinematics::builtin::seed_hand().unwrap();
        let mut config = GraspBenchConfig {
            trials: 0,
            ..GraspBenchConfig::default()
        };
        let e = run_grasp_bench(&hand, &table3_objects(), &config, |_, _| {}).unwrap_err();
        assert_eq!(e.input(), "trials");
        config.trials = 1;
        config.start = BenchStart::Planned {
            verify: Some(0),
            perturb: 0,
            rank_by_load: false,
        };
        let e = run_grasp_bench(&hand, &table3_objects(), &config, |_, _| {}).unwrap_err();
        assert_eq!(e.input(), "verify");
    }
}
