//! `dexhand fmu build MODEL --fmi 2|3 [--controller none|pd|computed-torque]
//! [--integrator implicit|rk4|euler] [--interface co-simulation|model-exchange|both]
//! -o X.fmu`: writes the FMI FMU of a model (see `hand_fmu::package`):
//! co-simulation by default, model exchange (continuous states q, q̇, the
//! joint stops as state events, directional derivatives) or both in one
//! FMU.
//!
//! The default integrator is implicit in the velocity at 1 ms (one step
//! per 1 ms communication step; joint damping and the PD gains implicit).
//! With `rk4` or `euler` the internal step (default 0.1 ms) is checked
//! against [`hand_dynamics::stable_step`] at the FMU's start posture (with
//! the PD gains for `pd`, passive otherwise) and divided down below it when
//! it is above, which the command says.
//!
//! The FMU's shared library is the one given by `--library`, else the file
//! `$DEXHAND_FMU_LIBRARY` names, else the FMU runtime built into `dexhand`
//! (hand-cli's build script builds hand-fmu's `cdylib` from the same
//! sources and embeds its bytes), so an installed `dexhand` needs nothing
//! beside it.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use hand_dynamics::StepCheck;
use hand_fmu::model_description::{fmi2_guid, fmi3_token};
use hand_fmu::package::fmu_bytes;
use hand_fmu::{Controller, FmiVersion, Gains, Interface, Package, Settings, VariableTable};
use hand_kinematics::Model;

pub use crate::commands::fmu_choices::{ControllerArg, InterfaceArg};
use crate::commands::fmu_library::library;
use crate::commands::integrator_choice::IntegratorChoice;
use crate::commands::load_model_with;
use crate::error::{CliError, CliResult};

/// Arguments of `dexhand fmu`.
#[derive(Debug, Args)]
pub struct FmuArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: FmuCommand,
}

/// Subcommands of `dexhand fmu`.
#[derive(Debug, Subcommand)]
pub enum FmuCommand {
    /// Write the FMU (co-simulation, model exchange or both) of a model.
    Build(FmuBuildArgs),
}

/// Arguments of `dexhand fmu build`.
#[derive(Debug, Args)]
pub struct FmuBuildArgs {
    /// Built-in model name, D-H hand file (.toml/.json) or .urdf.
    pub model: String,
    /// Fingertip overrides and mesh strictness.
    #[command(flatten)]
    pub model_options: crate::commands::ModelOptions,
    /// FMI version: 2 (FMI 2.0) or 3 (FMI 3.0).
    #[arg(long, default_value_t = 2)]
    pub fmi: u32,
    /// Controller around the plant.
    #[arg(long, value_enum, default_value_t = ControllerArg::None)]
    pub controller: ControllerArg,
    /// FMI interface: co-simulation (default), model-exchange, or both in
    /// one FMU. The integrator and step apply to co-simulation only.
    #[arg(long, value_enum, default_value_t = InterfaceArg::CoSimulation)]
    pub interface: InterfaceArg,
    /// Integration scheme: implicit (default; damping and PD gains
    /// implicit), rk4 or euler (the step divided down below `stable_step`
    /// when it is above).
    #[arg(long, value_enum, default_value_t = IntegratorChoice::Implicit)]
    pub integrator: IntegratorChoice,
    /// Internal step (s); default 1e-3 for implicit, 1e-4 for rk4 and euler.
    #[arg(long, allow_hyphen_values = true)]
    pub step: Option<f64>,
    /// Default proportional gain kp on every coordinate: N·m/rad for pd
    /// (default per coordinate from the model, k_p,i = M_ii ω_n² with
    /// ω_n = 20 rad/s, capped by effort / range: `hand_control::model_pd_gains`),
    /// 1/s² for computed-torque (default ω_n² = 400).
    #[arg(long, allow_hyphen_values = true)]
    pub kp: Option<f64>,
    /// Default derivative gain kd on every coordinate: N·m·s/rad for pd
    /// (default per coordinate k_d,i = 2 ζ ω_n M_ii − b_i, ζ = 1), 1/s for
    /// computed-torque (default 2 ζ ω_n = 40).
    #[arg(long, allow_hyphen_values = true)]
    pub kd: Option<f64>,
    /// With an explicit integrator, write the FMU even when no internal step
    /// is stable for the loop built (by default an error: such an FMU fails
    /// within its first steps in every importer).
    #[arg(long)]
    pub allow_unstable_step: bool,
    /// Stop time (s) of the default experiment in modelDescription.xml; default 1.
    #[arg(long, allow_hyphen_values = true)]
    pub stop_time: Option<f64>,
    /// The FMU runtime library to package instead of the one built into
    /// dexhand (overrides $DEXHAND_FMU_LIBRARY too).
    #[arg(long)]
    pub library: Option<PathBuf>,
    /// Output .fmu file.
    #[arg(short, long)]
    pub out: PathBuf,
}

/// Runs `dexhand fmu …`.
pub fn run(args: &FmuArgs, out: &mut dyn Write) -> CliResult<()> {
    match &args.command {
        FmuCommand::Build(build) => run_build(build, out),
    }
}

/// The FMI version of `--fmi`.
pub fn fmi_version(fmi: u32) -> CliResult<FmiVersion> {
    match fmi {
        2 => Ok(FmiVersion::Fmi2),
        3 => Ok(FmiVersion::Fmi3),
        other => Err(CliError::argument(
            "--fmi",
            format!("FMI version {other} is not supported (use 2 or 3)"),
        )),
    }
}

/// `Settings::for_model` (the controller's default gains derived from
/// `model`, the integrator's default step) with any given step, gains and
/// stop time, checked (step and stop time > 0, gains ≥ 0, all finite); the
/// derivation's warnings (joints with `effort="0"`) are said on `out`.
pub fn settings(args: &FmuBuildArgs, model: &Model, out: &mut dyn Write) -> CliResult<Settings> {
    let (mut s, derived) = Settings::for_model(
        model,
        args.controller.into(),
        args.integrator.into(),
        Default::default(),
    )
    .map_err(|e| CliError::argument("MODEL", e.to_string()))?;
    if let Some(derived) = derived {
        for warning in &derived.warnings {
            writeln!(out, "warning: {warning}")?;
        }
    }
    for (given, field) in [(args.step, &mut s.step), (args.stop_time, &mut s.stop_time)] {
        if let Some(value) = given {
            *field = value;
        }
    }
    let mut s = s.with_uniform_gains(args.kp, args.kd);
    s.interface = args.interface.into();
    s.check()
        .map_err(|e| CliError::argument("--step/--kp/--kd/--stop-time", e.to_string()))?;
    Ok(s)
}

/// For an explicit scheme: the internal step divided by k = ⌈step / h*⌉
/// when it is above the stable step h* at the FMU's start posture
/// ([`Settings::fit_explicit_step`]), said on `out`. No stable step is an
/// error naming the reason, unless `allow_unstable` (a warning, the step
/// kept).
fn fit_explicit_step(
    model: &Model,
    s: &mut Settings,
    allow_unstable: bool,
    out: &mut dyn Write,
) -> CliResult<()> {
    let given = s.step;
    match s.fit_explicit_step(model, allow_unstable).map_err(|e| {
        CliError::argument(
            "--integrator",
            format!("{e} (--integrator implicit, or --allow-unstable-step to write it anyway)"),
        )
    })? {
        StepCheck::Split { bound, substeps } => writeln!(
            out,
            "note: step {given} s is above the stable step {bound:.3e} s of {} at the start \
             posture; the FMU steps at {:.3e} s ({substeps} per {given} s; \
             --integrator implicit needs none)",
            s.integrator.label(),
            s.step,
        )?,
        StepCheck::Stable => {}
        StepCheck::Unknown(reason) | StepCheck::Unstable(reason) => writeln!(
            out,
            "warning: no stable step for {} at the start posture ({reason}); keeping {} s",
            s.integrator.label(),
            s.step
        )?,
    }
    Ok(())
}

/// Builds the FMU and prints its file, FMI version, variable count and GUID.
pub fn run_build(args: &FmuBuildArgs, out: &mut dyn Write) -> CliResult<()> {
    let version = fmi_version(args.fmi)?;
    let model = load_model_with(&args.model, &args.model_options)?;
    let mut settings = settings(args, &model, out)?;
    if settings.interface.co_simulation() {
        fit_explicit_step(&model, &mut settings, args.allow_unstable_step, out)?;
    }
    let library = library(args.library.as_deref())?;
    let package =
        Package::new(model, settings).map_err(|e| CliError::argument("MODEL", e.to_string()))?;
    let bytes =
        fmu_bytes(&package, &library.bytes, version).map_err(|e| write_error(&args.out, e))?;
    std::fs::write(&args.out, bytes).map_err(|e| CliError::Write {
        what: "FMU".into(),
        path: args.out.display().to_string(),
        source: e.into(),
    })?;
    let variables = VariableTable::new(&package.model, &package.settings).len();
    let (label, guid) = match version {
        FmiVersion::Fmi2 => ("FMI 2.0", fmi2_guid(&package)),
        FmiVersion::Fmi3 => ("FMI 3.0", fmi3_token(&package)),
    };
    writeln!(out, "wrote {}", args.out.display())?;
    let interface = match package.settings.interface {
        Interface::CoSimulation => "co-simulation",
        Interface::ModelExchange => "model exchange",
        Interface::Both => "co-simulation and model exchange",
    };
    writeln!(
        out,
        "  model {} ({} coordinates), {label} {interface}, controller {:?}",
        package.model.name,
        package.model.nq(),
        package.settings.controller
    )?;
    if package.settings.interface.co_simulation() {
        writeln!(
            out,
            "  {} step {:?} s, stop time {:?} s",
            package.settings.integrator.label(),
            package.settings.step,
            package.settings.stop_time
        )?;
    } else {
        writeln!(out, "  stop time {:?} s", package.settings.stop_time)?;
    }
    if package.settings.interface.model_exchange() {
        let table = VariableTable::new(&package.model, &package.settings);
        writeln!(
            out,
            "  {} continuous states, {} event indicators (joint stops)",
            table.states().count(),
            table.event_indicators().count()
        )?;
    }
    if package.settings.controller != Controller::None {
        write_gains(&package, out)?;
    }
    writeln!(out, "  {variables} variables, guid {guid}")?;
    writeln!(out, "  library {}", library.origin)?;
    Ok(())
}

/// The default gains, one line per coordinate when they differ
/// (`  gains (k_p = …): ` then `    c: kp …, kd …`).
fn write_gains(package: &Package, out: &mut dyn Write) -> CliResult<()> {
    let s = &package.settings;
    let origin = s.gains_origin.as_deref().unwrap_or("given with --kp/--kd");
    let (kp_unit, kd_unit) = match s.controller {
        Controller::ComputedTorque => ("1/s²", "1/s"),
        _ => ("N·m/rad", "N·m·s/rad"),
    };
    match (&s.kp, &s.kd) {
        (Gains::Uniform(kp), Gains::Uniform(kd)) => writeln!(
            out,
            "  gains kp {kp} {kp_unit}, kd {kd} {kd_unit} ({origin})"
        )?,
        _ => {
            let n = package.model.nq();
            let (kp, kd) = (s.kp.per_coordinate(n), s.kd.per_coordinate(n));
            writeln!(out, "  gains ({origin}), {kp_unit} and {kd_unit}:")?;
            for (c, (p, d)) in package.model.coordinates().iter().zip(kp.iter().zip(&kd)) {
                writeln!(out, "    {}: kp {p:.4e}, kd {d:.4e}", c.name)?;
            }
        }
    }
    Ok(())
}

fn write_error(path: &Path, e: hand_fmu::FmuError) -> CliError {
    CliError::Write {
        what: "FMU".into(),
        path: path.display().to_string(),
        source: e.into(),
    }
}
