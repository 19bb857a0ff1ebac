//! `dexhand control <experiment>`: the controller experiments of the papers.

pub mod track;

use std::io::Write;

use clap::{Args, Subcommand};

use crate::error::CliResult;

/// Arguments of `dexhand control`.
#[derive(Args, Debug)]
pub struct ControlArgs {
    /// The experiment.
    #[command(subcommand)]
    pub command: ControlCommand,
}

/// One variant per experiment.
#[derive(Subcommand, Debug)]
pub enum ControlCommand {
    /// Paper 002 finger tests: 10 000-pulse move under payloads, speed steps
    /// and constant speeds, with the RBF adaptive law, PD and computed torque.
    Track(track::TrackArgs),
}

/// Runs the chosen experiment.
pub fn run(args: &ControlArgs, out: &mut dyn Write) -> CliResult<()> {
    match &args.command {
        ControlCommand::Track(a) => track::run(a, out),
    }
}
