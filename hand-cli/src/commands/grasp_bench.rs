//! `dexhand grasp-bench MODEL [--trials N]`: the objects of paper 003's
//! Table 3 plus paper 000's card and cup, N randomised trials each
//! ([`hand_sim::grasp_bench`]: start pose, mass and friction perturbed),
//! the success rate of each beside the paper's, with a progress bar on
//! standard error; `--plan` starts each object's trials from its best
//! grasp plan (`--verify K`: the plan of the K best that holds in a
//! nominal rollout of the protocol, `--perturb P` also in P perturbed
//! ones; `--rank-by-load`: plans ranked by the loads they resist);
//! `--protocol pick` picks each object from the table
//! ([`hand_sim::grasp_bench::pick_bench`]).

use std::io::Write;

use clap::Args;
use hand_sim::grasp::GraspController;
use hand_sim::grasp_bench::{grasp_bench_with, pick_bench, ObjectSuccess, StartPlacement};
use hand_sim::pick::PickProtocol;
use hand_sim::plan::{
    planned_placement, verified_placement, PlanOptions, PlanVerification, ProtocolLoads,
    DEFAULT_VERIFICATION_SEED,
};
use hand_sim::{builtin_objects, SimObject};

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
    if args.trials == 0 {
        return Err(CliError::argument("--trials", "must be ≥ 1"));
    }
    let objects: Vec<SimObject> = match &args.objects {
        Some(list) => split_specs(list)
            .iter()
            .map(|s| load_object(s, &args.model_options))
            .collect::<CliResult<_>>()?,
        None => builtin_objects::NAMES
            .iter()
            .map(|n| builtin_objects::by_name(n).expect("a built-in object"))
            .collect(),
    };
    let config = args.protocol.config()?;
    let controller = config.controller;
    let mut stderr = std::io::stderr();
    if args.verify == Some(0) {
        return Err(CliError::argument("--verify", "must be ≥ 1"));
    }
    let verification = args.verify.map(|k| {
        PlanVerification::new(k, config.clone())
            .with_perturbations(args.perturb, DEFAULT_VERIFICATION_SEED)
    });
    let planned = |object: &SimObject| {
        let options = PlanOptions {
            loads: args
                .rank_by_load
                .then(|| ProtocolLoads::palm_up(object, &config)),
            ..PlanOptions::default()
        };
        match &verification {
            Some(v) => verified_placement(&model, object, &options, v).map(|v| v.placement),
            None => planned_placement(&model, object, &options).map(|(placement, _)| placement),
        }
    };
    let start: Option<StartPlacement> = if args.plan { Some(&planned) } else { None };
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
    let pick = args.protocol.protocol == Protocol::Pick;
    let results = if pick {
        pick_bench(
            &model,
            &objects,
            args.trials,
            &config,
            &PickProtocol::default(),
            &PlanOptions::default(),
            args.seed,
            progress,
        )?
    } else {
        grasp_bench_with(
            &model,
            &objects,
            args.trials,
            &config,
            args.seed,
            start,
            progress,
        )?
    };
    if args.json {
        crate::output::print_json(out, &results)?;
    } else {
        let start_label = if pick {
            ", picked from the table".to_string()
        } else if let Some(k) = args.verify {
            let perturbed = if args.perturb > 0 {
                format!(" ({} perturbed rollouts each)", args.perturb)
            } else {
                String::new()
            };
            format!(", planned starts verified over the {k} best{perturbed}")
        } else if args.plan {
            ", planned starts".to_string()
        } else {
            String::new()
        };
        write_table(
            out,
            &model.name,
            controller,
            &start_label,
            args.trials,
            &results,
        )?;
    }
    Ok(())
}

/// Splits a comma-separated list of object specs where a comma also
/// separates a spec's keys: a new spec starts at an item with `:` or
/// without `=`.
fn split_specs(list: &str) -> Vec<String> {
    let mut specs: Vec<String> = Vec::new();
    for item in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let starts = item.contains(':') || !item.contains('=');
        match specs.last_mut() {
            Some(last) if !starts => {
                last.push(',');
                last.push_str(item);
            }
            _ => specs.push(item.to_string()),
        }
    }
    specs
}

fn write_table(
    out: &mut dyn Write,
    model: &str,
    controller: GraspController,
    start: &str,
    trials: usize,
    results: &[ObjectSuccess],
) -> CliResult<()> {
    writeln!(
        out,
        "{model} ({}{}): {trials} randomised trials per object",
        controller.name(),
        start
    )?;
    writeln!(
        out,
        "  {:<18} {:>6} {:>8} {:>9}  failed pushes",
        "object", "held", "rate", "paper 003"
    )?;
    for r in results {
        writeln!(
            out,
            "  {:<18} {:>6} {:>7.0}% {:>9}  {}",
            r.object,
            format!("{}/{}", r.held, r.trials),
            100.0 * r.rate,
            r.paper_rate
                .map(|p| format!("{:.0}%", 100.0 * p))
                .unwrap_or_else(|| "–".into()),
            r.failures.join(" ")
        )?;
        if let Some(e) = &r.first_error {
            writeln!(
                out,
                "    {} trial(s) stopped with an error, the first: {e}",
                r.errors
            )?;
        }
    }
    Ok(())
}
