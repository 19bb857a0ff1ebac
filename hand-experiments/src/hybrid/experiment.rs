//! [`run_hybrid`]: the whole experiment, from the configuration to the
//! report and the time series.

use hand_control::glove::{
    Debounce, GloveMap, GloveRecording, GloveSensorModel, GloveStream, GraspTrace,
};
use hand_control::{GraspDirections, HybridPipeline};
use hand_kinematics::Model;

use super::closed_loop::{run_closed_loop, HybridGains};
use super::config::{grasp_trace, HybridConfig, HybridEmg};
use super::emg_playback::{recorded_emg, streamed_emg, synthetic_emg};
use super::report::{report, HybridReport};
use super::series::HybridSeries;
use super::tip_walls::TipWalls;
use super::{WALL_DAMPING, WALL_STIFFNESS};
use crate::error::{ExperimentError, Result};

/// A run of the experiment: the report and the time series it is computed
/// from.
#[derive(Debug, Clone)]
pub struct HybridRun {
    /// The report.
    pub report: HybridReport,
    /// q, q_d, |F_d,f| and the wall forces at each control step.
    pub series: HybridSeries,
}

/// Paper 000's hybrid posture/force experiment on `model` (a hand with the
/// 22-sensor glove map: `seed_hand`), as the module documentation
/// describes: the glove trace of `config.duration_s` s, the EMG of
/// `config.emg` through its network, the walls at the hold posture, the
/// closed loop with the experiment's gains ([`HybridGains::default`]), and
/// the report of the run.
///
/// Errors name the configuration field (`duration`, `max_force`,
/// `network`, `emg_model`, `recording`, `calibration`, `calibration_s`),
/// `hand` for a model without the glove map, or the stage that failed.
pub fn run_hybrid(model: &Model, config: &HybridConfig) -> Result<HybridRun> {
    let calibration = config.check()?;
    let map = GloveMap::seed_hand_glove22(model).map_err(|e| {
        ExperimentError::input_error(
            "hand",
            format!(
                "`{}` has no data-glove map (the 22-sensor glove maps onto seed_hand's 20 coordinates): {e}",
                model.name
            ),
        )
    })?;
    let trace = grasp_trace(config.duration_s, config.seed);
    let glove_recording = trace
        .record(&GloveSensorModel::generic22())
        .map_err(ExperimentError::control("glove trace"))?;
    let emg = match &config.emg {
        HybridEmg::Synthetic { network } => {
            synthetic_emg(config, network.as_deref(), &trace, calibration)?
        }
        HybridEmg::Recorded { recording, network } => {
            recorded_emg(config, recording, network.as_deref(), calibration)?
        }
        HybridEmg::Streamed {
            model: saved,
            recording,
            calibration: source,
        } => streamed_emg(config, saved, recording, source, calibration)?,
    };
    let estimator = emg.estimator.clone();
    let hold = [
        trace.open_time + trace.close_time,
        trace.open_time + trace.close_time + trace.hold_time,
    ];
    let q_grasp = hold_posture(&map, &trace, &glove_recording, 0.5 * (hold[0] + hold[1]))?;
    let directions = GraspDirections::thumb_opposed(model, &q_grasp)
        .map_err(ExperimentError::control("hand"))?;
    let walls = TipWalls::at_posture(
        model,
        &q_grasp,
        directions.directions(),
        WALL_STIFFNESS,
        WALL_DAMPING,
    )
    .map_err(ExperimentError::control("tip walls"))?;
    let glove = GloveStream::new(map, Debounce::DEFAULT_THRESHOLD, trace.sample_rate)
        .map_err(ExperimentError::control("glove stream"))?;
    let pipeline = HybridPipeline::new(model, glove, estimator, directions)
        .map_err(ExperimentError::control("hand"))?;
    let run = run_closed_loop(
        model,
        pipeline,
        walls,
        &HybridGains::default(),
        &glove_recording,
        &emg.samples,
        config.duration_s,
    )?;
    let report = report(config, model, &emg, &run, hold, calibration);
    Ok(HybridRun {
        report,
        series: run.series,
    })
}

/// The debounced glove target at time `t_hold` (the posture the walls are
/// placed at).
fn hold_posture(
    map: &GloveMap,
    trace: &GraspTrace,
    recording: &GloveRecording,
    t_hold: f64,
) -> Result<Vec<f64>> {
    let err = ExperimentError::control("glove trace");
    let mut stream = GloveStream::new(map.clone(), Debounce::DEFAULT_THRESHOLD, trace.sample_rate)
        .map_err(&err)?;
    for (t, reading) in recording.times.iter().zip(&recording.readings) {
        if *t > t_hold {
            break;
        }
        stream.update(*t, reading).map_err(&err)?;
    }
    Ok(stream.target().to_vec())
}
