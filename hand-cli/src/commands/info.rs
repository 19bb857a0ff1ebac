//! `dexhand info MODEL`: what a model is made of.

use std::io::Write;

use clap::Args;
use hand_kinematics::ModelSummary;

use crate::commands::{load_model_with, ModelOptions};
use crate::error::CliResult;

/// Arguments of `dexhand info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// Built-in model name, D-H hand file (.toml/.json) or .urdf.
    pub model: String,
    /// Fingertip overrides and mesh strictness.
    #[command(flatten)]
    pub model_options: ModelOptions,
}

/// Prints the model summary.
pub fn run(args: &InfoArgs, out: &mut dyn Write) -> CliResult<()> {
    let model = load_model_with(&args.model, &args.model_options)?;
    write!(out, "{}", ModelSummary(&model))?;
    Ok(())
}
