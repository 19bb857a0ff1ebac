//! Verification of plans by simulated rollouts: the K best plans of
//! [`plan_grasps`] each run through the palm-up protocol ([`run_grasp_trial`])
//! once from their nominal placement (the object as planned, its nominal
//! mass and friction, no jitter) and [`PlanVerification::perturbations`]
//! times more from perturbed ones (the start shifted by up to ±3 mm along
//! the palm, turned by up to ±10° about its normal, mass and friction
//! scaled in [0.8, 1.2], as [`randomised_trial_from`] draws them, from the
//! verification's own [`PlanVerification::seed`]). A plan whose law runs
//! with its stiffness halved for a stable step is rolled out at two
//! squeezes: [`GraspPlan::protocol_squeeze`] (the configured stiffness's
//! pressing torque) and [`DEFAULT_SQUEEZE`] (a firm squeeze holds a long
//! tool by friction, and turns a ball where some fingers stop at their
//! limits and the thumb does not). The chosen plan and squeeze are the
//! ones held in the most rollouts, ties broken by the least mean of the
//! rollouts' largest displacements; when none holds, the best-ranked plan
//! is.
//!
//! Cost: K (1 + P) full protocol rollouts (twice as many with two squeezes) (close, hold and six pushes,
//! about 13 s of simulated time each at the default settings) on top of
//! the planning, which is what the force-closure and load scores alone
//! cannot see: how the closing law actually lands the fingers, how far the
//! object slips under the pushes, and whether a plan that holds nominally
//! still holds a little off its nominal start.

use hand_kinematics::Model;

use crate::error::{Result, SimError};
use crate::grasp::{run_grasp_trial, GraspConfig, GraspOutcome, GraspPlacement};
use crate::grasp_bench::randomised_trial_from;
use crate::grasp_config::check_config;
use crate::object::SimObject;
use crate::plan::{plan_grasps, GraspPlan, PlanOptions, DEFAULT_SQUEEZE};

/// The default seed of the perturbed rollouts (distinct from the benches'
/// default trial seed, 2026, so that a bench's trials are not the ones its
/// plan was chosen on).
pub const DEFAULT_VERIFICATION_SEED: u64 = 0x0005_EED0_F1A7;

/// How [`verified_placement`] verifies the plans.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanVerification {
    /// Plans rolled out, best-ranked first (K ≥ 1); the planner is asked
    /// for at least K.
    pub candidates: usize,
    /// The protocol each rollout runs (its controller and phases).
    pub protocol: GraspConfig,
    /// Perturbed rollouts of each plan besides its nominal one (P ≥ 0).
    pub perturbations: usize,
    /// Seed of the perturbations.
    pub seed: u64,
}

impl PlanVerification {
    /// K nominal rollouts under `protocol`, no perturbed ones.
    pub fn new(candidates: usize, protocol: GraspConfig) -> Self {
        Self {
            candidates,
            protocol,
            perturbations: 0,
            seed: DEFAULT_VERIFICATION_SEED,
        }
    }

    /// The same with `perturbations` perturbed rollouts of each plan drawn
    /// from `seed`.
    pub fn with_perturbations(mut self, perturbations: usize, seed: u64) -> Self {
        self.perturbations = perturbations;
        self.seed = seed;
        self
    }
}

/// The rollouts of one plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Rollout {
    /// The plan's rank among the planner's plans (0 = best ε or load score).
    pub rank: usize,
    /// The squeeze (rad, or m) of the placement rolled out: the plan's
    /// [`GraspPlan::protocol_squeeze`], or [`DEFAULT_SQUEEZE`] when that is
    /// wider (each is rolled out).
    pub squeeze: f64,
    /// Whether the object was held through the pushes in the nominal
    /// rollout; a start that overlaps the hand or a simulation that blew up
    /// is not held.
    pub held: bool,
    /// Largest displacement through the pushes in the nominal rollout (m;
    /// infinite when the rollout stopped with an error).
    pub displacement: f64,
    /// Perturbed rollouts in which the object was held (of
    /// [`PlanVerification::perturbations`]).
    pub perturbed_held: usize,
    /// Mean of the largest displacements over every rollout of the plan,
    /// nominal and perturbed (m; infinite when one stopped with an error).
    pub mean_displacement: f64,
}

impl Rollout {
    /// Rollouts held, nominal and perturbed.
    pub fn held_count(&self) -> usize {
        self.held as usize + self.perturbed_held
    }
}

/// The verified choice: its placement and plan, and every rollout.
#[derive(Debug, Clone, PartialEq)]
pub struct VerifiedPlan {
    /// The protocol's placement of the chosen plan, at the chosen rollout's
    /// squeeze.
    pub placement: GraspPlacement,
    /// The chosen plan.
    pub plan: GraspPlan,
    /// The rollouts, by rank (two for a plan whose
    /// [`GraspPlan::protocol_squeeze`] is wider than [`DEFAULT_SQUEEZE`]).
    pub rollouts: Vec<Rollout>,
    /// The chosen rollout, an index into `rollouts` (its `rank` is the
    /// chosen plan's).
    pub chosen: usize,
}

/// Held and largest displacement of one rollout; an overlapping start or a
/// blown-up simulation is not held, its displacement infinite.
fn rollout_result(outcome: Result<GraspOutcome>) -> Result<(bool, f64)> {
    match outcome {
        Ok(outcome) => Ok((outcome.held, outcome.displacement)),
        Err(SimError::InvalidGrasp { .. } | SimError::BlewUp { .. }) => Ok((false, f64::INFINITY)),
        Err(e) => Err(e),
    }
}

/// The plans of [`plan_grasps`] (at least `verification.candidates` asked
/// for), the first K rolled out under `verification.protocol` (see the
/// module), and the one held in the most rollouts with the least mean
/// displacement; [`SimError::NoGrasp`] when there is no plan.
pub fn verified_placement(
    model: &Model,
    object: &SimObject,
    options: &PlanOptions,
    verification: &PlanVerification,
) -> Result<VerifiedPlan> {
    if verification.candidates == 0 {
        return Err(SimError::InvalidGrasp {
            what: "plan verification candidates".into(),
            reason: "0 is below 1".into(),
        });
    }
    check_config(&verification.protocol)?;
    let protocol = GraspConfig {
        record_every: usize::MAX,
        ..verification.protocol.clone()
    };
    let options = PlanOptions {
        count: options.count.max(verification.candidates),
        ..options.clone()
    };
    let mut plans = plan_grasps(model, object, &options)?.plans;
    let mut rollouts = Vec::new();
    let mut placements = Vec::new();
    for (rank, plan) in plans.iter().enumerate().take(verification.candidates) {
        let pressing = plan.protocol_squeeze(model, object, &protocol)?;
        let squeezes = if pressing > DEFAULT_SQUEEZE {
            vec![pressing, DEFAULT_SQUEEZE]
        } else {
            vec![DEFAULT_SQUEEZE]
        };
        for squeeze in squeezes {
            let placement = plan.placement(model, object, squeeze)?;
            let (held, displacement) =
                rollout_result(run_grasp_trial(model, object, &placement, &protocol))?;
            let mut perturbed_held = 0;
            let mut total = displacement;
            for index in 0..verification.perturbations {
                let outcome = randomised_trial_from(
                    model,
                    object,
                    &placement,
                    &protocol,
                    verification.seed,
                    index,
                );
                let (held, displacement) = rollout_result(outcome)?;
                perturbed_held += held as usize;
                total += displacement;
            }
            rollouts.push(Rollout {
                rank,
                squeeze,
                held,
                displacement,
                perturbed_held,
                mean_displacement: total / (1 + verification.perturbations) as f64,
            });
            placements.push(placement);
        }
    }
    let best = rollouts
        .iter()
        .enumerate()
        .filter(|(_, r)| r.held_count() > 0)
        .min_by(|(_, a), (_, b)| {
            b.held_count()
                .cmp(&a.held_count())
                .then(a.mean_displacement.total_cmp(&b.mean_displacement))
        })
        .map_or(0, |(i, _)| i);
    let rank = rollouts[best].rank;
    Ok(VerifiedPlan {
        placement: placements.swap_remove(best),
        plan: plans.swap_remove(rank),
        rollouts,
        chosen: best,
    })
}
