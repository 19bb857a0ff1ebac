//! [`run_simulation`]: from the configuration to the run.

use hand_control::trajectory::JointTrajectory;
use hand_control::{Controller, Pid, Reference};
use hand_dynamics::{DynamicsData, IntegratorKind, Simulator};
use hand_kinematics::{JointKind, Model};

use super::controlled_torque::{build_law, check_number, ControlledTorque};
use super::fingertip_rmse::fingertip_rmse;
use super::gains::{feedback_gains, pd_gains};
use super::report::{CoordinateState, FingertipRmse, SimulationReport, SimulationRun};
use super::step_split::{split_step, StepSplit};
use super::SimulationConfig;
use crate::error::{ExperimentError, Result};

/// A vector field `input` of nq entries.
fn check_coordinates(model: &Model, input: &'static str, values: &[f64]) -> Result<()> {
    hand_check::check_slice(input, model.nq(), values)
        .map_err(|source| ExperimentError::Input { input, source })
}

/// A posture field `input`: nq finite values within the limits.
fn check_posture(model: &Model, input: &'static str, q: &[f64]) -> Result<()> {
    model
        .check_configuration(input, q)
        .map_err(|source| ExperimentError::Kinematics { input, source })
}

/// Simulates `model` for `config.duration` at `config.dt` under
/// τ = τ_const + the law of `config.law` tracking `config.target` (module
/// documentation), and summarises the run.
pub fn run_simulation(model: &Model, config: &SimulationConfig) -> Result<SimulationRun> {
    check_number("dt", config.dt, true)?;
    check_number("duration", config.duration, true)?;
    for (name, value) in [("kp", config.kp), ("kd", config.kd)] {
        if let Some(value) = value {
            check_number(name, value, false)?;
        }
    }
    let (kp, kd, default_gains) = pd_gains(config, model)?;
    let n = model.nq();
    let constant = match &config.constant_torque {
        Some(tau) => {
            check_coordinates(model, "constant_torque", tau)?;
            tau.clone()
        }
        None => vec![0.0; n],
    };
    let law = match &config.target {
        Some(target) => {
            check_posture(model, "target", target)?;
            let reference =
                Reference::hold(model, target).map_err(ExperimentError::control("target"))?;
            Some((build_law(config, model, (&kp, &kd))?, reference))
        }
        None if config.gravity_compensation => {
            // G(q) alone: the PD + gravity law with zero gains.
            let pid = Pid::pd_gravity(model, &vec![0.0; n], &vec![0.0; n])
                .map_err(ExperimentError::control("gravity_compensation"))?;
            Some((Box::new(pid) as Box<dyn Controller>, Reference::new(model)))
        }
        None => None,
    };
    let mut sim = Simulator::new(model.clone(), config.integrator, config.dt)
        .map_err(ExperimentError::dynamics("dt"))?;
    if let Some(q0) = &config.q0 {
        check_posture(model, "q0", q0)?;
        sim.set_state(q0, &vec![0.0; n])
            .map_err(ExperimentError::dynamics("q0"))?;
    }
    let path = match (config.min_jerk, &config.target) {
        (None, _) => None,
        (Some(_), None) => {
            return Err(ExperimentError::input_error(
                "min_jerk",
                "needs a target, the end of the path",
            ))
        }
        (Some(duration), Some(target)) => {
            check_number("min_jerk", duration, true)?;
            Some(
                JointTrajectory::rest_to_rest(model, sim.q(), target, 0.0, duration)
                    .map_err(ExperimentError::control("min_jerk"))?,
            )
        }
    };
    let mut torque = ControlledTorque {
        constant,
        law,
        path,
        data: DynamicsData::new(model),
    };
    let (feedback_kp, feedback_kd) = feedback_gains(config, &kp, &kd);
    let step_split = if config.integrator == IntegratorKind::ImplicitVelocity {
        sim.set_linear_feedback(&feedback_kp, &feedback_kd)
            .map_err(ExperimentError::dynamics("linear feedback"))?;
        StepSplit::Implicit
    } else {
        split_step(
            model,
            &mut sim,
            config.integrator,
            config.dt,
            (&feedback_kp, &feedback_kd),
        )?
    };
    let trajectory = sim
        .try_run(config.duration, |t, q, qd, tau| {
            torque.torque(model, t, q, qd, tau)
        })
        .map_err(ExperimentError::control("simulation"))?;
    let grasp_energy = trajectory
        .grasp_energy(model)
        .map_err(ExperimentError::dynamics("grasp energy"))?;
    let applied_work = trajectory
        .applied_work()
        .map_err(ExperimentError::dynamics("applied work"))?;
    let fingertip_rmse = match &torque.path {
        Some(path) => Some(
            model
                .fingers()
                .iter()
                .zip(fingertip_rmse(model, &trajectory, path)?)
                .map(|(finger, rmse)| FingertipRmse {
                    finger: finger.name.clone(),
                    rmse,
                })
                .collect(),
        ),
        None => None,
    };
    let last = trajectory.len() - 1;
    let final_state = model
        .coordinates()
        .iter()
        .enumerate()
        .map(|(i, c)| CoordinateState {
            name: c.name.clone(),
            revolute: model.joints()[c.joint].kind == JointKind::Revolute,
            q: sim.q()[i],
            qd: sim.qd()[i],
        })
        .collect();
    let report = SimulationReport {
        model: model.name.clone(),
        law: config.target.as_ref().map(|_| config.law),
        steps: last,
        dt: sim.dt(),
        integrator: sim.integrator_kind(),
        time: sim.time(),
        default_gains,
        step_split,
        final_state,
        start_energy: [trajectory.kinetic[0], trajectory.potential[0]],
        final_energy: [trajectory.kinetic[last], trajectory.potential[last]],
        grasp_energy,
        applied_work,
        fingertip_rmse,
    };
    Ok(SimulationRun { report, trajectory })
}
