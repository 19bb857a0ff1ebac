//! `dexhand control current-grasp MODEL`: paper 003's current-feedback
//! grasp on the simulated finger: free closing at 9 V, contact from the
//! current jump, the force held through F(C) by a PI loop on the current,
//! release; contact time and angle (true vs ω(C)·T_d), held force vs F_d,
//! and the paper's figures beside ours.

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use hand_experiments::current_grasp::{run_current_grasp, CalibrationChoice, CurrentGraspConfig};

use super::experiment_error::experiment_error;
use crate::commands::load_model;
use crate::error::CliResult;

/// Which force/speed laws the loop uses (`CalibrationChoice`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CalibrationArg {
    /// The paper's procedure repeated on the simulated finger (20 stall
    /// points → cubic F(C); no-load runs at 7–12 V → quadratic ω(C)).
    Plant,
    /// The paper's printed polynomials (they describe the paper's motor).
    Published,
}

/// Arguments of `dexhand control current-grasp`.
#[derive(Debug, Args)]
pub struct CurrentGraspArgs {
    /// Hand model (built-in name or file); paper 003's hand is `modular_hand`.
    #[arg(default_value = "modular_hand")]
    pub model: String,
    /// The finger whose first joint closes.
    #[arg(long, default_value = "index")]
    pub finger: String,
    /// Desired grasp force F_d (N).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub force: f64,
    /// Object stiffness k (N/m); 2·10³ is foam-like.
    #[arg(long, default_value_t = 2e3, allow_hyphen_values = true)]
    pub stiffness: f64,
    /// Object damping c (N·s/m).
    #[arg(long, default_value_t = 20.0, allow_hyphen_values = true)]
    pub damping: f64,
    /// Fingertip arc length (mm) from the start posture to the object's surface.
    #[arg(long, default_value_t = 40.0, allow_hyphen_values = true)]
    pub object_distance: f64,
    /// Force and speed laws of the loop.
    #[arg(long, value_enum, default_value_t = CalibrationArg::Plant)]
    pub calibration: CalibrationArg,
    /// Run length (s).
    #[arg(long, default_value_t = 3.0, allow_hyphen_values = true)]
    pub duration: f64,
    /// When the release is commanded (s).
    #[arg(long, default_value_t = 2.5, allow_hyphen_values = true)]
    pub release_at: f64,
    /// Current sensor noise σ (mA); the readings are quantised to 5/1024 A.
    #[arg(long, default_value_t = 3.0, allow_hyphen_values = true)]
    pub noise: f64,
    /// Seed of the sensor noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Switch gravity off (the finger then runs at the calibration's no-load condition).
    #[arg(long)]
    pub no_gravity: bool,
    /// Print JSON instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Write a PNG of current, force and angle over time with the phases marked.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
}

/// The field of [`CurrentGraspConfig`] an error names, as its argument.
fn argument(field: &'static str) -> &'static str {
    match field {
        "finger" => "--finger",
        "force" => "--force",
        "stiffness" => "--stiffness",
        "damping" => "--damping",
        "object_distance" => "--object-distance",
        "duration" => "--duration",
        "release_at" => "--release-at",
        "noise" => "--noise",
        "gravity" => "--no-gravity",
        other => other,
    }
}

/// Runs the experiment and prints the report.
pub fn run(args: &CurrentGraspArgs, out: &mut dyn Write) -> CliResult<()> {
    let model = load_model(&args.model)?;
    let mut config = CurrentGraspConfig::default();
    config.finger = args.finger.clone();
    config.force = args.force;
    config.stiffness = args.stiffness;
    config.damping = args.damping;
    config.object_distance_mm = args.object_distance;
    config.calibration = match args.calibration {
        CalibrationArg::Plant => CalibrationChoice::Plant,
        CalibrationArg::Published => CalibrationChoice::Published,
    };
    config.duration = args.duration;
    config.release_at = args.release_at;
    config.noise_ma = args.noise;
    config.seed = args.seed;
    config.gravity = !args.no_gravity;
    let grasp = run_current_grasp(&model, &config).map_err(|e| experiment_error(e, argument))?;
    if let Some(path) = &args.png {
        draw_png!(
            path,
            hand_plot::plot_current_grasp,
            &grasp.report.title(),
            &grasp.run,
            &grasp.report
        )?;
    }
    if args.json {
        crate::output::print_json(out, &grasp.report)?;
    } else {
        write!(out, "{}", grasp.report)?;
    }
    Ok(())
}
