//! `dexhand workspace MODEL --out ws.png`: sampled fingertip workspaces.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_kinematics::{sample_workspace, Data, FingerWorkspace, Model, WorkspaceOptions};

use crate::commands::load_model_with;
use crate::error::{CliError, CliResult};
use hand_plot::Outline;

/// Arguments of `dexhand workspace`.
#[derive(Debug, Args)]
pub struct WorkspaceArgs {
    /// Built-in model name, D-H hand file (.toml/.json) or .urdf.
    pub model: String,
    /// Fingertip overrides and mesh strictness.
    #[command(flatten)]
    pub model_options: crate::commands::ModelOptions,
    /// PNG file to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Samples per finger.
    #[arg(long, default_value_t = 2000)]
    pub samples: usize,
    /// Seed of the random postures.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

/// Samples, prints the summary, writes the PNG.
pub fn run(args: &WorkspaceArgs, out: &mut dyn Write) -> CliResult<()> {
    let model = load_model_with(&args.model, &args.model_options)?;
    let clouds = sample_clouds(&model, args.samples, args.seed)?;
    write_workspace_summary(&clouds, out)?;
    draw_png!(
        &args.out,
        hand_plot::plot_workspace,
        &format!("{}: fingertip workspaces in the palm frame", model.name),
        &clouds,
        Outline::palm(&model).as_ref()
    )?;
    writeln!(out, "wrote {}", args.out.display())?;
    Ok(())
}

/// Per finger: sample count, extent (bounding box) of the fingertip
/// positions in mm, convex-hull volume in cm³, and the mean and smallest
/// translational dexterity η = σ_min/σ_max over the samples.
pub fn write_workspace_summary(clouds: &[FingerWorkspace], out: &mut dyn Write) -> CliResult<()> {
    writeln!(
        out,
        "  {:<10} {:>7}   {:>16} {:>16} {:>16}   {:>9}   {:>6} {:>6}",
        "finger",
        "samples",
        "x range mm",
        "y range mm",
        "z range mm",
        "hull cm³",
        "mean η",
        "min η"
    )?;
    for c in clouds {
        let range = |k: usize| format!("[{:.1}, {:.1}]", 1e3 * c.min[k], 1e3 * c.max[k]);
        writeln!(
            out,
            "  {:<10} {:>7}   {:>16} {:>16} {:>16}   {:>9.2}   {:>6.3} {:>6.3}",
            c.name,
            c.points.len(),
            range(0),
            range(1),
            range(2),
            1e6 * c.hull_volume,
            c.mean_inverse_condition,
            c.min_inverse_condition
        )?;
    }
    Ok(())
}

/// The fingertip workspaces of every finger from `samples` uniform random
/// postures drawn with `seed` ([`sample_workspace`]).
pub fn sample_clouds(model: &Model, samples: usize, seed: u64) -> CliResult<Vec<FingerWorkspace>> {
    if samples == 0 {
        return Err(CliError::argument("--samples", "must be at least 1"));
    }
    let mut data = Data::new(model);
    Ok(sample_workspace(
        model,
        &mut data,
        &WorkspaceOptions::new(samples, seed),
    )?)
}
