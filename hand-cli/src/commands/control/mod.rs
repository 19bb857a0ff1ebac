//! `dexhand control <experiment>`: the control experiments of the papers,
//! one file per experiment.

pub mod current_grasp;
pub mod current_grasp_plot;

use std::io::Write;

use clap::{Args, Subcommand};

use crate::error::CliResult;

/// Arguments of `dexhand control`.
#[derive(Debug, Args)]
pub struct ControlArgs {
    /// The experiment.
    #[command(subcommand)]
    pub command: ControlCommand,
}

/// The experiments.
#[derive(Debug, Subcommand)]
pub enum ControlCommand {
    /// Paper 003: current-feedback grasp of a DC-motor finger on a compliant object.
    CurrentGrasp(current_grasp::CurrentGraspArgs),
}

/// Runs the chosen experiment.
pub fn run(args: &ControlArgs, out: &mut dyn Write) -> CliResult<()> {
    match &args.command {
        ControlCommand::CurrentGrasp(a) => current_grasp::run(a, out),
    }
}
