//! `dexhand control track`: paper 002's finger tests (RBF controller) in
//! simulation (`hand_experiments::track`, whose module documentation states
//! every choice where the paper is silent): the 10 000-pulse point-to-point
//! move under fingertip payloads, the speed-step test and the
//! constant-speed test, with the RBF adaptive law beside PD + gravity and
//! computed torque. The arguments become a [`TrackConfig`],
//! [`run_track`] runs it, and its report is printed as tables or JSON, the
//! move's position error drawn with `--png`.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_experiments::track::{run_track, TrackConfig, TrackController, ROTOR_INERTIA};

use super::experiment_error::experiment_error;
use crate::commands::{load_model, parse_list};
use crate::error::{CliError, CliResult};

/// Arguments of `dexhand control track`.
#[derive(Args, Debug)]
pub struct TrackArgs {
    /// Built-in model, D-H hand file or URDF (default: paper 002's hand).
    #[arg(default_value = "biomimetic_hand")]
    pub model: String,
    /// The one-coordinate (one-motor) finger under test.
    #[arg(long, default_value = "index")]
    pub finger: String,
    /// `rbf-adaptive`, `pd`, `computed-torque` or `all`.
    #[arg(long, default_value = "all")]
    pub controller: String,
    /// Fingertip payloads (g), comma-separated, each in [0, 1000].
    #[arg(long, default_value = "0,50,100,150")]
    pub payload_g: String,
    /// Print JSON instead of the tables.
    #[arg(long)]
    pub json: bool,
    /// Write a PNG of the move's position error (pulses) against time.
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// Rotor inertia J_m of the finger motor (kg·m², motor side), reflected
    /// through the 64:1 gear as the armature J_m N² of every joint the
    /// model gives none (plant and nominal model alike); default
    /// 2.44e-9 (J_m N² = 1e-5 kg·m²). A 13 mm coreless DC motor has about
    /// 6e-8.
    #[arg(long, default_value_t = ROTOR_INERTIA, allow_hyphen_values = true)]
    pub rotor_inertia: f64,
}

/// The argument a field of [`TrackConfig`] comes from.
fn argument(input: &'static str) -> &'static str {
    match input {
        "finger" => "--finger",
        "controllers" => "--controller",
        "payloads_g" => "--payload-g",
        "rotor_inertia" => "--rotor-inertia",
        stage => stage,
    }
}

/// Runs the experiment.
pub fn run(args: &TrackArgs, out: &mut dyn Write) -> CliResult<()> {
    let controllers = match args.controller.as_str() {
        "all" => TrackController::ALL.to_vec(),
        name => vec![TrackController::from_name(name).ok_or_else(|| {
            CliError::argument(
                "--controller",
                format!("`{name}` is not one of rbf-adaptive, pd, computed-torque, all"),
            )
        })?],
    };
    let mut config = TrackConfig::default();
    config.finger = args.finger.clone();
    config.controllers = controllers;
    config.payloads_g = parse_list("--payload-g", &args.payload_g)?;
    config.rotor_inertia = args.rotor_inertia;
    let model = load_model(&args.model)?;
    let report = run_track(model, &config).map_err(|e| experiment_error(e, argument))?;
    if let Some(path) = &args.png {
        draw_png!(path, hand_plot::plot_track, &report)?;
    }
    if args.json {
        crate::output::print_json(out, &report)?;
        return Ok(());
    }
    write!(out, "{report}")?;
    Ok(())
}
