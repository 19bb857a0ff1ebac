//! `dexhand grasp-bench MODEL [--trials N]`: the objects of paper 003's
//! Table 3 plus paper 000's card and cup, N randomised trials each
//! ([`hand_experiments::grasp_bench`]: start pose, mass and friction perturbed),
//! the success rate of each beside the paper's, with a progress bar on
//! standard error; `--plan` starts each object's trials from its best
//! grasp plan (`--verify K`: the plan of the K best that holds in a
//! nominal rollout of the protocol, `--perturb P` also in P perturbed
//! ones; `--rank-by-load`: plans ranked by the loads they resist);
//! `--protocol pick` picks each object from the table
//! ([`hand_sim::grasp_bench::pick_bench`]).

use std::io::Write;

use clap::Args;
use hand_experiments::grasp_bench::{
    run_grasp_bench, table3_objects, BenchStart, GraspBenchConfig,
};
use hand_experiments::ExperimentError;
use hand_sim::object_spec::split_specs;
use hand_sim::SimObject;

use crate::commands::control::experiment_error::experiment_error;
use crate::commands::grasp::{load_object, Protocol, ProtocolArgs};
use crate::commands::load_model_with;
use crate::error::{CliError, CliResult};

/// Arguments of `dexhand grasp-bench`.
#[derive(Debug, Args)]
pub struct GraspBenchArgs {
    /// Built-in model name, D-H hand file (.toml/.json) or .urdf.
    pub model: String,
    /// Fingertip overrides and mesh strictness.
    #[command(flatten)]
    pub model_options: crate::commands::ModelOptions,
    /// Randomised trials per object.
    #[arg(long, default_value_t = 10)]
    pub trials: usize,
    /// Seed of the randomised trials.
    #[arg(long, default_value_t = 2026)]
    pub seed: u64,
    /// Objects, comma-separated specs or names (default: the built-in seven).
    #[arg(long)]
    pub objects: Option<String>,
    /// The closing law and the protocol's phases.
    #[command(flatten)]
    pub protocol: ProtocolArgs,
    /// Start each object's trials from its best grasp plan (`dexhand
    /// grasp-plan`), jittered as the default start is.
    #[arg(long)]
    pub plan: bool,
    /// With `--plan`: roll the K best plans out once each through the
    /// protocol from their nominal placements (no jitter, nominal mass and
    /// friction) and start from the one that holds with the least
    /// displacement (K extra protocol runs per object).
    #[arg(long, value_name = "K", requires = "plan")]
    pub verify: Option<usize>,
    /// With `--verify`: also roll each of the K plans out P times from
    /// perturbed starts (the bench's jitter, drawn from the verifier's own
    /// seed, not the trials') and start from the plan held most often.
    #[arg(long, value_name = "P", default_value_t = 0, requires = "verify")]
    pub perturb: usize,
    /// With `--plan`: rank the plans by the least of the protocol's loads
    /// (weight and pushes) they resist instead of by ε.
    #[arg(long, requires = "plan")]
    pub rank_by_load: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `dexhand grasp-bench`.
pub fn run(args: &GraspBenchArgs, out: &mut dyn Write) -> CliResult<()> {
    let model = load_model_with(&args.model, &args.model_options)?;
    let objects: Vec<SimObject> = match &args.objects {
        Some(list) => split_specs(list)
            .iter()
            .map(|s| load_object(s, &args.model_options))
            .collect::<CliResult<_>>()?,
        None => table3_objects(),
    };
    let start = match (args.protocol.protocol, args.plan) {
        (Protocol::Pick, _) => BenchStart::Pick,
        (Protocol::PalmUp, true) => BenchStart::Planned {
            verify: args.verify,
            perturb: args.perturb,
            rank_by_load: args.rank_by_load,
        },
        (Protocol::PalmUp, false) => BenchStart::PalmUp,
    };
    let mut config = GraspBenchConfig::default();
    config.trials = args.trials;
    config.seed = args.seed;
    config.grasp = args.protocol.config()?;
    config.start = start;
    let mut stderr = std::io::stderr();
    let progress = |done: usize, total: usize| {
        let width = 30;
        let filled = width * done / total.max(1);
        let _ = write!(
            stderr,
            "\r[{}{}] {done}/{total} trials",
            "#".repeat(filled),
            ".".repeat(width - filled)
        );
        if done == total {
            let _ = writeln!(stderr);
        }
    };
    let report = run_grasp_bench(&model, &objects, &config, progress).map_err(|e| match e {
        ExperimentError::Sim { source, .. } => CliError::Sim(*source),
        other => experiment_error(other, |field| match field {
            "trials" => "--trials",
            "verify" => "--verify",
            other => other,
        }),
    })?;
    if args.json {
        crate::output::print_json(out, &report.objects)?;
    } else {
        write!(out, "{report}")?;
    }
    Ok(())
}
