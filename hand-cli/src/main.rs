//! `dexhand`: the command-line front end of the dexhand crates.
//!
//! Subcommands (MODEL is a built-in name such as `seed_hand`, a D-H hand file
//! `.toml`/`.json`, or a `.urdf`):
//!
//! - `dexhand info MODEL`: joints, couplings, coordinates, frames, fingers,
//!   geometry and mass.
//! - `dexhand fk MODEL --q …`: world pose of every fingertip (or every frame).
//! - `dexhand eval MODEL --states states.json`: frame poses, fingertip
//!   Jacobians, dexterity and dynamics (M, C, G, RNEA, forward dynamics,
//!   energies) of a list of states, as JSON.
//! - `dexhand workspace MODEL --out ws.png`: sampled fingertip workspaces,
//!   their extent and volume, and a PNG of three orthogonal projections.
//! - `dexhand collide MODEL --q …`: self-collision and object report.
//! - `dexhand simulate MODEL`: dynamics under constant torques or a PD law,
//!   as CSV, JSON and a PNG plot.
//! - `dexhand view MODEL -o view.html`: a 3D view of the model (sliders per
//!   coordinate) or of a simulated run (`--run`), objects coloured by contact.
//! - `dexhand demo`: a tour of the built-in `seed_hand`.
//! - `dexhand fmu build MODEL --fmi 2|3 -o X.fmu`: a co-simulation FMU.
//! - `dexhand emg-force train|evaluate`: EMG → grip-force networks.
//! - `dexhand grasp-quality --contacts c.json`: force closure, Ferrari–Canny
//!   ε and wrench-space volume of a contact set.
//! - `dexhand grasp-plan MODEL --object SPEC [--n K] [--json]`: the K best
//!   planned grasps (palm pose, posture, contacts, force closure, ε);
//!   `grasp --plan` and `grasp-bench --plan` start the protocol from the best.
//! - `dexhand control <experiment>`: the papers' control experiments
//!   (`track`: paper 002's finger tests with the RBF adaptive law, PD and
//!   computed torque; `current-grasp`: paper 003's current-feedback grasp;
//!   `hybrid`: paper 000's glove + EMG hybrid posture/force pipeline).
//!
//! Every bad input prints `error: <message naming the item>` to standard
//! error and exits with status 1.
//!
//! # Fonts
//!
//! Plot text is rasterised by plotters' `ab_glyph` backend from DejaVu Sans,
//! embedded in the binary by the `dejavu` crate (font under the free
//! Bitstream Vera / DejaVu licence), so the command needs no fontconfig and no
//! system fonts (the plots are `hand_plot`'s).

#[macro_use]
mod draw_png;
mod commands;
mod error;
mod output;

use std::io::Write;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::commands::{
    collide, control, demo, emg_force, eval, fk, fmu, grasp, grasp_bench, grasp_plan,
    grasp_quality, info, simulate, view, workspace,
};
use crate::error::CliResult;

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
    /// Joints, limits, couplings, frames, fingers, geometry and mass of a model.
    Info(info::InfoArgs),
    /// Forward kinematics: world pose of every fingertip at a posture.
    Fk(fk::FkArgs),
    /// Frame poses, Jacobians, dexterity and dynamics of a list of states (JSON).
    Eval(eval::EvalArgs),
    /// Sample the fingertip workspaces and plot them to a PNG.
    Workspace(workspace::WorkspaceArgs),
    /// Self-collision (and object) report at a posture.
    Collide(collide::CollideArgs),
    /// Simulate the dynamics under constant torques or a PD law (CSV, JSON, PNG).
    Simulate(simulate::SimulateArgs),
    /// A tour of the built-in seed hand: joints, poses, dexterity, workspace, collisions.
    Demo(demo::DemoArgs),
    /// Build FMI 2.0 / 3.0 co-simulation FMUs of a model.
    Fmu(fmu::FmuArgs),
    /// EMG → grip-force networks: train one, or print the evaluation reports.
    EmgForce(emg_force::EmgForceArgs),
    /// Force closure, Ferrari–Canny ε and wrench-space volume of a contact set.
    GraspQuality(grasp_quality::GraspQualityArgs),
    /// The papers' control experiments (RBF tracking, current-feedback grasp, hybrid glove + EMG).
    Control(control::ControlArgs),
    /// A 3D view of a model or a simulated run in one HTML page (three.js).
    View(view::ViewArgs),
    /// Grasp an object in simulation: close, hold under gravity, six pushes.
    Grasp(grasp::GraspArgs),
    /// Randomised grasp trials of the papers' objects: success rate per object.
    GraspBench(grasp_bench::GraspBenchArgs),
    /// Plan grasps of an object: palm poses, postures, contacts and ε, K best.
    GraspPlan(grasp_plan::GraspPlanArgs),
}

fn run(command: Command, out: &mut dyn Write) -> CliResult<()> {
    match command {
        Command::Info(args) => info::run(&args, out),
        Command::Fk(args) => fk::run(&args, out),
        Command::Eval(args) => eval::run(&args, out),
        Command::Workspace(args) => workspace::run(&args, out),
        Command::Collide(args) => collide::run(&args, out),
        Command::Demo(args) => demo::run(&args, out),
        Command::Simulate(args) => simulate::run(&args, out),
        Command::Fmu(args) => fmu::run(&args, out),
        Command::EmgForce(args) => emg_force::run(&args, out),
        Command::GraspQuality(args) => grasp_quality::run(&args, out),
        Command::Control(args) => control::run(&args, out),
        Command::View(args) => view::run(&args, out),
        Command::Grasp(args) => grasp::run(&args, out),
        Command::GraspBench(args) => grasp_bench::run(&args, out),
        Command::GraspPlan(args) => grasp_plan::run(&args, out),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let result = run(cli.command, &mut out).and_then(|()| Ok(out.flush()?));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
