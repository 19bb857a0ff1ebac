//! The PD / PID gains of the run ([`pd_gains`]) and those the implicit
//! scheme takes as its linear feedback ([`feedback_gains`]).

use hand_control::{model_pd_gains, GainDesign, DEFAULT_DAMPING_RATIO};
use hand_kinematics::Model;

use super::controlled_torque::check_number;
use super::{DefaultGains, SimulationConfig, SimulationLaw};
use crate::error::{ExperimentError, Result};

/// The PD / PID gains (K_p, K_d) per coordinate: `kp` / `kd` on every
/// coordinate when both are given, else `hand_control::model_pd_gains` at
/// ω_n = `omega`, ζ = 1 (K_p,i = M_ii ω², K_d,i = 2 ω M_ii − b_i), the
/// given one overriding its derived half. The derived gains' summary and
/// the model's warnings come with them when the law is pd or pid and has a
/// target (the gains it then uses).
pub(crate) fn pd_gains(
    config: &SimulationConfig,
    model: &Model,
) -> Result<(Vec<f64>, Vec<f64>, Option<DefaultGains>)> {
    let n = model.nq();
    let uses_pd =
        matches!(config.law, SimulationLaw::Pd | SimulationLaw::Pid) && config.target.is_some();
    if let (Some(kp), Some(kd)) = (config.kp, config.kd) {
        return Ok((vec![kp; n], vec![kd; n], None));
    }
    check_number("omega", config.omega, false)?;
    let design = GainDesign {
        omega: config.omega,
        zeta: DEFAULT_DAMPING_RATIO,
    };
    let derived = model_pd_gains(model, design)
        .map_err(ExperimentError::control("omega"))?
        .with_uniform(config.kp, config.kd);
    let said = uses_pd.then(|| DefaultGains {
        summary: derived.summary(),
        warnings: derived.warnings.clone(),
    });
    Ok((derived.kp, derived.kd, said))
}

/// The gains (K_p, K_d) the integrator may treat as its linear feedback:
/// those of the pd / pid law with a target (K_d only without a derivative
/// filter, which delays the derivative term), else zero.
pub(crate) fn feedback_gains(
    config: &SimulationConfig,
    kp: &[f64],
    kd: &[f64],
) -> (Vec<f64>, Vec<f64>) {
    let zero = vec![0.0; kp.len()];
    match (config.law, &config.target) {
        (SimulationLaw::Pd, Some(_)) => (kp.to_vec(), kd.to_vec()),
        (SimulationLaw::Pid, Some(_)) if config.derivative_filter == 0.0 => {
            (kp.to_vec(), kd.to_vec())
        }
        (SimulationLaw::Pid, Some(_)) => (kp.to_vec(), zero),
        _ => (zero.clone(), zero),
    }
}
