//! `dexhand grasp-plan MODEL --object SPEC [--n K] [--json]`: the K best
//! grasps of an object by a hand from [`hand_sim::plan`] (palm pose in the
//! object frame, posture, contacts, force closure and Ferrari–Canny ε),
//! as a summary or as JSON; `--verify K` rolls the K best out once each
//! through the grasp protocol (`--controller`, …) from their nominal
//! placements (`--perturb P`: and P times each from perturbed ones) and
//! puts the one held most often, then with the least displacement, first
//! ([`hand_sim::plan::verified_placement`]); `--rank-by-load` ranks the
//! plans by the protocol's loads they resist.

use std::io::Write;
use std::time::Instant;

use clap::Args;
use hand_sim::plan::{
    plan_grasps, verified_placement, GraspPlan, GraspPlans, PlanOptions, PlanVerification,
    ProtocolLoads, Rollout, DEFAULT_VERIFICATION_SEED,
};
use serde_json::json;

use crate::commands::grasp::{load_object, ProtocolArgs};
use crate::commands::load_model_with;
use crate::error::{CliError, CliResult};

/// Arguments of `dexhand grasp-plan`.
#[derive(Debug, Args)]
pub struct GraspPlanArgs {
    /// Built-in model name, D-H hand file (.toml/.json) or .urdf.
    pub model: String,
    /// Fingertip overrides and mesh strictness.
    #[command(flatten)]
    pub model_options: crate::commands::ModelOptions,
    /// The object, as for `dexhand grasp` (a spec such as
    /// `box:x=80mm,y=30mm,z=20mm,m=300g`, a built-in name or a mesh).
    #[arg(long)]
    pub object: String,
    /// Plans to return, best ε first.
    #[arg(long = "n", default_value_t = 5)]
    pub count: usize,
    /// Seed of the sampled approach directions.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Roll the K best plans out through the protocol (K extra protocol
    /// runs) and put the one that holds with the least displacement first.
    #[arg(long, value_name = "K")]
    pub verify: Option<usize>,
    /// With `--verify`: also roll each plan out P times from perturbed
    /// starts (a bench's jitter, the verifier's own seed) and put the plan
    /// held most often first.
    #[arg(long, value_name = "P", default_value_t = 0, requires = "verify")]
    pub perturb: usize,
    /// Rank the plans by the least of the palm-up protocol's loads (weight
    /// and pushes, `--controller`'s settings) they resist instead of by ε.
    #[arg(long)]
    pub rank_by_load: bool,
    /// The protocol of `--verify`'s rollouts.
    #[command(flatten)]
    pub protocol: ProtocolArgs,
    /// Print the plans as JSON instead of a summary.
    #[arg(long)]
    pub json: bool,
}

/// Runs `dexhand grasp-plan`.
pub fn run(args: &GraspPlanArgs, out: &mut dyn Write) -> CliResult<()> {
    if args.count == 0 {
        return Err(CliError::argument("--n", "must be ≥ 1"));
    }
    let model = load_model_with(&args.model, &args.model_options)?;
    let object = load_object(&args.object, &args.model_options)?;
    let protocol = args.protocol.config()?;
    let options = PlanOptions {
        count: args.count,
        seed: args.seed,
        loads: args
            .rank_by_load
            .then(|| ProtocolLoads::palm_up(&object, &protocol)),
        ..PlanOptions::default()
    };
    let start = Instant::now();
    let mut plans = plan_grasps(&model, &object, &options)?;
    let mut rollouts = Vec::new();
    if let Some(k) = args.verify {
        if k == 0 {
            return Err(CliError::argument("--verify", "must be ≥ 1"));
        }
        let verification = PlanVerification::new(k, protocol)
            .with_perturbations(args.perturb, DEFAULT_VERIFICATION_SEED);
        let verified = verified_placement(&model, &object, &options, &verification)?;
        rollouts = verified.rollouts;
        // The verified choice first, the others in their ranked order.
        plans.plans.retain(|p| *p != verified.plan);
        plans.plans.insert(0, verified.plan);
        plans.plans.truncate(args.count);
    }
    let seconds = start.elapsed().as_secs_f64();
    if args.json {
        let value = json!({
            "model": model.name,
            "object": object.name,
            "candidates": plans.candidates,
            "closed": plans.closed,
            "scored": plans.scored,
            "unscorable": plans.unscorable,
            "plans": plans.plans.iter().map(|p| plan_json(&model, p)).collect::<Vec<_>>(),
            "rollouts": rollouts.iter().map(|r| json!({
                "rank": r.rank,
                "squeeze": r.squeeze,
                "held": r.held,
                "displacement": if r.displacement.is_finite() { json!(r.displacement) } else { json!(null) },
                "perturbed_held": r.perturbed_held,
                "mean_displacement": if r.mean_displacement.is_finite() { json!(r.mean_displacement) } else { json!(null) },
            })).collect::<Vec<_>>(),
        });
        crate::output::print_json(out, &value)?;
    } else {
        write_summary(out, &model.name, &object.name, &plans, seconds)?;
        write_rollouts(out, &rollouts)?;
    }
    Ok(())
}

/// One plan as JSON: the palm pose (position in m, unit quaternion
/// w, x, y, z) in the object frame, postures, contacts, ε.
fn plan_json(model: &hand_kinematics::Model, plan: &GraspPlan) -> serde_json::Value {
    let r = plan.palm_pose.rotation;
    json!({
        "kind": plan.kind.name(),
        "fingers": plan.fingers,
        "fingers_in_contact": plan.fingers_in_contact,
        "force_closure": plan.force_closure,
        "epsilon": plan.epsilon,
        "mu": plan.quality_options.mu,
        "torque_scale": plan.quality_options.torque_scale,
        "palm_position": plan.palm_pose.translation.vector.as_slice(),
        "palm_quaternion_wxyz": [r.w, r.i, r.j, r.k],
        "coordinates": model.coordinates().iter().map(|c| c.name.clone()).collect::<Vec<_>>(),
        "open": plan.open,
        "q": plan.q,
        "contacts": plan.contacts.iter().map(|c| json!({
            "link": c.link,
            "finger": c.finger,
            "point": c.point.as_slice(),
            "normal": c.normal.as_slice(),
            "distance": c.distance,
        })).collect::<Vec<_>>(),
    })
}

fn write_summary(
    out: &mut dyn Write,
    model: &str,
    object: &str,
    plans: &GraspPlans,
    seconds: f64,
) -> CliResult<()> {
    writeln!(
        out,
        "{model} grasping {object}: {} plan(s) from {} candidates ({} closed onto 3+ contacts, {} scored) in {:.3} s",
        plans.plans.len(),
        plans.candidates,
        plans.closed,
        plans.scored,
        seconds
    )?;
    for (k, p) in plans.plans.iter().enumerate() {
        let t = p.palm_pose.translation.vector * 1e3;
        let (roll, pitch, yaw) = p.palm_pose.rotation.euler_angles();
        writeln!(
            out,
            "  #{k} {:<9} ε = {:.4}  {} contacts, fingers {}",
            p.kind.name(),
            p.epsilon,
            p.contacts.len(),
            p.fingers_in_contact.join(" ")
        )?;
        writeln!(
            out,
            "     palm at ({:.1}, {:.1}, {:.1}) mm, rpy ({:.1}, {:.1}, {:.1})° in the object frame",
            t.x,
            t.y,
            t.z,
            roll.to_degrees(),
            pitch.to_degrees(),
            yaw.to_degrees()
        )?;
        let q: Vec<String> = p.q.iter().map(|v| format!("{v:.3}")).collect();
        writeln!(out, "     q = [{}]", q.join(", "))?;
    }
    Ok(())
}

/// The rollouts of `--verify`, by the planner's rank.
fn write_rollouts(out: &mut dyn Write, rollouts: &[Rollout]) -> CliResult<()> {
    if rollouts.is_empty() {
        return Ok(());
    }
    writeln!(
        out,
        "  rollouts (planner's rank, squeeze: nominal held, largest displacement; perturbed held, mean displacement):"
    )?;
    for r in rollouts {
        writeln!(
            out,
            "     #{} {:.2}: {}, {:.1} mm; {} perturbed held, {:.1} mm",
            r.rank,
            r.squeeze,
            if r.held { "held" } else { "lost" },
            1e3 * r.displacement,
            r.perturbed_held,
            1e3 * r.mean_displacement
        )?;
    }
    Ok(())
}
