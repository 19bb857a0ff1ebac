//! The closed loop of the hybrid experiment: the glove + EMG pipeline and
//! the hybrid law at the control rate, the hand and its fingertip walls at
//! the simulation rate.

use hand_control::glove::GloveRecording;
use hand_control::{
    ControlError, Controller, HybridPipeline, HybridPostureForce, Reference, State,
};
use hand_dynamics::{DynamicsData, IntegratorKind, Simulator};
use hand_kinematics::Model;
use hand_nn::emg::EMG_CHANNELS;
use nalgebra::DMatrix;

use super::series::HybridSeries;
use super::tip_walls::TipWalls;
use super::{CONTROL_DT, KD, KP, SIM_DT};
use crate::error::{ExperimentError, Result};

/// EMG samples (rows, 8 channels) played at `rate_hz`: sample i is due at
/// t = i / rate.
#[derive(Debug, Clone, PartialEq)]
pub struct EmgSamples {
    /// One row per sample, [`EMG_CHANNELS`] columns.
    pub samples: DMatrix<f64>,
    /// Sample rate (Hz).
    pub rate_hz: f64,
}

/// The gains and rates of the closed loop.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct HybridGains {
    /// K_p (N·m/rad), every coordinate.
    pub kp: f64,
    /// K_d (N·m·s/rad), every coordinate.
    pub kd: f64,
    /// Control period (s).
    pub control_dt: f64,
    /// RK4 step of the simulation (s); a divisor of `control_dt`.
    pub sim_dt: f64,
}

impl Default for HybridGains {
    /// The experiment's: [`KP`], [`KD`], [`CONTROL_DT`], [`SIM_DT`].
    fn default() -> Self {
        Self {
            kp: KP,
            kd: KD,
            control_dt: CONTROL_DT,
            sim_dt: SIM_DT,
        }
    }
}

/// What the closed loop recorded.
#[derive(Debug, Clone)]
pub struct ClosedLoopRun {
    /// q, q_d, |F_d,f| and the wall forces at each control step.
    pub series: HybridSeries,
    /// Joint targets the debounce let through after the first glove sample.
    pub changed_joints: usize,
    /// Glove samples after the first that changed at least one target.
    pub changed_samples: usize,
    /// Glove samples read.
    pub glove_samples: usize,
}

/// The closed loop over `duration` s from the posture of the first glove
/// sample at rest: at each control step (every `gains.control_dt`) the
/// glove samples and EMG samples that are due enter `pipeline`, the
/// reference is filled and the law τ = Σ J_fᵀ F_d,f + K_p (q_d − q) +
/// K_d (q̇_d − q̇) + G(q) computed; it is held over the RK4 steps of
/// `gains.sim_dt` (zero-order hold), each adding the walls' contact
/// torques Σ J_fᵀ n_f F_c,f.
///
/// Errors: `simulation` (the law, the pipeline, the walls or the
/// simulator refused a value), `glove` (an empty recording), `emg` (not
/// [`EMG_CHANNELS`] columns).
pub fn run_closed_loop(
    model: &Model,
    mut pipeline: HybridPipeline,
    mut walls: TipWalls,
    gains: &HybridGains,
    glove: &GloveRecording,
    emg: &EmgSamples,
    duration: f64,
) -> Result<ClosedLoopRun> {
    if glove.times.is_empty() || glove.readings.len() != glove.times.len() {
        return Err(ExperimentError::input_error(
            "glove",
            format!(
                "{} times and {} readings: the loop needs at least one sample and one reading per time",
                glove.times.len(),
                glove.readings.len()
            ),
        ));
    }
    if emg.samples.ncols() != EMG_CHANNELS {
        return Err(ExperimentError::input_error(
            "emg",
            format!(
                "{} channels, the pipeline reads {EMG_CHANNELS}",
                emg.samples.ncols()
            ),
        ));
    }
    let n = model.nq();
    let sim_err = ExperimentError::control("simulation");
    let dynamics_err = ExperimentError::dynamics("simulation");
    let mut control = HybridPostureForce::new(model, &vec![gains.kp; n], &vec![gains.kd; n], true)
        .map_err(&sim_err)?;
    let mut data = DynamicsData::new(model);
    let mut reference = Reference::new(model);
    pipeline
        .glove_sample(glove.times[0], &glove.readings[0])
        .map_err(&sim_err)?;
    pipeline
        .fill_reference(0.0, &mut reference)
        .map_err(&sim_err)?;
    let mut sim =
        Simulator::new(model.clone(), IntegratorKind::Rk4, gains.sim_dt).map_err(&dynamics_err)?;
    sim.set_state(&reference.q, &vec![0.0; n])
        .map_err(&dynamics_err)?;
    let steps_per_control = (gains.control_dt / gains.sim_dt).round() as usize;
    let control_steps = (duration / gains.control_dt).round() as usize;
    let mut series = HybridSeries::with_capacity(control_steps + 1);
    let mut tau_control = vec![0.0; n];
    let mut glove_index = 1;
    let mut emg_index = 0;
    let mut emg_sample = [0.0; EMG_CHANNELS];
    let mut step = 0usize;
    let eps = 1e-9;
    let mut record_pending = false;
    sim.try_run(
        control_steps as f64 * gains.control_dt - 0.5 * gains.sim_dt,
        |t, q, qd, tau| {
            if step.is_multiple_of(steps_per_control) {
                while glove_index < glove.times.len() && glove.times[glove_index] <= t + eps {
                    pipeline
                        .glove_sample(glove.times[glove_index], &glove.readings[glove_index])?;
                    glove_index += 1;
                }
                while emg_index < emg.samples.nrows() && emg_index as f64 / emg.rate_hz <= t + eps {
                    for (c, v) in emg_sample.iter_mut().enumerate() {
                        *v = emg.samples[(emg_index, c)];
                    }
                    pipeline.emg_sample(&emg_sample)?;
                    emg_index += 1;
                }
                pipeline.fill_reference(t, &mut reference)?;
                tau_control.fill(0.0);
                control.torque(
                    model,
                    &mut data,
                    &State::new(t, q, qd),
                    &reference,
                    &mut tau_control,
                )?;
                record_pending = true;
            }
            tau.copy_from_slice(&tau_control);
            walls.add_contact_torques(model, q, qd, tau)?;
            if record_pending {
                series.push(t, q, &reference, walls.forces());
                record_pending = false;
            }
            step += 1;
            Ok::<(), ControlError>(())
        },
    )
    .map_err(&sim_err)?;
    Ok(ClosedLoopRun {
        series,
        changed_joints: pipeline.changed_joints(),
        changed_samples: pipeline.changed_samples(),
        glove_samples: pipeline.glove_samples(),
    })
}
