//! The EMG the hybrid experiment plays and the estimator it feeds: a
//! synthetic session, the held-out part of a recording, or a recording
//! streamed through a saved model; each with the network's scores.

use std::path::Path;

use hand_control::glove::GraspTrace;
use hand_control::{EmgForceEstimator, ForceCalibration};
use hand_nn::emg::synthetic::TaskProfile;
use hand_nn::emg::windowed_dataset;
use hand_nn::emg::{load_recording, EmgConfig, LoadOptions, Recording, EMG_CHANNELS};
use hand_nn::emg_force::{
    score_prediction, EmgForceModel, EmgForceStream, ForcePrediction, StreamCalibration,
    StreamEstimate,
};
use hand_nn::{
    generate_synthetic_emg, train, Grasp, Metrics, MinMaxScaler, SyntheticConfig, TrainedMlp,
};
use nalgebra::DMatrix;

use super::closed_loop::EmgSamples;
use super::config::{CalibrationSource, HybridConfig};
use super::streaming_info::StreamingInfo;
use super::{DEFAULT_DURATION_S, TRAIN_EPOCHS, TRAIN_SESSION_S, UNSEEN_MAE_TARGET};
use crate::emg_protocols::{per_session_split, synthetic_dataset, ProtocolConfig};
use crate::error::{ExperimentError, Result};

/// The EMG to play and the estimator it feeds.
pub(crate) struct EmgPlayback {
    /// The samples that drive the loop.
    pub samples: EmgSamples,
    /// The estimator of the pipeline.
    pub estimator: EmgForceEstimator,
    /// Where the network comes from.
    pub origin: String,
    /// What the EMG is.
    pub description: String,
    /// The network's scores on the played EMG.
    pub metrics: Metrics,
    /// The saved model streamed over the whole recording.
    pub streaming: Option<StreamingInfo>,
}

/// Trainer settings of the quick network: protocol defaults (10 sigmoid,
/// BFGS, early stopping) with [`TRAIN_EPOCHS`] epochs.
fn quick_protocol() -> ProtocolConfig {
    let mut config = ProtocolConfig::default();
    config.trainer.options.stop.max_epochs = TRAIN_EPOCHS;
    config
}

/// Loads a network file, naming it when it cannot be used.
fn load_network(path: &Path) -> Result<TrainedMlp> {
    hand_nn::load_json(path).map_err(|source| ExperimentError::Read {
        input: "network",
        what: "EMG force network",
        path: path.to_path_buf(),
        source,
    })
}

/// Loads a recording (`input` names the field), naming the file.
fn read_recording(input: &'static str, what: &'static str, path: &Path) -> Result<Recording> {
    load_recording(path, &LoadOptions::default()).map_err(|source| ExperimentError::Read {
        input,
        what,
        path: path.to_path_buf(),
        source,
    })
}

fn stack(parts: &[(DMatrix<f64>, nalgebra::DVector<f64>)]) -> (DMatrix<f64>, DMatrix<f64>) {
    let rows: usize = parts.iter().map(|p| p.0.nrows()).sum();
    let cols = parts.first().map_or(0, |p| p.0.ncols());
    let mut x = DMatrix::zeros(rows, cols);
    let mut y = DMatrix::zeros(rows, 1);
    let mut at = 0;
    for (f, t) in parts {
        x.rows_mut(at, f.nrows()).copy_from(f);
        y.view_mut((at, 0), (t.len(), 1)).copy_from(t);
        at += f.nrows();
    }
    (x, y)
}

/// The synthetic power-grasp session played through the pipeline: its
/// force rises over 0.25 s (scaled) when the hand has closed, holds, and
/// falls before the release.
pub(crate) fn synthetic_emg(
    config: &HybridConfig,
    network_file: Option<&Path>,
    trace: &GraspTrace,
    calibration: ForceCalibration,
) -> Result<EmgPlayback> {
    let scale = config.duration_s / DEFAULT_DURATION_S;
    let ramp = 0.25 * scale;
    let mut generator = SyntheticConfig::default();
    generator.duration_s = config.duration_s;
    generator.profile = TaskProfile {
        rest_s: trace.open_time + trace.close_time,
        ramp_s: ramp,
        hold_s: trace.hold_time - 2.0 * ramp,
        levels: vec![1.0],
    };
    let err = ExperimentError::nn("synthetic EMG");
    let session =
        generate_synthetic_emg(&generator, Grasp::PowerGrasp, 1000 + config.seed).map_err(&err)?;
    let (network, origin) = match network_file {
        Some(path) => (load_network(path)?, format!("file {}", path.display())),
        None => {
            let mut train_config = SyntheticConfig::default();
            train_config.duration_s = TRAIN_SESSION_S;
            let parts = Grasp::ALL
                .iter()
                .map(|&g| synthetic_dataset(&generate_synthetic_emg(&train_config, g, 1)?))
                .collect::<hand_nn::Result<Vec<_>>>()
                .map_err(&err)?;
            let (x, y) = stack(&parts);
            let (network, record) = train(&quick_protocol().trainer, &x, &y).map_err(&err)?;
            (
                network,
                format!(
                    "trained here (no --network): 4 synthetic sessions of {TRAIN_SESSION_S} s (one per grasp, seed 1), {} windows, {} epochs (budget {TRAIN_EPOCHS}, {:?})",
                    x.nrows(),
                    record.epochs,
                    record.stop_reason
                ),
            )
        }
    };
    let estimator = bare_estimator(&network, &session.emg_config(), None, calibration)?;
    let (features, truth) = synthetic_dataset(&session).map_err(&err)?;
    let metrics = score(&network, &features, truth.as_slice(), "network")?;
    Ok(EmgPlayback {
        samples: EmgSamples {
            rate_hz: session.sample_rate_hz,
            samples: session.emg.clone(),
        },
        estimator,
        origin,
        description: format!(
            "synthetic power grasp (hand-nn motor-unit generator, seed {}), 8 channels at {} Hz, plateau {:.1} N of the generator",
            1000 + config.seed,
            session.sample_rate_hz,
            Grasp::PowerGrasp.plateau_fraction_mvc() * generator.mvc_force_n
        ),
        metrics,
        streaming: None,
    })
}

/// The estimator of a bare network (its size checked: 4 features × 8
/// channels inputs, 1 output) before the network is scored.
fn bare_estimator(
    network: &TrainedMlp,
    config: &EmgConfig,
    scaler: Option<MinMaxScaler>,
    calibration: ForceCalibration,
) -> Result<EmgForceEstimator> {
    EmgForceEstimator::new(network.clone(), config, EMG_CHANNELS, scaler, calibration)
        .map_err(ExperimentError::control("network"))
}

/// Accuracy and MAE of the network on `features` against `truth`.
fn score(
    network: &TrainedMlp,
    features: &DMatrix<f64>,
    truth: &[f64],
    input: &'static str,
) -> Result<Metrics> {
    let err = ExperimentError::nn(input);
    let predicted = network.predict_batch(features).map_err(&err)?;
    Metrics::compute(truth, predicted.as_slice()).map_err(&err)
}

/// The last 30 % of a real recording (after protocol (a)'s gap), at its
/// 200 Hz, with the feature scaler of its first 70 %.
pub(crate) fn recorded_emg(
    config: &HybridConfig,
    path: &Path,
    network_file: Option<&Path>,
    calibration: ForceCalibration,
) -> Result<EmgPlayback> {
    let recording = read_recording("recording", "EMG recording", path)?;
    let err = ExperimentError::nn_in("recording", path);
    let protocol = quick_protocol();
    let split = per_session_split(&recording, &protocol, None).map_err(&err)?;
    let (network, origin) = match network_file {
        Some(p) => (load_network(p)?, format!("file {}", p.display())),
        None => {
            let targets =
                DMatrix::from_column_slice(split.y_train.len(), 1, split.y_train.as_slice());
            let (network, record) =
                train(&protocol.trainer, &split.x_train, &targets).map_err(&err)?;
            (
                network,
                format!(
                    "trained here (no --network): first 70 % of recording {} (protocol (a)), {} windows, {} epochs (budget {TRAIN_EPOCHS}, {:?})",
                    recording.name,
                    split.x_train.nrows(),
                    record.epochs,
                    record.stop_reason
                ),
            )
        }
    };
    // The per-session feature scaler of protocol (a): the range of the
    // first 70 % of the kept windows.
    let data = windowed_dataset(&recording, &protocol.features).map_err(&err)?;
    let n_train = split.x_train.nrows();
    let scaler = MinMaxScaler::fit(&data.features.rows(0, n_train).into_owned()).map_err(&err)?;
    let emg = &protocol.features.emg;
    let gap = emg.window.div_ceil(emg.hop) - 1;
    let start = data.window_starts[n_train + gap];
    let rate = recording.sample_rate_hz;
    let rows = (config.duration_s * rate).ceil() as usize + 1;
    if start + rows > recording.n_samples() {
        return Err(ExperimentError::input_error(
            "duration",
            format!(
                "{} s needs {rows} rows of recording {} after row {start}; it has {}",
                config.duration_s,
                recording.name,
                recording.n_samples()
            ),
        ));
    }
    let metrics = score(&network, &split.x_test, split.y_test.as_slice(), "network")?;
    let estimator = bare_estimator(&network, emg, Some(scaler), calibration)?;
    Ok(EmgPlayback {
        samples: EmgSamples {
            samples: recording.emg.rows(start, rows).into_owned(),
            rate_hz: rate,
        },
        estimator,
        origin,
        description: format!(
            "recording {} ({}), rows {start}.. (its held-out last 30 %), 8 Myo channels at {rate} Hz",
            recording.name,
            path.display()
        ),
        metrics,
        streaming: None,
    })
}

/// The rows of `emg` pushed one by one into `stream`; the estimates made.
fn push_rows(
    stream: &mut EmgForceStream,
    emg: &DMatrix<f64>,
    rows: std::ops::Range<usize>,
) -> hand_nn::Result<Vec<StreamEstimate>> {
    let mut sample = [0.0; EMG_CHANNELS];
    let mut estimates = Vec::new();
    for t in rows {
        for (c, v) in sample.iter_mut().enumerate() {
            *v = emg[(t, c)];
        }
        estimates.extend(stream.push(&sample)?);
    }
    Ok(estimates)
}

/// The recording streamed through the saved model. The whole recording is
/// streamed once to score the estimates against its measured force (and
/// against the batch `predict` on the same calibration EMG); the closed
/// loop then plays the `duration_s` rows after the calibration through a
/// stream primed with the rows before them.
pub(crate) fn streamed_emg(
    config: &HybridConfig,
    model_path: &Path,
    path: &Path,
    calibration_source: &CalibrationSource,
    force: ForceCalibration,
) -> Result<EmgPlayback> {
    let model = EmgForceModel::load(model_path).map_err(|source| ExperimentError::Read {
        input: "emg_model",
        what: "EMG → force model",
        path: model_path.to_path_buf(),
        source,
    })?;
    let recording = read_recording("recording", "EMG recording", path)?;
    let rate = recording.sample_rate_hz;
    let (calibration, calibration_emg, calibration_label, calibration_input) =
        match calibration_source {
            CalibrationSource::Recording(cal) => {
                let c = read_recording("calibration", "calibration recording", cal)?;
                (
                    StreamCalibration::Recording(c.emg.clone()),
                    c.emg,
                    format!("calibration recording {} ({})", c.name, cal.display()),
                    "calibration",
                )
            }
            &CalibrationSource::FirstSeconds(t) => {
                let rows = ((t * rate) as usize).min(recording.n_samples());
                (
                    StreamCalibration::FirstSeconds(t),
                    recording.emg.rows(0, rows).into_owned(),
                    format!("the first {t} s of the recording ({rows} rows)"),
                    "calibration_s",
                )
            }
        };
    let mut stream = EmgForceStream::new(&model, rate, &calibration)
        .map_err(ExperimentError::nn_in(calibration_input, path))?;
    let start = stream.calibration_rows();
    let mut whole = stream.clone();
    let in_recording = ExperimentError::nn_in("recording", path);
    let estimates =
        push_rows(&mut whole, &recording.emg, 0..recording.n_samples()).map_err(&in_recording)?;
    if estimates.is_empty() {
        return Err(ExperimentError::input_error(
            "recording",
            format!(
                "`{}` ends before the first window after the calibration ({} rows)",
                path.display(),
                recording.n_samples()
            ),
        ));
    }
    let rotation = whole.rotation().unwrap_or(0);
    let prediction = ForcePrediction {
        window_starts: estimates.iter().map(|e| e.window_start).collect(),
        times_s: estimates.iter().map(|e| e.time_s).collect(),
        force: estimates.iter().map(|e| e.force).collect(),
        rotation,
    };
    let scored = score_prediction(&recording, &prediction, model.settings())
        .map_err(&in_recording)?
        .ok_or_else(|| {
            ExperimentError::input_error(
                "recording",
                format!(
                    "`{}` has no measured force to score against",
                    path.display()
                ),
            )
        })?;
    let batch = model
        .predict(
            &recording.name,
            &recording.emg,
            rate,
            Some(&calibration_emg),
        )
        .map_err(&in_recording)?;
    let difference = estimates
        .iter()
        .map(|e| (e.force - batch.force[e.window]).abs())
        .fold(0.0, f64::max);
    let rows = (config.duration_s * rate).ceil() as usize + 1;
    if start + rows > recording.n_samples() {
        return Err(ExperimentError::input_error(
            "duration",
            format!(
                "{} s needs {rows} rows of recording {} after the calibration's {start}; it has {}",
                config.duration_s,
                recording.name,
                recording.n_samples()
            ),
        ));
    }
    push_rows(&mut stream, &recording.emg, 0..start).map_err(&in_recording)?;
    let estimator = EmgForceEstimator::from_model(stream, force)
        .map_err(ExperimentError::control("emg_model"))?;
    let m = &scored.metrics;
    let streaming = StreamingInfo {
        pipeline: model.settings().label(),
        calibration: calibration_label,
        calibration_rows: start,
        estimated_windows: estimates.len(),
        scored_windows: scored.windows.len(),
        mae: m.mae,
        r_squared: m.r_squared,
        accuracy_percent: m.accuracy_percent,
        mae_target: UNSEEN_MAE_TARGET,
        max_stream_batch_difference: difference,
        rotation,
        latency: whole.latency(),
    };
    Ok(EmgPlayback {
        samples: EmgSamples {
            samples: recording.emg.rows(start, rows).into_owned(),
            rate_hz: rate,
        },
        estimator,
        origin: format!("file {} (saved EMG → force model)", model_path.display()),
        description: format!(
            "recording {} ({}), streamed through the saved model; rows {start}.. (after the calibration) drive the loop, 8 Myo channels at {rate} Hz",
            recording.name,
            path.display()
        ),
        metrics: *m,
        streaming: Some(streaming),
    })
}
