//! `dexhand control <experiment>`: the control experiments of the papers,
//! one file per experiment, each printing the paper's figures beside ours
//! (`--json` for JSON, `--png FILE` for a plot).

pub mod current_grasp;
pub mod experiment_error;
pub mod hybrid;
pub mod track;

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

/// The experiments of `dexhand control`.
#[derive(Debug, Subcommand)]
pub enum ControlCommand {
    /// Paper 002 finger tests: 10 000-pulse move under payloads, speed steps
    /// and constant speeds, with the RBF adaptive law, PD and computed torque.
    Track(track::TrackArgs),
    /// Paper 003: current-feedback grasp of a DC-motor finger on a compliant object.
    CurrentGrasp(current_grasp::CurrentGraspArgs),
    /// Paper 000: data glove (30 Hz, 5° debounce) → posture, EMG (1 kHz) →
    /// fingertip force, hybrid law τ = Σ Jᵀ F_d + K_p e + K_d ė + G on
    /// compliant walls.
    Hybrid(hybrid::HybridArgs),
}

/// Runs `dexhand control …`.
pub fn run(args: &ControlArgs, out: &mut dyn Write) -> CliResult<()> {
    match &args.command {
        ControlCommand::Track(a) => track::run(a, out),
        ControlCommand::CurrentGrasp(a) => current_grasp::run(a, out),
        ControlCommand::Hybrid(a) => hybrid::run(a, out),
    }
}
