//! `dexhand grasp-plan MODEL --object SPEC [--n K] [--json]`: the K best
//! grasps of an object by a hand from [`hand_sim::plan`] (palm pose in the
//! object frame, posture, contacts, force closure and Ferrari–Canny ε),
//! as a summary or as JSON; `--verify K` rolls the K best out once each
//! through the grasp protocol (`--controller`, …) from their nominal
//! placements (`--perturb P`: and P times each from perturbed ones) and
//! puts the one held most often, then with the least displacement, first
//! ([`hand_sim::plan::plan_report`]); `--rank-by-load` ranks the
//! plans by the protocol's loads they resist.

use std::io::Write;

use clap::Args;
use hand_sim::plan::{
    plan_report, PlanOptions, PlanVerification, ProtocolLoads, DEFAULT_VERIFICATION_SEED,
};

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
    let mut options = PlanOptions::default();
    options.count = args.count;
    options.seed = args.seed;
    options.loads = args
        .rank_by_load
        .then(|| ProtocolLoads::palm_up(&object, &protocol));
    if args.verify == Some(0) {
        return Err(CliError::argument("--verify", "must be ≥ 1"));
    }
    let verification = args.verify.map(|k| {
        PlanVerification::new(k, protocol)
            .with_perturbations(args.perturb, DEFAULT_VERIFICATION_SEED)
    });
    let report = plan_report(&model, &object, &options, verification.as_ref())?;
    if args.json {
        crate::output::print_json(out, &report)?;
    } else {
        write!(out, "{report}")?;
    }
    Ok(())
}
