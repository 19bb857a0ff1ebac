//! `dexhand simulate MODEL`: a fixed-step simulation of the hand under
//! constant joint torques and/or a joint-space PD law, written as CSV, JSON
//! and a PNG plot, with a short summary on standard output.
//!
//! The torque at time t is τ = τ_const + the `hand_control` law of
//! `--controller` tracking `--target` (PD by default: K_p (q_ref − q) −
//! K_d q̇, + G(q) with `--gravity-compensation`), held over each step of
//! [`hand_dynamics::Simulator`].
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
use hand_control::trajectory::JointTrajectory;
use hand_control::{
    model_pd_gains, CartesianImpedance, CartesianImpedanceConfig, ComputedTorque, ControlError,
    Controller, GainDesign, OperationalSpaceConfig, OperationalSpaceControl, Pid, PidConfig,
    Reference, State, DEFAULT_DAMPING_RATIO,
};
use hand_dynamics::{DynamicsData, HeldLaw, Simulator, Trajectory};
use hand_kinematics::{JointKind, Model};

use crate::commands::integrator_choice::{check_explicit_step, IntegratorChoice, StepCheck};
use crate::commands::tip_accuracy::fingertip_rmse;
use crate::commands::{parse_list, write_text};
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

/// The checked control law: τ = τ_const + the `hand_control` law tracking
/// the target (if any).
struct Control {
    constant: Vec<f64>,
    law: Option<(Box<dyn Controller>, Reference)>,
    /// The minimum-jerk path the reference follows (`--min-jerk`).
    path: Option<JointTrajectory>,
    data: DynamicsData,
}

impl Control {
    fn torque(
        &mut self,
        model: &Model,
        t: f64,
        q: &[f64],
        qd: &[f64],
        tau: &mut [f64],
    ) -> Result<(), ControlError> {
        if let Some((law, reference)) = &mut self.law {
            if let Some(path) = &self.path {
                let r = &mut *reference;
                path.trajectory()
                    .sample(t, &mut r.q, &mut r.qd, &mut r.qdd)?;
            }
            law.torque(model, &mut self.data, &State::new(t, q, qd), reference, tau)?;
        }
        for (t, c) in tau.iter_mut().zip(&self.constant) {
            *t += c;
        }
        Ok(())
    }
}

/// The law of `--controller` with its gains (checked by `hand_control`,
/// errors name the gain).
fn build_law(
    args: &SimulateArgs,
    model: &Model,
    (kp, kd): (&[f64], &[f64]),
) -> CliResult<Box<dyn Controller>> {
    let n = model.nq();
    let gains = |what: &str, e| CliError::control(what, e);
    Ok(match args.controller {
        LawChoice::Pd | LawChoice::Pid => {
            let mut config = PidConfig::uniform(model, 0.0, 0.0, 0.0);
            config.kp.copy_from_slice(kp);
            config.kd.copy_from_slice(kd);
            config.gravity_compensation = args.gravity_compensation;
            if args.controller == LawChoice::Pid {
                config.ki.fill(args.ki);
                config
                    .integral_limit
                    .fill(args.integral_limit.unwrap_or(f64::INFINITY));
                config.derivative_time_constant = args.derivative_filter;
            }
            Box::new(Pid::new(model, config).map_err(|e| gains("--kp/--ki/--kd", e))?)
        }
        LawChoice::ComputedTorque => {
            check_number("--omega", args.omega, false)?;
            let mut law = ComputedTorque::critically_damped(model, args.omega)
                .map_err(|e| gains("--omega", e))?;
            if args.integrator == IntegratorChoice::Implicit {
                law.set_implicit_damping_step(args.dt)
                    .map_err(|e| gains("--dt", e))?;
            }
            Box::new(law)
        }
        LawChoice::Impedance => {
            let mut config =
                CartesianImpedanceConfig::uniform(model, args.stiffness, args.tip_damping);
            config.null_stiffness = vec![args.null_kp; n];
            config.null_damping = vec![args.null_kd; n];
            Box::new(
                CartesianImpedance::new(model, config)
                    .map_err(|e| gains("--stiffness/--tip-damping/--null-kp/--null-kd", e))?,
            )
        }
        LawChoice::OperationalSpace => {
            check_number("--omega", args.omega, false)?;
            let config =
                OperationalSpaceConfig::for_model(model, args.omega, args.null_kp, args.null_kd);
            Box::new(
                OperationalSpaceControl::new(model, config)
                    .map_err(|e| gains("--controller operational-space", e))?,
            )
        }
    })
}

/// Parses `name=value,…` into a torque per coordinate (zero elsewhere),
/// naming an unknown coordinate, a repeated one or a bad value.
pub fn parse_torques(model: &Model, text: &str) -> CliResult<Vec<f64>> {
    let mut tau = vec![0.0; model.nq()];
    let mut seen = vec![false; model.nq()];
    for entry in text.split(',').map(str::trim).filter(|e| !e.is_empty()) {
        let Some((name, value)) = entry.split_once('=') else {
            return Err(CliError::argument(
                "--torque",
                format!("entry `{entry}` is not `coordinate=value`"),
            ));
        };
        let name = name.trim();
        let Some(index) = model.coordinates().iter().position(|c| c.name == name) else {
            let names: Vec<&str> = model
                .coordinates()
                .iter()
                .map(|c| c.name.as_str())
                .collect();
            return Err(CliError::argument(
                "--torque",
                format!("unknown coordinate `{name}` (known: {})", names.join(", ")),
            ));
        };
        let value: f64 = value.trim().parse().map_err(|_| {
            CliError::argument(
                "--torque",
                format!("value `{}` of `{name}` is not a number", value.trim()),
            )
        })?;
        if !value.is_finite() {
            return Err(CliError::argument(
                "--torque",
                format!("value of `{name}` is {value}, not finite"),
            ));
        }
        if seen[index] {
            return Err(CliError::argument(
                "--torque",
                format!("coordinate `{name}` given twice"),
            ));
        }
        seen[index] = true;
        tau[index] = value;
    }
    Ok(tau)
}

/// A posture argument: nq finite values.
fn parse_posture(model: &Model, argument: &str, text: &str) -> CliResult<Vec<f64>> {
    let q = parse_list(argument, text)?;
    model.check_configuration(argument, &q)?;
    Ok(q)
}

/// A finite number argument, positive when `positive`, else ≥ 0.
fn check_number(argument: &str, value: f64, positive: bool) -> CliResult<()> {
    let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
    if ok {
        Ok(())
    } else {
        let need = if positive { "> 0" } else { "≥ 0" };
        Err(CliError::argument(
            argument,
            format!("{value} must be finite and {need}"),
        ))
    }
}

/// Runs the simulation, writes the requested files and prints the summary.
pub fn run(args: &SimulateArgs, out: &mut dyn Write) -> CliResult<()> {
    check_number("--dt", args.dt, true)?;
    check_number("--duration", args.duration, true)?;
    for (name, value) in [("--kp", args.kp), ("--kd", args.kd)] {
        if let Some(value) = value {
            check_number(name, value, false)?;
        }
    }
    let model = crate::commands::load_model_with(&args.model, &args.model_options)?;
    let pd = pd_gains(args, &model, out)?;
    let constant = match &args.torque {
        Some(text) => parse_torques(&model, text)?,
        None => vec![0.0; model.nq()],
    };
    let law = match &args.target {
        Some(text) => {
            let target = parse_posture(&model, "--target", text)?;
            let reference =
                Reference::hold(&model, &target).map_err(|e| CliError::control("--target", e))?;
            Some((build_law(args, &model, (&pd.0, &pd.1))?, reference))
        }
        None if args.gravity_compensation => {
            // G(q) alone: the PD + gravity law with zero gains.
            let n = model.nq();
            let pid = Pid::pd_gravity(&model, &vec![0.0; n], &vec![0.0; n])
                .map_err(|e| CliError::control("--gravity-compensation", e))?;
            Some((Box::new(pid) as Box<dyn Controller>, Reference::new(&model)))
        }
        None => None,
    };
    let mut sim = Simulator::new(model.clone(), args.integrator.into(), args.dt)
        .map_err(|e| CliError::dynamics("--dt", e))?;
    if let Some(text) = &args.q0 {
        let q0 = parse_posture(&model, "--q0", text)?;
        sim.set_state(&q0, &vec![0.0; model.nq()])
            .map_err(|e| CliError::dynamics("--q0", e))?;
    }
    let path = match (args.min_jerk, &args.target) {
        (None, _) => None,
        (Some(_), None) => {
            return Err(CliError::argument(
                "--min-jerk",
                "needs --target, the end of the path",
            ))
        }
        (Some(duration), Some(text)) => {
            check_number("--min-jerk", duration, true)?;
            let target = parse_posture(&model, "--target", text)?;
            Some(
                JointTrajectory::rest_to_rest(&model, sim.q(), &target, 0.0, duration)
                    .map_err(|e| CliError::control("--min-jerk", e))?,
            )
        }
    };
    let mut controller = Control {
        constant,
        law,
        path,
        data: DynamicsData::new(&model),
    };
    let (kp, kd) = feedback_gains(args, &pd);
    if args.integrator == IntegratorChoice::Implicit {
        sim.set_linear_feedback(&kp, &kd)
            .map_err(|e| CliError::dynamics("--kp/--kd", e))?;
    } else {
        choose_substeps(args, &model, &mut sim, &kp, &kd, out)?;
    }
    let trajectory = sim
        .try_run(args.duration, |t, q, qd, tau| {
            controller.torque(&model, t, q, qd, tau)
        })
        .map_err(|e| CliError::control("simulation", e))?;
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
            model.name,
            args.duration,
            args.dt,
            sim.integrator_kind()
        );
        draw_png!(
            path,
            crate::commands::simulate_plot::plot_trajectory,
            &title,
            &model,
            &trajectory
        )?;
    }
    print_summary(&model, &sim, &trajectory, out)?;
    if let Some(path) = &controller.path {
        let rmse = fingertip_rmse(&model, &trajectory, path)?;
        writeln!(
            out,
            "fingertip RMSE against the forward kinematics of the minimum-jerk reference:"
        )?;
        for (finger, e) in model.fingers().iter().zip(rmse) {
            writeln!(out, "  {:<16} {:.6} mm", finger.name, 1e3 * e)?;
        }
    }
    Ok(())
}

/// The PD / PID gains per coordinate: --kp / --kd on every coordinate, else
/// `hand_control::model_pd_gains` at ω_n = --omega, ζ = 1, said on `out`
/// (with the model's warnings) when the law is pd or pid and has a target.
fn pd_gains(
    args: &SimulateArgs,
    model: &Model,
    out: &mut dyn Write,
) -> CliResult<(Vec<f64>, Vec<f64>)> {
    let n = model.nq();
    let uses_pd =
        matches!(args.controller, LawChoice::Pd | LawChoice::Pid) && args.target.is_some();
    if let (Some(kp), Some(kd)) = (args.kp, args.kd) {
        return Ok((vec![kp; n], vec![kd; n]));
    }
    check_number("--omega", args.omega, false)?;
    let design = GainDesign {
        omega: args.omega,
        zeta: DEFAULT_DAMPING_RATIO,
    };
    let derived = model_pd_gains(model, design)
        .map_err(|e| CliError::control("--omega", e))?
        .with_uniform(args.kp, args.kd);
    if uses_pd {
        for warning in &derived.warnings {
            writeln!(out, "warning: {warning}")?;
        }
        writeln!(
            out,
            "note: default PD gains from the model, {}",
            derived.summary()
        )?;
    }
    Ok((derived.kp, derived.kd))
}

/// The PD gains (K_p, K_d) the integrator may treat as its linear
/// feedback: those of `--controller pd|pid` with a target (K_d only without
/// a derivative filter, which delays the derivative term), else zero.
fn feedback_gains(args: &SimulateArgs, (kp, kd): &(Vec<f64>, Vec<f64>)) -> (Vec<f64>, Vec<f64>) {
    let zero = vec![0.0; kp.len()];
    match (args.controller, &args.target) {
        (LawChoice::Pd, Some(_)) => (kp.clone(), kd.clone()),
        (LawChoice::Pid, Some(_)) if args.derivative_filter == 0.0 => (kp.clone(), kd.clone()),
        (LawChoice::Pid, Some(_)) => (kp.clone(), zero),
        _ => (zero.clone(), zero),
    }
}

/// For an explicit scheme: the stable step h* of `stable_step` at the
/// initial posture with the gains (K_p, K_d); when --dt > h*, k = ⌈dt / h*⌉
/// sub-steps of dt / k, said on `out`. A loop unstable at every step (or a
/// failing analysis) is reported and the run goes ahead at --dt.
fn choose_substeps(
    args: &SimulateArgs,
    model: &Model,
    sim: &mut Simulator,
    kp: &[f64],
    kd: &[f64],
    out: &mut dyn Write,
) -> CliResult<()> {
    let kind = sim.integrator_kind();
    let q0 = sim.q().to_vec();
    let law = if kp.iter().chain(kd).all(|g| *g == 0.0) {
        HeldLaw::Passive
    } else {
        HeldLaw::Pd { kp, kd }
    };
    match check_explicit_step(model, &q0, law, kind, args.dt, "--dt")? {
        StepCheck::Split { bound, substeps } => {
            sim.set_substeps(substeps)
                .map_err(|e| CliError::dynamics("--dt", e))?;
            writeln!(
                out,
                "note: --dt {} s is above the stable step {bound:.3e} s of {} \
                 (the PD loop); integrating with {substeps} sub-steps of {:.3e} s \
                 (trajectory recorded every {} s; --integrator implicit needs none)",
                args.dt,
                kind.label(),
                args.dt / substeps as f64,
                args.dt
            )?;
        }
        StepCheck::Stable => {}
        StepCheck::Unknown(reason) | StepCheck::Unstable(reason) => writeln!(
            out,
            "warning: no stable step for {} at the initial posture ({reason}); running at --dt",
            kind.label()
        )?,
    }
    Ok(())
}

/// Final posture, energies, grasp energy and applied work.
fn print_summary(
    model: &Model,
    sim: &Simulator,
    trajectory: &Trajectory,
    out: &mut dyn Write,
) -> CliResult<()> {
    let grasp = trajectory
        .grasp_energy(model)
        .map_err(|e| CliError::dynamics("grasp energy", e))?;
    let work = trajectory
        .applied_work()
        .map_err(|e| CliError::dynamics("applied work", e))?;
    let last = trajectory.len() - 1;
    writeln!(
        out,
        "model {}: {} steps of {} s ({:?}), t = {:.6} s",
        model.name,
        last,
        sim.dt(),
        sim.integrator_kind(),
        sim.time()
    )?;
    writeln!(out, "final posture:")?;
    for (i, c) in model.coordinates().iter().enumerate() {
        let (q, qd) = (sim.q()[i], sim.qd()[i]);
        if model.joints()[c.joint].kind == JointKind::Revolute {
            writeln!(
                out,
                "  {:<16} q = {:>10.4} deg ({:>9.5} rad)  qd = {:>10.5} rad/s",
                c.name,
                q.to_degrees(),
                q,
                qd
            )?;
        } else {
            writeln!(
                out,
                "  {:<16} q = {:>10.4} mm  qd = {:>10.5} m/s",
                c.name,
                1e3 * q,
                qd
            )?;
        }
    }
    let (t0, v0) = (trajectory.kinetic[0], trajectory.potential[0]);
    let (t1, v1) = (trajectory.kinetic[last], trajectory.potential[last]);
    writeln!(
        out,
        "energy: kinetic {t1:.6e} J, potential {v1:.6e} J, total {:.6e} J (start {:.6e} J)",
        t1 + v1,
        t0 + v0
    )?;
    writeln!(
        out,
        "grasp energy (trapezoidal Σ∫τ·qd dt) {grasp:.6e} J, applied work {work:.6e} J"
    )?;
    Ok(())
}
