//! Verification of plans by simulated rollouts: the K best plans of
//! [`plan_grasps`] each run once through the palm-up protocol
//! ([`run_grasp`]) from their nominal placement (the object as planned, its
//! nominal mass and friction, no jitter), and the one that holds with the
//! least displacement through the pushes is chosen; when none holds, the
//! best-ranked plan is.
//!
//! Cost: K full protocol rollouts (close, hold and six pushes, about 13 s
//! of simulated time each at the default settings) on top of the planning,
//! which is what the force-closure and load scores alone cannot see: how
//! the closing law actually lands the fingers and how far the object
//! slips under the pushes.

use hand_kinematics::Model;

use crate::error::{Result, SimError};
use crate::grasp::{run_grasp, GraspConfig, GraspPlacement};
use crate::grasp_config::check_config;
use crate::object::SimObject;
use crate::plan::{plan_grasps, GraspPlan, PlanOptions, DEFAULT_SQUEEZE};

/// How [`verified_placement`] verifies the plans.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanVerification {
    /// Plans rolled out, best-ranked first (K ≥ 1); the planner is asked
    /// for at least K.
    pub candidates: usize,
    /// The protocol each rollout runs (its controller and phases).
    pub protocol: GraspConfig,
}

impl PlanVerification {
    /// K rollouts under `protocol`.
    pub fn new(candidates: usize, protocol: GraspConfig) -> Self {
        Self {
            candidates,
            protocol,
        }
    }
}

/// The nominal rollout of one plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Rollout {
    /// The plan's rank among the planner's plans (0 = best ε or load score).
    pub rank: usize,
    /// Whether the object was held through the pushes; a start that
    /// overlaps the hand or a simulation that blew up is not held.
    pub held: bool,
    /// Largest displacement through the pushes (m; infinite when the
    /// rollout stopped with an error).
    pub displacement: f64,
}

/// The verified choice: its placement and plan, and every rollout.
#[derive(Debug, Clone, PartialEq)]
pub struct VerifiedPlan {
    /// The protocol's placement of the chosen plan (squeeze
    /// [`DEFAULT_SQUEEZE`]).
    pub placement: GraspPlacement,
    /// The chosen plan.
    pub plan: GraspPlan,
    /// The rollouts, by rank.
    pub rollouts: Vec<Rollout>,
    /// The rank of the chosen plan.
    pub chosen: usize,
}

/// The plans of [`plan_grasps`] (at least `verification.candidates` asked
/// for), the first K rolled out under `verification.protocol` from their
/// nominal placements, and the one that holds with the least displacement
/// (see the module); [`SimError::NoGrasp`] when there is no plan.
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
        let placement = plan.placement(model, object, DEFAULT_SQUEEZE)?;
        let (held, displacement) = match run_grasp(model, object, &placement, &protocol) {
            Ok(outcome) => (outcome.held, outcome.displacement),
            Err(SimError::InvalidGrasp { .. } | SimError::BlewUp { .. }) => (false, f64::INFINITY),
            Err(e) => return Err(e),
        };
        rollouts.push(Rollout {
            rank,
            held,
            displacement,
        });
        placements.push(placement);
    }
    let chosen = rollouts
        .iter()
        .filter(|r| r.held)
        .min_by(|a, b| a.displacement.total_cmp(&b.displacement))
        .map_or(0, |r| r.rank);
    Ok(VerifiedPlan {
        placement: placements.swap_remove(chosen),
        plan: plans.swap_remove(chosen),
        rollouts,
        chosen,
    })
}
