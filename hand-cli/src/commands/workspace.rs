//! `dexhand workspace MODEL --out ws.png`: sampled fingertip workspaces.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_kinematics::{sample_workspace, Data, FingerWorkspace, Model, Shape, WorkspaceOptions};
use nalgebra::{Point3, Vector3};

use crate::commands::load_model_with;
use crate::error::{CliError, CliResult};
use crate::plot_data::Outline;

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
        crate::plot::plot_workspace,
        &format!("{}: fingertip workspaces in the palm frame", model.name),
        &clouds,
        palm_outline(&model).as_ref()
    )?;
    writeln!(out, "wrote {}", args.out.display())?;
    Ok(())
}

/// The world bounding box of the collision geometry fixed to the base (the
/// palm), from the corners of its boxes and the extreme points of its other
/// shapes; `None` when the base carries no geometry.
pub fn palm_outline(model: &Model) -> Option<Outline> {
    let mut min = Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut max = -min;
    for g in model.geometries().iter().filter(|g| g.parent.is_none()) {
        for corner in shape_box_corners(&g.shape) {
            let p = g.placement.transform_point(&corner);
            min = min.inf(&p);
            max = max.sup(&p);
        }
    }
    min.x.is_finite().then_some(Outline { min, max })
}

/// Corners of the local bounding box of a shape.
fn shape_box_corners(shape: &Shape) -> Vec<Point3<f64>> {
    let half = match shape {
        Shape::Cuboid { half_extents } => *half_extents,
        Shape::Sphere { radius } => Vector3::repeat(*radius),
        Shape::Capsule {
            half_length,
            radius,
        } => Vector3::new(*radius, *radius, half_length + radius),
        Shape::Cylinder {
            half_length,
            radius,
        } => Vector3::new(*radius, *radius, *half_length),
        Shape::ConvexHull { vertices } => return vertices.clone(),
    };
    (0..8)
        .map(|k| {
            let s = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
            Point3::new(s(1) * half.x, s(2) * half.y, s(4) * half.z)
        })
        .collect()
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
