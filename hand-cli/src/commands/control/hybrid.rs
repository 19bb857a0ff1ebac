//! `dexhand control hybrid [MODEL]`: paper 000's glove + EMG hybrid
//! posture/force experiment (`hand_experiments::hybrid`, whose module
//! documentation describes it): the arguments become a
//! [`HybridConfig`], [`run_hybrid`] runs it, and its report is printed as
//! tables or JSON, its time series drawn with `--png`.
//!
//! `--emg synthetic` plays hand-nn's generator (1 kHz); `--emg recorded`
//! the held-out last 30 % of a Myo recording (`--recording`, default
//! `shared/data/emg_grip_force/raw/01.csv` above the current directory),
//! or with `--model m.json` (a saved `hand_nn::EmgForceModel`, `dexhand
//! emg-force fit`) the recording streamed sample by sample through it, its
//! normalisation fitted on `--calibration CAL.csv` or on the first
//! `--calibration-s` seconds. Without `--network` or `--model` a small
//! network is trained first.

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use hand_experiments::hybrid::{
    paper, run_hybrid, CalibrationSource, HybridConfig, HybridEmg, DEFAULT_CALIBRATION_S,
    DEFAULT_DURATION_S,
};
use hand_experiments::ExperimentError;

use super::experiment_error::experiment_error;
use crate::commands::emg_force::default_data_dir;
use crate::commands::load_model;
use crate::error::{CliError, CliResult};

/// Where the EMG comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum EmgSource {
    /// The held-out last 30 % of a real Myo recording (200 Hz).
    Recorded,
    /// hand-nn's motor-unit generator, power grasp, 1 kHz.
    Synthetic,
}

/// Arguments of `dexhand control hybrid`.
#[derive(Debug, Args)]
pub struct HybridArgs {
    /// The hand: `seed_hand` (the 22-sensor glove map exists for its 20
    /// coordinates).
    #[arg(default_value = "seed_hand")]
    pub model: String,
    /// EMG source.
    #[arg(long, value_enum, default_value_t = EmgSource::Synthetic)]
    pub emg: EmgSource,
    /// A trained model file (`dexhand emg-force train -o model.json`); by
    /// default a small network is trained first.
    #[arg(long)]
    pub network: Option<PathBuf>,
    /// A saved EMG → force model (`dexhand emg-force fit -o m.json`) for
    /// `--emg recorded`: the recording streams through it sample by sample
    /// (its own EMG chain, features, delay and rest/MVC normalisation), the
    /// normalisation fitted on `--calibration` or on the first
    /// `--calibration-s` of the recording.
    #[arg(long = "model", value_name = "FILE", conflicts_with = "network")]
    pub emg_model: Option<PathBuf>,
    /// With `--model`: a calibration recording of the same person (EMG
    /// only) that sets the normalisation; by default the first
    /// `--calibration-s` seconds of the recording do.
    #[arg(long, requires = "emg_model")]
    pub calibration: Option<PathBuf>,
    /// With `--model` and no `--calibration`: seconds at the start of the
    /// recording that calibrate the normalisation (no estimate meanwhile);
    /// default 30 s (`hand_experiments::hybrid::DEFAULT_CALIBRATION_S`).
    #[arg(long, requires = "emg_model", conflicts_with = "calibration")]
    pub calibration_s: Option<f64>,
    /// The recording of `--emg recorded`; default
    /// `shared/data/emg_grip_force/raw/01.csv` above the current directory.
    #[arg(long)]
    pub recording: Option<PathBuf>,
    /// Length of the grasp trace (s); its phases scale with it.
    #[arg(long, default_value_t = DEFAULT_DURATION_S)]
    pub duration: f64,
    /// F_max (N): the force of a normalised estimate y = 1.
    #[arg(long, default_value_t = paper::FORCE_RANGE_N)]
    pub max_force: f64,
    /// Seed of the glove trace and the synthetic EMG session.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// Draw q_d vs q of a few joints and F_d vs the contact force to a PNG.
    #[arg(long)]
    pub png: Option<PathBuf>,
}

/// The argument a field of [`HybridConfig`] (or a stage of the run) comes from.
fn argument(input: &'static str) -> &'static str {
    match input {
        "duration" => "--duration",
        "max_force" => "--max-force",
        "network" => "--network",
        "emg_model" => "--model",
        "recording" => "--recording",
        "calibration" => "--calibration",
        "calibration_s" => "--calibration-s",
        "hand" => "MODEL",
        "synthetic EMG" => "--emg synthetic",
        stage => stage,
    }
}

/// The experiment's error, named by the argument it comes from.
fn cli_error(e: ExperimentError) -> CliError {
    experiment_error(e, argument)
}

/// The experiment's configuration from the arguments.
fn config(args: &HybridArgs) -> CliResult<HybridConfig> {
    let recording = || -> CliResult<PathBuf> {
        match &args.recording {
            Some(p) => Ok(p.clone()),
            None => Ok(default_data_dir()
                .map_err(|e| CliError::argument("--recording", e.to_string()))?
                .join("01.csv")),
        }
    };
    let emg = match (args.emg, &args.emg_model) {
        (EmgSource::Synthetic, Some(_)) => {
            return Err(CliError::argument(
                "--model",
                "a saved EMG → force model runs on a Myo recording: add --emg recorded",
            ))
        }
        (EmgSource::Synthetic, None) => HybridEmg::Synthetic {
            network: args.network.clone(),
        },
        (EmgSource::Recorded, None) => HybridEmg::Recorded {
            recording: recording()?,
            network: args.network.clone(),
        },
        (EmgSource::Recorded, Some(model)) => HybridEmg::Streamed {
            model: model.clone(),
            recording: recording()?,
            calibration: match &args.calibration {
                Some(c) => CalibrationSource::Recording(c.clone()),
                None => CalibrationSource::FirstSeconds(
                    args.calibration_s.unwrap_or(DEFAULT_CALIBRATION_S),
                ),
            },
        },
    };
    let mut config = HybridConfig::new(emg);
    config.duration_s = args.duration;
    config.max_force_n = args.max_force;
    config.seed = args.seed;
    Ok(config)
}

/// Runs `dexhand control hybrid`.
pub fn run(args: &HybridArgs, out: &mut dyn Write) -> CliResult<()> {
    let config = config(args)?;
    config.check().map_err(cli_error)?;
    let model = load_model(&args.model)?;
    let run = run_hybrid(&model, &config).map_err(cli_error)?;
    let report = &run.report;
    if args.json {
        crate::output::print_json(out, report)?;
    } else {
        write!(out, "{report}")?;
    }
    if let Some(path) = &args.png {
        let title = format!(
            "paper 000 hybrid posture/force on {}: glove 30 Hz, {} EMG",
            model.name,
            match args.emg {
                EmgSource::Synthetic => "synthetic",
                EmgSource::Recorded => "recorded",
            }
        );
        draw_png!(
            path,
            hand_plot::plot_hybrid,
            &title,
            &model,
            &run.series,
            report.hold_s
        )?;
        if !args.json {
            writeln!(out, "\nwrote plot {}", path.display())?;
        }
    }
    Ok(())
}
