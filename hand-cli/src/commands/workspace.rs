//! `dexhand workspace MODEL --out ws.png`: sampled fingertip workspaces.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_kinematics::{forward_kinematics, Data, Model, Shape};
use nalgebra::{Point3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::commands::load_model;
use crate::error::{CliError, CliResult};
use crate::plot::{plot_workspace, FingerCloud, Outline};

/// Arguments of `dexhand workspace`.
#[derive(Debug, Args)]
pub struct WorkspaceArgs {
    /// Built-in model name, D-H hand file (.toml/.json) or .urdf.
    pub model: String,
    /// PNG file to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Samples per finger.
    #[arg(long, default_value_t = 3000)]
    pub samples: usize,
    /// Seed of the random postures.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// Samples, prints the summary, writes the PNG.
pub fn run(args: &WorkspaceArgs, out: &mut dyn Write) -> CliResult<()> {
    let model = load_model(&args.model)?;
    if args.samples == 0 {
        return Err(CliError::argument("--samples", "must be at least 1"));
    }
    let clouds = sample_clouds(&model, args.samples, args.seed)?;
    write_workspace_summary(&clouds, out)?;
    plot_workspace(
        &args.out,
        &format!("{}: fingertip workspaces", model.name),
        &clouds,
        palm_outline(&model).as_ref(),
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

/// Per finger: sample count and the extent (bounding box) of its fingertip
/// positions in mm.
pub fn write_workspace_summary(clouds: &[FingerCloud], out: &mut dyn Write) -> CliResult<()> {
    writeln!(
        out,
        "  {:<10} {:>7}   {:>17} {:>17} {:>17}",
        "finger", "samples", "x range mm", "y range mm", "z range mm"
    )?;
    for c in clouds {
        let mut lo = Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
        let mut hi = -lo;
        for p in &c.points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let range = |k: usize| format!("[{:6.1}, {:6.1}]", 1e3 * lo[k], 1e3 * hi[k]);
        writeln!(
            out,
            "  {:<10} {:>7}   {:>17} {:>17} {:>17}",
            c.name,
            c.points.len(),
            range(0),
            range(1),
            range(2)
        )?;
    }
    Ok(())
}

/// Fingertip positions of every finger at `samples` uniform random postures.
pub fn sample_clouds(model: &Model, samples: usize, seed: u64) -> CliResult<Vec<FingerCloud>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut data = Data::new(model);
    let mut clouds: Vec<FingerCloud> = model
        .fingers()
        .iter()
        .map(|f| FingerCloud {
            name: f.name.clone(),
            points: Vec::new(),
        })
        .collect();
    for _ in 0..samples {
        let q = model.random_configuration(&mut rng);
        forward_kinematics(model, &mut data, q.as_slice())?;
        for (c, f) in clouds.iter_mut().zip(model.fingers()) {
            c.points
                .push(data.frame_poses[f.tip_frame].translation.vector.into());
        }
    }
    Ok(clouds)
}
