//! `dexhand simulate MODEL`: a fixed-step simulation of the hand under
//! constant joint torques and/or a joint-space PD law, written as CSV, JSON
//! and a PNG plot, with a short summary on standard output.
//!
//! The torque at time t is τ = τ_const + the `hand_control` law of
//! `--controller` tracking `--target` (PD by default: K_p (q_ref − q) −
//! K_d q̇, + G(q) with `--gravity-compensation`), held over each step of
//! [`hand_dynamics::Simulator`].
//!
//! The run is `hand_experiments::simulation::run_simulation`; this command
//! parses its arguments and prints its report.
//!
//! The default integrator is implicit in the velocity
//! ([`hand_dynamics::IntegratorKind::ImplicitVelocity`]): joint damping, and the PD gains of
//! `--controller pd|pid` passed to it as its linear feedback, are integrated
//! implicitly, so light links with URDF damping (b / M ~ 10⁶ s⁻¹) and stiff
//! gains stay stable at 1 ms. With `rk4` or `euler` the step is checked
//! against [`hand_dynamics::stable_step`] at the initial posture (with the PD
//! gains for pd/pid, passive otherwise); a `--dt` above that bound is split
//! into sub-steps below it (the controller runs at every sub-step, the
//! trajectory is recorded every `--dt`), and the summary says so.

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use hand_experiments::simulation::{
    run_simulation, SimulationConfig, SimulationLaw, SimulationReport, SimulationRun, StepSplit,
};
use hand_experiments::ExperimentError;
use hand_kinematics::Model;

use crate::commands::control::experiment_error::experiment_error;
use crate::commands::integrator_choice::IntegratorChoice;
use crate::commands::{parse_coordinate_values, parse_list, write_text};
use crate::error::{CliError, CliResult};

/// The control law chosen on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LawChoice {
    /// τ = K_p e − K_d q̇ (+ G).
    Pd,
    /// PID with clamped integral and filtered derivative (+ G).
    Pid,
    /// τ = M (K_p e + K_d ė) + C q̇ + G.
    ComputedTorque,
    /// Fingertip impedance at the target's fingertips (+ G).
    Impedance,
    /// Khatib operational-space control of the fingertip positions.
    OperationalSpace,
}

/// Arguments of `dexhand simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Built-in model name, D-H hand file (.toml/.json) or .urdf.
    pub model: String,
    /// Fingertip overrides and mesh strictness.
    #[command(flatten)]
    pub model_options: crate::commands::ModelOptions,
    /// Simulated time (s).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub duration: f64,
    /// Time step (s).
    #[arg(long, default_value_t = 0.001, allow_hyphen_values = true)]
    pub dt: f64,
    /// Integration scheme: implicit (default; damping and PD gains
    /// implicit), rk4 or euler (sub-stepped below `stable_step` when --dt
    /// is above it).
    #[arg(long, value_enum, default_value_t = IntegratorChoice::Implicit)]
    pub integrator: IntegratorChoice,
    /// Initial posture, comma-separated (rad or m, nq values; neutral if absent).
    #[arg(long, allow_hyphen_values = true)]
    pub q0: Option<String>,
    /// Constant torques per coordinate: `name=value,…` (N·m or N; others 0).
    #[arg(long, allow_hyphen_values = true)]
    pub torque: Option<String>,
    /// PD target posture q_ref, comma-separated (rad or m, nq values).
    #[arg(long, allow_hyphen_values = true)]
    pub target: Option<String>,
    /// Track a rest-to-rest minimum-jerk path from the initial posture to
    /// --target over this time (s) instead of a step to it; the summary
    /// then gives each fingertip's RMSE against the forward kinematics of
    /// the path (paper 001's accuracy figure).
    #[arg(long, allow_hyphen_values = true)]
    pub min_jerk: Option<f64>,
    /// Proportional gain K_p of the PD law (N·m/rad), the same on every
    /// coordinate; default from the model per coordinate,
    /// K_p,i = M_ii ω² at ω = --omega (`hand_control::model_pd_gains`,
    /// capped by the effort limit). An explicit step with the torque held
    /// over it is stable below h* ≈ min(2 λ_min(M) / K_d, 2 K_d / K_p)
    /// (`hand_dynamics::stable_step` computes it with gravity).
    #[arg(long, allow_hyphen_values = true)]
    pub kp: Option<f64>,
    /// Derivative gain K_d of the PD law (N·m·s/rad), the same on every
    /// coordinate; default from the model, K_d,i = 2 ω M_ii − b_i (ζ = 1).
    #[arg(long, allow_hyphen_values = true)]
    pub kd: Option<f64>,
    /// Add the gravity torque G(q) to the PD or PID law (exact set-point
    /// regulation; the other laws compensate gravity themselves).
    #[arg(long)]
    pub gravity_compensation: bool,
    /// The law that tracks `--target` (`hand_control`): pd and pid use
    /// --kp/--kd/--ki; computed-torque and operational-space --omega;
    /// impedance --stiffness/--tip-damping at the target's fingertips;
    /// impedance and operational-space add --null-kp/--null-kd posture.
    #[arg(long, value_enum, default_value_t = LawChoice::Pd)]
    pub controller: LawChoice,
    /// Integral gain K_i of the PID (N·m/(rad·s)).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub ki: f64,
    /// Bound of the PID's integral state (rad·s; default none).
    #[arg(long, allow_hyphen_values = true)]
    pub integral_limit: Option<f64>,
    /// Time constant of the PID's derivative filter (s; 0: none).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub derivative_filter: f64,
    /// Natural frequency ω (rad/s) of the computed-torque and
    /// operational-space error dynamics (K_p = ω², K_d = 2ω).
    #[arg(long, default_value_t = 20.0, allow_hyphen_values = true)]
    pub omega: f64,
    /// Fingertip stiffness of the impedance law (N/m).
    #[arg(long, default_value_t = 200.0, allow_hyphen_values = true)]
    pub stiffness: f64,
    /// Fingertip damping of the impedance law (N·s/m).
    #[arg(long, default_value_t = 2.0, allow_hyphen_values = true)]
    pub tip_damping: f64,
    /// Null-space posture stiffness (N·m/rad) of impedance / operational space.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub null_kp: f64,
    /// Null-space posture damping (N·m·s/rad) of impedance / operational space.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub null_kd: f64,
    /// Write the trajectory as CSV here.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write the trajectory as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write a PNG plot of q(t) and the energies here.
    #[arg(long)]
    pub png: Option<PathBuf>,
}

/// The field of [`SimulationConfig`] (or the stage) an error names, as
/// the argument it comes from.
fn argument(field: &'static str) -> &'static str {
    match field {
        "dt" => "--dt",
        "duration" => "--duration",
        "kp" => "--kp",
        "kd" => "--kd",
        "omega" => "--omega",
        "q0" => "--q0",
        "target" => "--target",
        "constant_torque" => "--torque",
        "min_jerk" => "--min-jerk",
        "pid gains" => "--kp/--ki/--kd",
        "impedance gains" => "--stiffness/--tip-damping/--null-kp/--null-kd",
        "operational space" => "--controller operational-space",
        "gravity_compensation" => "--gravity-compensation",
        "linear feedback" => "--kp/--kd",
        other => other,
    }
}

/// A run error as the command reports it: a step that needs more
/// sub-steps than an explicit scheme takes names `--dt` and the way out.
fn simulation_error(e: ExperimentError) -> CliError {
    match e {
        ExperimentError::Dynamics {
            input: "explicit step",
            source,
        } => CliError::argument("--dt", format!("{source} (--integrator implicit)")),
        e => experiment_error(e, argument),
    }
}

/// The configuration the arguments describe (postures and torques parsed
/// against `model`, each error naming its argument).
fn config(args: &SimulateArgs, model: &Model) -> CliResult<SimulationConfig> {
    if args.min_jerk.is_some() && args.target.is_none() {
        return Err(CliError::argument(
            "--min-jerk",
            "needs --target, the end of the path",
        ));
    }
    let posture = |argument: &str, text: &Option<String>| -> CliResult<Option<Vec<f64>>> {
        text.as_deref()
            .map(|text| {
                let q = parse_list(argument, text)?;
                model.check_configuration(argument, &q)?;
                Ok(q)
            })
            .transpose()
    };
    let mut config = SimulationConfig::default();
    config.duration = args.duration;
    config.dt = args.dt;
    config.integrator = args.integrator.into();
    config.q0 = posture("--q0", &args.q0)?;
    config.constant_torque = args
        .torque
        .as_deref()
        .map(|text| parse_coordinate_values(model, "--torque", text))
        .transpose()?;
    config.target = posture("--target", &args.target)?;
    config.min_jerk = args.min_jerk;
    config.law = match args.controller {
        LawChoice::Pd => SimulationLaw::Pd,
        LawChoice::Pid => SimulationLaw::Pid,
        LawChoice::ComputedTorque => SimulationLaw::ComputedTorque,
        LawChoice::Impedance => SimulationLaw::Impedance,
        LawChoice::OperationalSpace => SimulationLaw::OperationalSpace,
    };
    config.kp = args.kp;
    config.kd = args.kd;
    config.gravity_compensation = args.gravity_compensation;
    config.ki = args.ki;
    config.integral_limit = args.integral_limit;
    config.derivative_filter = args.derivative_filter;
    config.omega = args.omega;
    config.stiffness = args.stiffness;
    config.tip_damping = args.tip_damping;
    config.null_kp = args.null_kp;
    config.null_kd = args.null_kd;
    Ok(config)
}

/// Runs the simulation, writes the requested files and prints the summary.
pub fn run(args: &SimulateArgs, out: &mut dyn Write) -> CliResult<()> {
    let model = crate::commands::load_model_with(&args.model, &args.model_options)?;
    let config = config(args, &model)?;
    let SimulationRun { report, trajectory } =
        run_simulation(&model, &config).map_err(simulation_error)?;
    print_notes(&report, out)?;
    if let Some(path) = &args.csv {
        let mut bytes = Vec::new();
        trajectory
            .to_csv(&mut bytes)
            .map_err(|e| CliError::dynamics("trajectory CSV", e))?;
        write_text("trajectory CSV", path, &String::from_utf8_lossy(&bytes))?;
    }
    if let Some(path) = &args.json {
        let json = trajectory
            .to_json()
            .map_err(|e| CliError::dynamics("trajectory JSON", e))?;
        write_text("trajectory JSON", path, &json)?;
    }
    if let Some(path) = &args.png {
        let title = format!(
            "{}: {:.3} s, dt = {} s, {:?}",
            model.name, args.duration, args.dt, report.integrator
        );
        draw_png!(
            path,
            hand_plot::plot_trajectory,
            &title,
            &model,
            &trajectory
        )?;
    }
    write!(out, "{report}")?;
    Ok(())
}

/// The default gains and the step split the run chose.
fn print_notes(report: &SimulationReport, out: &mut dyn Write) -> CliResult<()> {
    if let Some(gains) = &report.default_gains {
        for warning in &gains.warnings {
            writeln!(out, "warning: {warning}")?;
        }
        writeln!(
            out,
            "note: default PD gains from the model, {}",
            gains.summary
        )?;
    }
    let label = report.integrator.label();
    match &report.step_split {
        StepSplit::Split { bound, substeps } => writeln!(
            out,
            "note: --dt {} s is above the stable step {bound:.3e} s of {label} \
             (the PD loop); integrating with {substeps} sub-steps of {:.3e} s \
             (trajectory recorded every {} s; --integrator implicit needs none)",
            report.dt,
            report.dt / *substeps as f64,
            report.dt
        )?,
        StepSplit::Unknown { reason } | StepSplit::Unstable { reason } => writeln!(
            out,
            "warning: no stable step for {label} at the initial posture ({reason}); running at --dt"
        )?,
        _ => {}
    }
    Ok(())
}
