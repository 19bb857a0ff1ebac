//! `dexhand emg-force …`: EMG → grip-force estimation on folders of
//! recordings (`NN.csv`, the layout of `shared/data/emg_grip_force/raw`),
//! thin wrappers over `hand_experiments::emg_protocols` and `hand_nn::emg_force`, one
//! subcommand a file:
//!
//! * `evaluate` ([`evaluate`]): the per-session and cross-session protocol
//!   reports and the hidden-size sweep;
//! * `train` ([`train`]): one network of a protocol (or on synthetic
//!   sessions), scored and saved;
//! * `train-features` ([`train_features`]): one network on a CSV table of
//!   features and targets, saved;
//! * `fit` ([`fit`]): calibrate once — train an EMG → force model on every
//!   recording of a folder and save it with its whole input pipeline;
//! * `predict` ([`predict`]): apply a saved model to new recordings;
//! * `score` ([`score`]): train on one set of recordings and score on
//!   another, or leave one subject out, for one pipeline or for each
//!   improvement step.
//!
//! `--quick` keeps tests fast: the first 3 recordings, one recording per
//! "subject" in leave-one-subject-out, at most 25 training epochs (with
//! `train --synthetic`: sessions of [`QUICK_SYNTHETIC_S`] s).

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, Subcommand, ValueEnum};
use hand_experiments::emg_protocols::ProtocolConfig;
use hand_nn::emg::{load_recording, load_recordings, LoadOptions, Recording};
use hand_nn::NnError;

use crate::error::{CliError, CliResult};

pub mod evaluate;
pub mod fit;
pub mod pipeline_args;
pub mod predict;
pub mod score;
pub mod train;
pub mod train_features;

/// The shared recordings, relative to a folder beside the checkout.
pub const SHARED_DATA: &str = "shared/data/emg_grip_force/raw";

/// Recordings used by `--quick`.
pub const QUICK_RECORDINGS: usize = 3;

/// Maximum training epochs with `--quick`.
pub const QUICK_EPOCHS: usize = 25;

/// Session length of `train --synthetic --quick`, s.
pub const QUICK_SYNTHETIC_S: f64 = 12.0;

/// Hidden-layer sizes of the sweep.
pub const SWEEP_SIZES: [usize; 4] = [5, 10, 15, 20];

/// Arguments of `dexhand emg-force`.
#[derive(Debug, Args)]
pub struct EmgForceArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: EmgForceCommand,
}

/// Subcommands of `dexhand emg-force`.
#[derive(Debug, Subcommand)]
pub enum EmgForceCommand {
    /// Train one network (protocol (a) or (b)), score it and save it as JSON.
    Train(train::TrainArgs),
    /// Train one network on a CSV table of features and targets and save it as JSON.
    TrainFeatures(train_features::TrainFeaturesArgs),
    /// Print the protocol (a) and (b) reports and the hidden-size sweep.
    Evaluate(evaluate::EvaluateArgs),
    /// Train an EMG → force model on every recording of a folder and save it.
    Fit(fit::FitArgs),
    /// Apply a saved EMG → force model to new recordings.
    Predict(predict::PredictArgs),
    /// Train on recordings A, score on recordings B (or leave one subject out).
    Score(score::ScoreArgs),
}

/// Which evaluation protocol.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Protocol {
    /// (a) per-session calibration: first 70 % trains, last 30 % tests.
    PerSession,
    /// (b) leave-one-subject-out.
    CrossSession,
}

/// Options shared by `train` and `evaluate`.
#[derive(Debug, Args)]
pub struct DataArgs {
    /// Folder of NN.csv recordings; default `shared/data/emg_grip_force/raw`
    /// in the first ancestor of the current directory or of the executable
    /// that has it.
    #[arg(long)]
    pub data: Option<PathBuf>,
    /// Sigmoid neurons of the hidden layer.
    #[arg(long, default_value_t = 10)]
    pub hidden: usize,
    /// Few recordings and epochs (for tests and a first look).
    #[arg(long)]
    pub quick: bool,
}

/// Runs `dexhand emg-force …`.
pub fn run(args: &EmgForceArgs, out: &mut dyn Write) -> CliResult<()> {
    match &args.command {
        EmgForceCommand::Train(a) => train::run_train(a, out),
        EmgForceCommand::TrainFeatures(a) => train_features::run_train_features(a, out),
        EmgForceCommand::Evaluate(a) => evaluate::run_evaluate(a, out),
        EmgForceCommand::Fit(a) => fit::run_fit(a, out),
        EmgForceCommand::Predict(a) => predict::run_predict(a, out),
        EmgForceCommand::Score(a) => score::run_score(a, out),
    }
}

/// The default data folder: `ancestor/shared/data/emg_grip_force/raw` for
/// the first ancestor of the current directory, then of the executable,
/// where it exists.
pub fn default_data_dir() -> CliResult<PathBuf> {
    let mut starts = Vec::new();
    if let Ok(dir) = std::env::current_dir() {
        starts.push(dir);
    }
    if let Ok(exe) = std::env::current_exe() {
        starts.push(exe);
    }
    starts
        .iter()
        .flat_map(|s| s.ancestors())
        .map(|a| a.join(SHARED_DATA))
        .find(|p| p.is_dir())
        .ok_or_else(|| {
            CliError::argument(
                "--data",
                format!(
                    "no {SHARED_DATA} found above {}; give the folder with --data",
                    starts
                        .iter()
                        .map(|s| s.display().to_string())
                        .collect::<Vec<_>>()
                        .join(" or ")
                ),
            )
        })
}

/// The recordings and the settings: [`ProtocolConfig::default`] with
/// `hidden` neurons; with `quick`, the first [`QUICK_RECORDINGS`] recordings
/// and at most [`QUICK_EPOCHS`] epochs. Also returns the folder and the
/// recordings per subject of protocol (b) (3, or 1 with `quick`).
pub fn prepare(args: &DataArgs) -> CliResult<(PathBuf, Vec<Recording>, ProtocolConfig, usize)> {
    if args.hidden == 0 {
        return Err(CliError::argument("--hidden", "0 neurons"));
    }
    let dir = match &args.data {
        Some(d) => d.clone(),
        None => default_data_dir()?,
    };
    let mut recordings =
        load_recordings(&dir, &LoadOptions::default()).map_err(|e| CliError::Read {
            what: "EMG recordings folder".into(),
            path: dir.display().to_string(),
            source: e.into(),
        })?;
    let mut config = ProtocolConfig::default().with_hidden(args.hidden);
    let per_subject = if args.quick {
        recordings.truncate(QUICK_RECORDINGS);
        config.trainer.options.stop.max_epochs = QUICK_EPOCHS;
        1
    } else {
        3
    };
    Ok((dir, recordings, config, per_subject))
}

/// The recordings at `path`: one CSV file, or every `*.csv` of a folder
/// (sorted by name). Errors name the file and line (`argument` names the
/// option that gave the path).
pub fn load_data(argument: &str, path: &Path) -> CliResult<Vec<Recording>> {
    let options = LoadOptions::default();
    let loaded = if path.is_dir() {
        load_recordings(path, &options)
    } else {
        load_recording(path, &options).map(|r| vec![r])
    };
    loaded.map_err(|e| CliError::Read {
        what: format!("EMG recordings ({argument})"),
        path: path.display().to_string(),
        source: e.into(),
    })
}

/// The trainer of `fit` and `score`: [`ProtocolConfig::default`] with
/// `hidden` sigmoid neurons, at most [`QUICK_EPOCHS`] epochs with `quick`.
pub fn trainer(hidden: usize, quick: bool) -> hand_nn::TrainerConfig {
    let mut config = ProtocolConfig::default().with_hidden(hidden);
    if quick {
        config.trainer.options.stop.max_epochs = QUICK_EPOCHS;
    }
    config.trainer
}

/// An experiment error, naming the data folder it ran on.
pub fn failed(dir: &Path) -> impl Fn(NnError) -> CliError + '_ {
    move |e| CliError::argument("--data", format!("recordings in `{}`: {e}", dir.display()))
}
