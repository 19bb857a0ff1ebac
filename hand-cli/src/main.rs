//! `dexhand`: the command-line front end of the dexhand crates.

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "dexhand",
    version,
    about = "Model, simulate and inspect dexterous hands"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Joints, limits, couplings and frames of a model (built-in name or file).
    Info { model: String },
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Info { model } => info(&model),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn info(name: &str) -> Result<(), hand_kinematics::KinematicsError> {
    let model = hand_kinematics::builtin::load(name)?;
    println!(
        "model {}: {} joints, {} coordinates",
        model.name,
        model.nj(),
        model.nq()
    );
    for joint in model.joints() {
        println!(
            "  {:<20} {:?} limits [{:.4}, {:.4}] coordinate {} ratio {}",
            joint.name,
            joint.kind,
            joint.limits.lower,
            joint.limits.upper,
            joint.coupling.coordinate,
            joint.coupling.ratio
        );
    }
    Ok(())
}
