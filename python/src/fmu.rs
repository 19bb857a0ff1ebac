//! `dexhand.fmu.build`: the FMU of a model (co-simulation, model exchange
//! or both), written by hand-fmu's packager exactly as `dexhand fmu build`
//! writes it.

use std::path::PathBuf;

use hand_dynamics::StepCheck;
use hand_fmu::model_description::{fmi2_guid, fmi3_token};
use hand_fmu::package::{build_fmu_with, LIBRARY_ENV};
use hand_fmu::{
    Controller, FmiVersion, FmuError, Gains, InputError, Interface, Package, Settings,
    VariableTable,
};
use pyo3::exceptions::PyUserWarning;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{error, Kind};
use crate::model::PyModel;

/// A hand-fmu error as a `dexhand.Error` subclass; a bad setting names
/// the Python option (`step`, `kp`, `kd`, `stop_time`).
fn from_fmu(e: FmuError) -> PyErr {
    match &e {
        FmuError::Input(InputError::InvalidParameter { what, reason }) => {
            let option = what.strip_prefix("settings.").unwrap_or(what);
            error(Kind::Input, format!("{option}: {reason}"))
        }
        _ => error(Kind::Base, e.to_string()),
    }
}

/// Issues a Python `UserWarning` with `message`.
fn user_warning(py: Python<'_>, message: String) -> PyResult<()> {
    PyErr::warn(
        py,
        &py.get_type::<PyUserWarning>(),
        &std::ffi::CString::new(message)?,
        1,
    )
}

/// The controller named `name`.
fn controller(name: &str) -> PyResult<Controller> {
    match name {
        "none" => Ok(Controller::None),
        "pd" => Ok(Controller::Pd),
        "computed_torque" => Ok(Controller::ComputedTorque),
        other => Err(error(
            Kind::Input,
            format!("controller must be none, pd or computed_torque, got {other:?}"),
        )),
    }
}

/// The FMI interfaces named `name`.
fn interface(name: &str) -> PyResult<Interface> {
    match name {
        "co_simulation" => Ok(Interface::CoSimulation),
        "model_exchange" => Ok(Interface::ModelExchange),
        "both" => Ok(Interface::Both),
        other => Err(error(
            Kind::Input,
            format!("interface must be co_simulation, model_exchange or both, got {other:?}"),
        )),
    }
}

/// The FMI version `version`.
fn fmi_version(version: i64) -> PyResult<FmiVersion> {
    match version {
        2 => Ok(FmiVersion::Fmi2),
        3 => Ok(FmiVersion::Fmi3),
        other => Err(error(
            Kind::Input,
            format!("fmi_version must be 2 or 3, got {other}"),
        )),
    }
}

/// Where cargo built hand-fmu's shared library with this extension (see
/// build.rs).
const BUILT_LIBRARY: &str = env!("DEXHAND_BUILT_FMU_LIBRARY");

/// The FMU's shared library: the file `library` when given, else the file
/// `$DEXHAND_FMU_LIBRARY` names, else the one built with this extension;
/// an error naming the option, the variable or the missing file.
fn shared_library(library: Option<PathBuf>) -> PyResult<PathBuf> {
    let (path, what) = match library {
        Some(path) => (path, "library"),
        None => match std::env::var_os(LIBRARY_ENV) {
            Some(path) => (PathBuf::from(path), LIBRARY_ENV),
            None => (PathBuf::from(BUILT_LIBRARY), "library"),
        },
    };
    if path.is_file() {
        Ok(path)
    } else {
        Err(error(
            Kind::Input,
            format!(
                "{what}: `{}` is not a file (the default is the libhand_fmu.so cargo built \
                 with this package, {BUILT_LIBRARY}; pass library=… or set {LIBRARY_ENV})",
                path.display()
            ),
        ))
    }
}

/// Writes the FMU of `model` to `path` (an .fmu zip:
/// modelDescription.xml, the shared library, resources/model.json,
/// documentation/index.html; byte for byte the archive of `dexhand fmu
/// build` with the same options). The FMU integrates
/// M(q) q̈ + C(q, q̇) q̇ + G(q) = τ + τ_passive at the internal `step`
/// under `controller`: "none" (inputs τ), "pd" (inputs q_ref and fingertip
/// force set-points F_d: τ = kp (q_ref − q) − kd q̇ + Σ Jᵀ F_d; kp N·m/rad,
/// kd N·m·s/rad, default per coordinate from the model,
/// `hand_control::model_pd_gains`: kp_i = M_ii ω_n², kd_i = 2 ζ ω_n M_ii − b_i
/// at ω_n = 20 rad/s, ζ = 1, kp capped by effort / range; a given kp or kd is
/// the same on every coordinate) or "computed_torque"
/// (τ = M(q) (q̈_ref + kp (q_ref − q) + kd (q̇_ref − q̇)) + C q̇ + G + Σ Jᵀ F_d;
/// kp 1/s², default 400, kd 1/s, default 40). `integrator` "implicit"
/// (default: implicit in the velocity for damping and the PD gains, step
/// default 1e-3 s), "rk4" or "euler" (step default 1e-4 s, divided by
/// k = ⌈step / h*⌉ when above the stable step h* at the start posture, with a
/// UserWarning; an error when no step is stable for the loop built, unless
/// `allow_unstable_step`). `stop_time` (s, default 1) is the default experiment's.
/// `interface` "co_simulation" (default), "model_exchange" (the importer
/// integrates x = (q, q̇) from the FMU's derivatives, the joint stops as
/// state events; `integrator` and `step` then only matter for "both") or
/// "both"; the step is fitted to the explicit scheme's stable step only
/// when the FMU offers co-simulation.
/// `library` is the shared library packaged (default `$DEXHAND_FMU_LIBRARY`,
/// else the libhand_fmu.so cargo built with this package). Returns a
/// dict of path, fmi_version, interface, guid (FMI 2 GUID or FMI 3
/// instantiation token), variables, controller, integrator, step, substeps,
/// kp, kd, stop_time and library (the path packaged).
#[pyfunction]
#[pyo3(signature = (model, path, *, fmi_version=2, controller="none", integrator="implicit", step=None, kp=None, kd=None, stop_time=None, library=None, allow_unstable_step=false, interface="co_simulation"))]
#[allow(clippy::too_many_arguments)]
pub fn build_fmu<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    path: PathBuf,
    fmi_version: i64,
    controller: &str,
    integrator: &str,
    step: Option<f64>,
    kp: Option<f64>,
    kd: Option<f64>,
    stop_time: Option<f64>,
    library: Option<PathBuf>,
    allow_unstable_step: bool,
    interface: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let version = self::fmi_version(fmi_version)?;
    let interface_name = interface;
    let interface = self::interface(interface)?;
    let controller_name = controller;
    let integrator_name = integrator;
    let model = model.get().model.clone();
    let (mut settings, derived) = Settings::for_model(
        &model,
        self::controller(controller)?,
        crate::simulate::integrator(integrator)?,
        Default::default(),
    )
    .map_err(from_fmu)?;
    for warning in derived.iter().flat_map(|d| &d.warnings) {
        user_warning(py, warning.clone())?;
    }
    for (given, field) in [
        (step, &mut settings.step),
        (stop_time, &mut settings.stop_time),
    ] {
        if let Some(value) = given {
            *field = value;
        }
    }
    settings = settings.with_uniform_gains(kp, kd);
    settings.interface = interface;
    settings.check().map_err(from_fmu)?;
    let given_step = settings.step;
    let check = if interface.co_simulation() {
        settings
            .fit_explicit_step(&model, allow_unstable_step)
            .map_err(from_fmu)?
    } else {
        StepCheck::Stable
    };
    let substeps = match &check {
        StepCheck::Split { bound, substeps } => {
            let message = format!(
                "step {given_step} s is above the stable step {bound:.3e} s of {} at the start \
                 posture; the FMU steps at {:.3e} s ({substeps} per {given_step} s; \
                 integrator=\"implicit\" needs none)",
                settings.integrator.label(),
                settings.step
            );
            user_warning(py, message)?;
            *substeps
        }
        StepCheck::Unknown(reason) | StepCheck::Unstable(reason) => {
            let message = format!(
                "no stable step for {} at the start posture ({reason}); keeping {} s",
                settings.integrator.label(),
                settings.step
            );
            user_warning(py, message)?;
            1
        }
        StepCheck::Stable => 1,
    };
    let library = shared_library(library)?;
    let package = Package::new(model, settings).map_err(from_fmu)?;
    py.detach(|| {
        build_fmu_with(
            &package.model,
            package.settings.clone(),
            version,
            &library,
            &path,
        )
    })
    .map_err(from_fmu)?;
    let variables = VariableTable::new(&package.model, &package.settings).len();
    let guid = match version {
        FmiVersion::Fmi2 => fmi2_guid(&package),
        FmiVersion::Fmi3 => fmi3_token(&package),
    };
    let s = &package.settings;
    let out = PyDict::new(py);
    out.set_item("path", path)?;
    out.set_item("fmi_version", fmi_version)?;
    out.set_item("interface", interface_name)?;
    out.set_item("guid", guid)?;
    out.set_item("variables", variables)?;
    out.set_item("controller", controller_name)?;
    out.set_item("integrator", integrator_name)?;
    out.set_item("step", s.step)?;
    out.set_item("substeps", substeps)?;
    let n = package.model.nq();
    for (name, gains) in [("kp", &s.kp), ("kd", &s.kd)] {
        match gains {
            Gains::Uniform(g) => out.set_item(name, *g)?,
            Gains::PerCoordinate(_) => out.set_item(name, gains.per_coordinate(n))?,
        }
    }
    out.set_item("stop_time", s.stop_time)?;
    out.set_item("library", library)?;
    Ok(out)
}
