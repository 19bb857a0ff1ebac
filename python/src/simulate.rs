//! `dexhand.simulate`: the Rust `Simulator` of hand-dynamics under a
//! hand-control law tracking a target posture, as `dexhand simulate` runs it.

use hand_control::{
    model_pd_gains, ComputedTorque, ControlError, Controller, GainDesign, Pid, PidConfig,
    Reference, State, DEFAULT_DAMPING_RATIO,
};
use hand_dynamics::{DynamicsData, IntegratorKind, Simulator};
use hand_kinematics::Model;
use numpy::PyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::algorithms::state;
use crate::arrays::{shaped, vector};
use crate::errors::{error, from_dynamics, from_kinematics, input_kind, Kind};
use crate::model::PyModel;

/// A hand-control error as a `dexhand.Error` subclass.
fn from_control(e: ControlError) -> PyErr {
    match e {
        ControlError::Kinematics(k) => from_kinematics(k),
        ControlError::Dynamics(d) => from_dynamics(d),
        ControlError::Input(input) => error(input_kind(&input), input.to_string()),
        other => error(Kind::Base, other.to_string()),
    }
}

/// The integrator named `name` (for `simulate` and `fmu.build`).
pub(crate) fn integrator(name: &str) -> PyResult<IntegratorKind> {
    match name {
        "implicit" => Ok(IntegratorKind::ImplicitVelocity),
        "rk4" => Ok(IntegratorKind::Rk4),
        "euler" => Ok(IntegratorKind::SemiImplicitEuler),
        other => Err(error(
            Kind::Input,
            format!("integrator must be implicit, rk4 or euler, got {other:?}"),
        )),
    }
}

/// A law, its reference and the gains (K_p, K_d) the implicit scheme
/// takes as its linear feedback.
type LawAndFeedback = (
    Option<Box<dyn Controller + Send>>,
    Reference,
    (Vec<f64>, Vec<f64>),
);

/// The PD gains per coordinate: `kp` / `kd` on every coordinate where
/// given, else `hand_control::model_pd_gains` at ω_n = `omega`, ζ = 1 (as
/// `dexhand simulate` derives them).
fn pd_gains(
    model: &Model,
    kp: Option<f64>,
    kd: Option<f64>,
    omega: f64,
) -> PyResult<(Vec<f64>, Vec<f64>)> {
    let n = model.nq();
    if let (Some(kp), Some(kd)) = (kp, kd) {
        return Ok((vec![kp; n], vec![kd; n]));
    }
    let design = GainDesign {
        omega,
        zeta: DEFAULT_DAMPING_RATIO,
    };
    let derived = model_pd_gains(model, design)
        .map_err(from_control)?
        .with_uniform(kp, kd);
    Ok((derived.kp, derived.kd))
}

/// (T, nq) rows as one array.
fn rows<'py>(
    py: Python<'py>,
    rows: &[Vec<f64>],
    nq: usize,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    shaped(py, rows.concat(), &[rows.len(), nq])
}

/// Simulates the hand for `duration` s at the fixed step `dt` from `q0`
/// (neutral if None) at rest, with the Rust `Simulator`: `integrator`
/// "implicit" (default: implicit in the velocity for the joint damping and
/// the PD gains, (M + h D + h² K) Δq̇ = h (τ + τ_p − C q̇ − G − h K q̇)),
/// "rk4" or "euler" (semi-implicit), at `dt` as given. With `target` (shape
/// (nq,)) the `controller` tracks it: "pd" τ = K_p (q* − q) − K_d q̇ (+ G
/// with `gravity_compensation`; K_p, K_d `kp`, `kd` on every coordinate,
/// else per coordinate from the model at ω_n = `omega`, as `dexhand
/// simulate`), "pid" the same plus K_i ∫(q* − q), or
/// "computed_torque" τ = M (ω² e − 2ω q̇) + C q̇ + G; without a target the
/// hand moves under gravity and its passive torques (plus G(q) with
/// `gravity_compensation`). Returns a dict of time (T,), q, qd, tau (T, nq),
/// kinetic and potential (T,) with T = round(duration / dt) + 1 samples.
#[pyfunction]
#[pyo3(signature = (model, duration, dt=1e-3, q0=None, target=None, controller="pd", kp=None, kd=None, ki=0.0, omega=20.0, gravity_compensation=false, integrator="implicit"))]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    duration: f64,
    dt: f64,
    q0: Option<&Bound<'py, PyAny>>,
    target: Option<&Bound<'py, PyAny>>,
    controller: &str,
    kp: Option<f64>,
    kd: Option<f64>,
    ki: f64,
    omega: f64,
    gravity_compensation: bool,
    integrator: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let handle = model.get();
    let model = &handle.model;
    let n = model.nq();
    let kind = self::integrator(integrator)?;
    let q0 = q0.map(|q| state(handle, q, "q0")).transpose()?;
    let target = target.map(|q| state(handle, q, "target")).transpose()?;
    // The law and its reference, and the gains the implicit scheme takes
    // as its linear feedback (those of a PD or PID tracking a target).
    let (mut law, reference, feedback): LawAndFeedback = match &target {
        Some(target) => {
            let reference = Reference::hold(model, &target.values()).map_err(from_control)?;
            match controller {
                "pd" | "pid" => {
                    let (kp, kd) = pd_gains(model, kp, kd, omega)?;
                    let mut config = PidConfig::uniform(model, 0.0, 0.0, 0.0);
                    config.kp.copy_from_slice(&kp);
                    config.kd.copy_from_slice(&kd);
                    config.gravity_compensation = gravity_compensation;
                    if controller == "pid" {
                        config.ki.fill(ki);
                    }
                    let pid = Pid::new(model, config).map_err(from_control)?;
                    (Some(Box::new(pid)), reference, (kp, kd))
                }
                "computed_torque" => {
                    let mut law =
                        ComputedTorque::critically_damped(model, omega).map_err(from_control)?;
                    if kind == IntegratorKind::ImplicitVelocity {
                        law.set_implicit_damping_step(dt).map_err(from_control)?;
                    }
                    (Some(Box::new(law)), reference, (vec![0.0; n], vec![0.0; n]))
                }
                other => {
                    return Err(error(
                        Kind::Input,
                        format!("controller must be pd, pid or computed_torque, got {other:?}"),
                    ))
                }
            }
        }
        None if gravity_compensation => {
            let pid = Pid::pd_gravity(model, &vec![0.0; n], &vec![0.0; n]).map_err(from_control)?;
            (
                Some(Box::new(pid)),
                Reference::new(model),
                (vec![0.0; n], vec![0.0; n]),
            )
        }
        None => (None, Reference::new(model), (vec![0.0; n], vec![0.0; n])),
    };
    let mut sim = Simulator::new(model.clone(), kind, dt).map_err(from_dynamics)?;
    if let Some(q0) = &q0 {
        sim.set_state(&q0.values(), &vec![0.0; n])
            .map_err(from_dynamics)?;
    }
    if kind == IntegratorKind::ImplicitVelocity {
        sim.set_linear_feedback(&feedback.0, &feedback.1)
            .map_err(from_dynamics)?;
    }
    let mut law_data = DynamicsData::new(model);
    let trajectory = py
        .detach(|| {
            sim.try_run(duration, |t, q, qd, tau| match &mut law {
                Some(law) => {
                    law.torque(model, &mut law_data, &State::new(t, q, qd), &reference, tau)
                }
                None => Ok(()),
            })
        })
        .map_err(from_control)?;
    let out = PyDict::new(py);
    out.set_item("time", vector(py, &trajectory.time))?;
    out.set_item("q", rows(py, &trajectory.q, n)?)?;
    out.set_item("qd", rows(py, &trajectory.qd, n)?)?;
    out.set_item("tau", rows(py, &trajectory.tau, n)?)?;
    out.set_item("kinetic", vector(py, &trajectory.kinetic))?;
    out.set_item("potential", vector(py, &trajectory.potential))?;
    Ok(out)
}
