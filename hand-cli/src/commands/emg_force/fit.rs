//! `dexhand emg-force fit`: calibrate once. Trains an EMG → force model
//! (`hand_nn::EmgForceModel`) on every recording of `--data` and saves it
//! with its whole input pipeline (features, normalisation, delay, channel
//! reference), so that `predict` can apply it to later recordings.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_nn::EmgForceModel;

use super::pipeline_args::PipelineArgs;
use super::{default_data_dir, failed, load_data, trainer};
use crate::error::{CliError, CliResult};

/// Arguments of `dexhand emg-force fit`.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// A recording CSV or a folder of them; default the shared recordings.
    #[arg(long)]
    pub data: Option<PathBuf>,
    /// Output model file (JSON).
    #[arg(short, long, default_value = "emg_force_model.json")]
    pub out: PathBuf,
    /// The input pipeline and network size.
    #[command(flatten)]
    pub pipeline: PipelineArgs,
    /// At most 25 training epochs (for tests and a first look).
    #[arg(long)]
    pub quick: bool,
}

/// Trains on every recording of `--data`, prints a summary and saves the model.
pub fn run_fit(args: &FitArgs, out: &mut dyn Write) -> CliResult<()> {
    let settings = args.pipeline.settings()?;
    let dir = match &args.data {
        Some(d) => d.clone(),
        None => default_data_dir()?,
    };
    let recordings = load_data("--data", &dir)?;
    let train: Vec<_> = recordings.iter().collect();
    let trainer = trainer(args.pipeline.hidden, args.quick);
    let (model, record) = EmgForceModel::fit(&train, &settings, &trainer).map_err(failed(&dir))?;
    let meta = model.network().metadata();
    writeln!(
        out,
        "fitted on {} recordings ({} windows), {}; {} epochs ({:?})",
        recordings.len(),
        meta.train_samples + meta.validation_samples,
        model.settings().label(),
        record.epochs,
        record.stop_reason
    )?;
    model.save(&args.out).map_err(|e| CliError::Write {
        what: "EMG force model".into(),
        path: args.out.display().to_string(),
        source: e.into(),
    })?;
    writeln!(out, "saved model to {}", args.out.display())?;
    Ok(())
}
