//! The torque of the run, τ = τ_const + the law tracking the reference
//! ([`ControlledTorque`]), and the law of [`SimulationLaw`] built with its
//! gains ([`build_law`]).

use hand_control::trajectory::JointTrajectory;
use hand_control::{
    CartesianImpedance, CartesianImpedanceConfig, ComputedTorque, ControlError, Controller,
    OperationalSpaceConfig, OperationalSpaceControl, Pid, PidConfig, Reference, State,
};
use hand_dynamics::{DynamicsData, IntegratorKind};
use hand_kinematics::Model;

use super::{SimulationConfig, SimulationLaw};
use crate::error::{ExperimentError, Result};

/// τ = τ_const + the law tracking its reference (if any), the reference
/// sampled from the minimum-jerk path at t when there is one.
pub(crate) struct ControlledTorque {
    /// τ_const per coordinate.
    pub constant: Vec<f64>,
    /// The law and the reference it tracks.
    pub law: Option<(Box<dyn Controller>, Reference)>,
    /// The minimum-jerk path the reference follows.
    pub path: Option<JointTrajectory>,
    /// The law's buffers.
    pub data: DynamicsData,
}

impl ControlledTorque {
    /// Writes τ(t, q, q̇) into `tau`.
    pub fn torque(
        &mut self,
        model: &Model,
        t: f64,
        q: &[f64],
        qd: &[f64],
        tau: &mut [f64],
    ) -> std::result::Result<(), ControlError> {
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

/// A finite `value` of field `input`, > 0 when `positive`, else ≥ 0.
pub(crate) fn check_number(input: &'static str, value: f64, positive: bool) -> Result<()> {
    let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
    if ok {
        Ok(())
    } else {
        let need = if positive { "> 0" } else { "≥ 0" };
        Err(ExperimentError::input_error(
            input,
            format!("{value} must be finite and {need}"),
        ))
    }
}

/// The law of `config.law` with the PD / PID gains `(kp, kd)` per
/// coordinate and the other gains of `config` (checked by `hand_control`;
/// errors name the gain group).
pub(crate) fn build_law(
    config: &SimulationConfig,
    model: &Model,
    (kp, kd): (&[f64], &[f64]),
) -> Result<Box<dyn Controller>> {
    let n = model.nq();
    Ok(match config.law {
        SimulationLaw::Pd | SimulationLaw::Pid => {
            let mut pid = PidConfig::uniform(model, 0.0, 0.0, 0.0);
            pid.kp.copy_from_slice(kp);
            pid.kd.copy_from_slice(kd);
            pid.gravity_compensation = config.gravity_compensation;
            if config.law == SimulationLaw::Pid {
                pid.ki.fill(config.ki);
                pid.integral_limit
                    .fill(config.integral_limit.unwrap_or(f64::INFINITY));
                pid.derivative_time_constant = config.derivative_filter;
            }
            Box::new(Pid::new(model, pid).map_err(ExperimentError::control("pid gains"))?)
        }
        SimulationLaw::ComputedTorque => {
            check_number("omega", config.omega, false)?;
            let mut law = ComputedTorque::critically_damped(model, config.omega)
                .map_err(ExperimentError::control("omega"))?;
            if config.integrator == IntegratorKind::ImplicitVelocity {
                law.set_implicit_damping_step(config.dt)
                    .map_err(ExperimentError::control("dt"))?;
            }
            Box::new(law)
        }
        SimulationLaw::Impedance => {
            let mut impedance =
                CartesianImpedanceConfig::uniform(model, config.stiffness, config.tip_damping);
            impedance.null_stiffness = vec![config.null_kp; n];
            impedance.null_damping = vec![config.null_kd; n];
            Box::new(
                CartesianImpedance::new(model, impedance)
                    .map_err(ExperimentError::control("impedance gains"))?,
            )
        }
        SimulationLaw::OperationalSpace => {
            check_number("omega", config.omega, false)?;
            let osc = OperationalSpaceConfig::for_model(
                model,
                config.omega,
                config.null_kp,
                config.null_kd,
            );
            Box::new(
                OperationalSpaceControl::new(model, osc)
                    .map_err(ExperimentError::control("operational space"))?,
            )
        }
    })
}
