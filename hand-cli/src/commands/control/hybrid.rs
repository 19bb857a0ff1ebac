//! `dexhand control hybrid [MODEL]`: the glove + EMG hybrid posture/force
//! experiment of paper 000.
//!
//! A synthetic data-glove trace (`hand_control::glove::GraspTrace`: open,
//! close, hold, release, rest with 8–12 Hz tremor of 0.75° and sensor
//! noise, 30 Hz) passes the 22-sensor map onto `seed_hand`, the 5° debounce
//! and the 30 Hz → 1 kHz interpolation into q_d, q̇_d; EMG (the synthetic
//! generator of `hand-nn` at 1 kHz, power grasp whose force rises when the
//! hand has closed and falls before the release; or the held-out last 30 %
//! of a real Myo recording at its 200 Hz) passes the network into the
//! fingertip forces F_d,f = s_f · F_max clamp(y, 0, 1) · n_f
//! (`hand_control::GraspDirections::thumb_opposed`). The hybrid law
//! τ = Σ J_fᵀ F_d,f + K_p (q_d − q) + K_d (q̇_d − q̇) + G(q) runs at 1 kHz
//! (zero-order hold) on `hand_dynamics::Simulator` (RK4, 0.1 ms), and each
//! fingertip meets a compliant wall (`hand_control::TipWalls`,
//! F = k δ + c δ̇ along n_f) placed where the fingertip is at the hold
//! posture, the debounced glove target in the middle of the hold.
//!
//! With `--model m.json` (a saved `hand_nn::EmgForceModel`, `dexhand
//! emg-force fit`) and `--emg recorded --recording REC.csv` — typically a
//! person the model never saw — the recording streams sample by sample
//! through `hand_nn::emg_force::EmgForceStream` (the model's own EMG chain,
//! features, delay, rest/MVC normalisation fitted on `--calibration CAL.csv`
//! or on the first `--calibration-s` seconds): the whole recording once, to
//! score the estimates against its measured force (normalised MAE, and the
//! largest difference from the batch `predict`), then the `--duration`
//! rows after the calibration drive the loop.
//!
//! Without `--network` or `--model` a small network (the paper's 10 sigmoid neurons,
//! BFGS, at most [`TRAIN_EPOCHS`] epochs, seed 0) is trained first: on four
//! synthetic sessions (one per grasp, [`TRAIN_SESSION_S`] s, seed 1), or on
//! the first 70 % of the recording (protocol (a) of `hand_nn::experiments`,
//! features scaled on that part).

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use hand_control::glove::{
    Debounce, GloveMap, GloveRecording, GloveSensorModel, GloveStream, GraspTrace,
};
use hand_control::{
    Controller, EmgForceEstimator, ForceCalibration, GraspDirections, HybridPipeline,
    HybridPostureForce, Reference, State, TipWalls,
};
use hand_dynamics::{DynamicsData, IntegratorKind, Simulator};
use hand_kinematics::Model;
use hand_nn::emg::synthetic::TaskProfile;
use hand_nn::emg::{load_recording, EmgConfig, LoadOptions, Recording, EMG_CHANNELS};
use hand_nn::emg_force::{
    score_prediction, EmgForceModel, EmgForceStream, ForcePrediction, StreamCalibration,
    StreamEstimate, StreamLatency,
};
use hand_nn::experiments::{
    per_session_split, synthetic_dataset, windowed_dataset, Metrics, ProtocolConfig,
};
use hand_nn::{generate_synthetic_emg, train, Grasp, MinMaxScaler, SyntheticConfig, TrainedMlp};
use nalgebra::DMatrix;
use serde::Serialize;

use super::hybrid_series::HybridSeries;
use crate::commands::emg_force::default_data_dir;
use crate::commands::load_model;
use crate::error::{CliError, CliResult};

/// Posture gain K_p (N·m/rad), every coordinate.
pub const KP: f64 = 0.5;
/// Posture gain K_d (N·m·s/rad), every coordinate.
pub const KD: f64 = 0.02;
/// Wall stiffness k (N/m).
pub const WALL_STIFFNESS: f64 = 2e4;
/// Wall damping c (N·s/m).
pub const WALL_DAMPING: f64 = 30.0;
/// Simulation step (s).
pub const SIM_DT: f64 = 1e-4;
/// Control period (s): the law, the glove reference and the EMG at 1 kHz.
pub const CONTROL_DT: f64 = 1e-3;
/// Epoch budget of the network trained when no `--network` is given.
pub const TRAIN_EPOCHS: usize = 40;
/// Length of each synthetic training session (s).
pub const TRAIN_SESSION_S: f64 = 8.0;
/// Duration of the default grasp trace (s).
pub const DEFAULT_DURATION_S: f64 = 4.5;
/// Seconds at the start of a recording that calibrate a saved model's
/// normalisation (`--calibration-s`): after 30 s the streamed force MAE is
/// within 0.15 on every recording of subjects 4–8 for a model fitted on
/// subjects 1–3 (after 20 s, on 13 of 15; BENCHMARKS.md, "EMG → force
/// streamed").
pub const DEFAULT_CALIBRATION_S: f64 = 30.0;
/// The force MAE (normalised) issue 23 asks for on a person the model never saw.
pub const UNSEEN_MAE_TARGET: f64 = 0.15;

/// Paper 000's figures.
pub mod paper {
    /// Mean prediction accuracy over the four grasps (%).
    pub const ACCURACY_PERCENT: f64 = 88.7;
    /// MAE range over the four grasps (normalised force).
    pub const MAE_RANGE: (f64, f64) = (0.11, 0.15);
    /// Debounce threshold (degrees).
    pub const DEBOUNCE_DEG: f64 = 5.0;
    /// Data-glove rate (Hz).
    pub const GLOVE_HZ: f64 = 30.0;
    /// EMG rate (Hz).
    pub const EMG_HZ: f64 = 1000.0;
    /// Hidden neurons.
    pub const HIDDEN: usize = 10;
    /// Force sensor range (N).
    pub const FORCE_RANGE_N: f64 = 10.0;
}

/// Where the EMG comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum EmgSource {
    /// The held-out last 30 % of a real Myo recording (200 Hz).
    Recorded,
    /// hand-nn's motor-unit generator, power grasp, 1 kHz.
    Synthetic,
}

/// Arguments of `dexhand control hybrid`.
#[derive(Debug, Args)]
pub struct HybridArgs {
    /// The hand: `seed_hand` (the 22-sensor glove map exists for its 20
    /// coordinates).
    #[arg(default_value = "seed_hand")]
    pub model: String,
    /// EMG source.
    #[arg(long, value_enum, default_value_t = EmgSource::Synthetic)]
    pub emg: EmgSource,
    /// A trained model file (`dexhand emg-force train -o model.json`); by
    /// default a small network is trained first.
    #[arg(long)]
    pub network: Option<PathBuf>,
    /// A saved EMG → force model (`dexhand emg-force fit -o m.json`) for
    /// `--emg recorded`: the recording streams through it sample by sample
    /// (its own EMG chain, features, delay and rest/MVC normalisation), the
    /// normalisation fitted on `--calibration` or on the first
    /// `--calibration-s` of the recording.
    #[arg(long = "model", value_name = "FILE", conflicts_with = "network")]
    pub emg_model: Option<PathBuf>,
    /// With `--model`: a calibration recording of the same person (EMG
    /// only) that sets the normalisation; by default the first
    /// `--calibration-s` seconds of the recording do.
    #[arg(long, requires = "emg_model")]
    pub calibration: Option<PathBuf>,
    /// With `--model` and no `--calibration`: seconds at the start of the
    /// recording that calibrate the normalisation (no estimate meanwhile);
    /// default [`DEFAULT_CALIBRATION_S`].
    #[arg(long, requires = "emg_model", conflicts_with = "calibration")]
    pub calibration_s: Option<f64>,
    /// The recording of `--emg recorded`; default
    /// `shared/data/emg_grip_force/raw/01.csv` above the current directory.
    #[arg(long)]
    pub recording: Option<PathBuf>,
    /// Length of the grasp trace (s); its phases scale with it.
    #[arg(long, default_value_t = DEFAULT_DURATION_S)]
    pub duration: f64,
    /// F_max (N): the force of a normalised estimate y = 1.
    #[arg(long, default_value_t = paper::FORCE_RANGE_N)]
    pub max_force: f64,
    /// Seed of the glove trace and the synthetic EMG session.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// Draw q_d vs q of a few joints and F_d vs the contact force to a PNG.
    #[arg(long)]
    pub png: Option<PathBuf>,
}

/// Joint tracking of one finger (degrees).
#[derive(Debug, Clone, Serialize)]
pub struct JointTracking {
    /// Finger name, or `all`.
    pub finger: String,
    /// RMS of q_d − q over the run and the finger's coordinates.
    pub rms_deg: f64,
    /// Largest |q_d − q|.
    pub max_deg: f64,
}

/// Force tracking of one finger during the hold.
#[derive(Debug, Clone, Serialize)]
pub struct ForceTracking {
    /// Finger name, or `all`.
    pub finger: String,
    /// Mean |F_d| (N).
    pub mean_desired_n: f64,
    /// Mean contact force (N).
    pub mean_contact_n: f64,
    /// RMS of F_contact − |F_d| (N).
    pub rms_error_n: f64,
    /// The RMS error as a percentage of the mean |F_d| (`None` when the
    /// mean is below 0.05 N).
    pub rms_error_percent: Option<f64>,
}

/// The debounce count.
#[derive(Debug, Clone, Serialize)]
pub struct DebounceCount {
    /// Raw glove samples.
    pub glove_samples: usize,
    /// Raw joint values after the first sample ((samples − 1) · nq).
    pub raw_joint_values: usize,
    /// Joint targets the debounce let through after the first sample.
    pub debounced_changes: usize,
    /// Samples after the first that changed at least one target.
    pub samples_with_change: usize,
    /// Threshold (degrees).
    pub threshold_deg: f64,
}

/// The network and how it was obtained.
#[derive(Debug, Clone, Serialize)]
pub struct NetworkInfo {
    /// `file PATH` or what it was trained on.
    pub origin: String,
    /// Inputs (4 features × 8 channels).
    pub inputs: usize,
    /// Hidden neurons.
    pub hidden: Vec<usize>,
    /// Epochs (from the model's metadata).
    pub epochs: usize,
    /// Test accuracy (%) on the played EMG (batch path; the streamed
    /// estimator reproduces it, `hand-control/tests/hybrid_pipeline.rs`);
    /// with `--model`, of the streamed estimates over the whole recording.
    pub accuracy_percent: f64,
    /// Test MAE on the played EMG (normalised force).
    pub mae: f64,
    /// Test windows scored.
    pub windows: usize,
}

/// A saved model streamed over a whole recording (`--model`): its force
/// estimates scored against the recording's measured force.
#[derive(Debug, Clone, Serialize)]
pub struct StreamingInfo {
    /// The model's input pipeline.
    pub pipeline: String,
    /// What set the normalisation.
    pub calibration: String,
    /// Rows of the recording used to calibrate (0 for a calibration file).
    pub calibration_rows: usize,
    /// Windows estimated (those after the calibration).
    pub estimated_windows: usize,
    /// Estimated windows with measured force, scored.
    pub scored_windows: usize,
    /// MAE of the estimates against the measured force, both normalised
    /// (the measured force by the recording's own min–max over the scored
    /// windows).
    pub mae: f64,
    /// R² of the same.
    pub r_squared: f64,
    /// Accuracy (%) of the same, 100 (1 − MAE).
    pub accuracy_percent: f64,
    /// The target of issue 23 for a person the model never saw.
    pub mae_target: f64,
    /// max |streamed − batch `predict`| over the estimated windows, the
    /// batch path normalised on the same calibration EMG.
    pub max_stream_batch_difference: f64,
    /// Channel rotation used.
    pub rotation: usize,
    /// Delays of the stream.
    pub latency: StreamLatency,
}

/// The paper's figures beside ours.
#[derive(Debug, Clone, Serialize)]
pub struct PaperRow {
    /// Quantity.
    pub quantity: String,
    /// Paper 000.
    pub paper: String,
    /// This run.
    pub ours: String,
}

/// The whole report (`--json`).
#[derive(Debug, Clone, Serialize)]
pub struct HybridReport {
    /// Model name.
    pub model: String,
    /// EMG source.
    pub emg: EmgSource,
    /// What the EMG is (generator settings or recording).
    pub emg_description: String,
    /// EMG sample rate (Hz).
    pub emg_rate_hz: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// Hold phase [start, end] (s).
    pub hold_s: [f64; 2],
    /// F_max (N).
    pub max_force_n: f64,
    /// Gains and wall.
    pub kp: f64,
    /// K_d.
    pub kd: f64,
    /// k (N/m).
    pub wall_stiffness: f64,
    /// c (N·s/m).
    pub wall_damping: f64,
    /// The network.
    pub network: NetworkInfo,
    /// The saved model streamed over the whole recording (`--model`).
    pub streaming: Option<StreamingInfo>,
    /// Joint tracking per finger, then `all`.
    pub joint_tracking: Vec<JointTracking>,
    /// Force tracking during the hold per finger, then `all`.
    pub force_tracking: Vec<ForceTracking>,
    /// Debounce.
    pub debounce: DebounceCount,
    /// Paper beside ours.
    pub paper: Vec<PaperRow>,
}

/// The EMG to play and the estimator it feeds.
struct EmgPlayback {
    samples: DMatrix<f64>,
    rate_hz: f64,
    estimator: EmgForceEstimator,
    origin: String,
    description: String,
    metrics: Metrics,
    streaming: Option<StreamingInfo>,
}

/// The grasp trace of `duration` s: the default phases (0.5 s open, 1 s
/// closing, 1.5 s hold, 1 s release, 0.5 s rest) scaled by duration/4.5.
pub fn grasp_trace(duration: f64, seed: u64) -> GraspTrace {
    let f = duration / DEFAULT_DURATION_S;
    let d = GraspTrace::default();
    GraspTrace {
        open_time: d.open_time * f,
        close_time: d.close_time * f,
        hold_time: d.hold_time * f,
        release_time: d.release_time * f,
        rest_time: d.rest_time * f,
        seed,
        ..d
    }
}

/// Runs `dexhand control hybrid`.
pub fn run(args: &HybridArgs, out: &mut dyn Write) -> CliResult<()> {
    if !(args.duration.is_finite() && args.duration >= 1.0 && args.duration <= 120.0) {
        return Err(CliError::argument(
            "--duration",
            format!("{} s is not a length in [1, 120] s", args.duration),
        ));
    }
    let calibration =
        ForceCalibration::new(args.max_force).map_err(|e| CliError::control("--max-force", e))?;
    let model = load_model(&args.model)?;
    let map = GloveMap::seed_hand_glove22(&model).map_err(|e| {
        CliError::argument(
            "MODEL",
            format!(
                "`{}` has no data-glove map (the 22-sensor glove maps onto seed_hand's 20 coordinates): {e}",
                args.model
            ),
        )
    })?;
    let trace = grasp_trace(args.duration, args.seed);
    let glove_recording = trace
        .record(&GloveSensorModel::generic22())
        .map_err(|e| CliError::control("glove trace", e))?;
    let emg = match (args.emg, &args.emg_model) {
        (EmgSource::Synthetic, Some(_)) => {
            return Err(CliError::argument(
                "--model",
                "a saved EMG → force model runs on a Myo recording: add --emg recorded",
            ))
        }
        (EmgSource::Synthetic, None) => synthetic_emg(args, &trace, calibration)?,
        (EmgSource::Recorded, None) => recorded_emg(args, calibration)?,
        (EmgSource::Recorded, Some(path)) => streamed_emg(args, path, calibration)?,
    };
    let estimator = emg.estimator.clone();
    let hold = [
        trace.open_time + trace.close_time,
        trace.open_time + trace.close_time + trace.hold_time,
    ];
    let q_grasp = hold_posture(&map, &trace, &glove_recording, 0.5 * (hold[0] + hold[1]))?;
    let directions = GraspDirections::thumb_opposed(&model, &q_grasp)
        .map_err(|e| CliError::control("MODEL", e))?;
    let walls = TipWalls::at_posture(
        &model,
        &q_grasp,
        directions.directions(),
        WALL_STIFFNESS,
        WALL_DAMPING,
    )
    .map_err(|e| CliError::control("tip walls", e))?;
    let glove = GloveStream::new(map, Debounce::DEFAULT_THRESHOLD, trace.sample_rate)
        .map_err(|e| CliError::control("glove stream", e))?;
    let pipeline = HybridPipeline::new(&model, glove, estimator, directions)
        .map_err(|e| CliError::control("MODEL", e))?;
    let run = simulate(
        &model,
        pipeline,
        walls,
        &glove_recording,
        &emg,
        args.duration,
    )?;
    let report = report(args, &model, &emg, &run, hold, calibration);
    if args.json {
        let text = serde_json::to_string_pretty(&report).map_err(|e| CliError::Write {
            what: "JSON report".into(),
            path: "stdout".into(),
            source: e.into(),
        })?;
        writeln!(out, "{text}")?;
    } else {
        print_report(&report, out)?;
    }
    if let Some(path) = &args.png {
        let title = format!(
            "paper 000 hybrid posture/force on {}: glove 30 Hz, {} EMG",
            model.name,
            match args.emg {
                EmgSource::Synthetic => "synthetic",
                EmgSource::Recorded => "recorded",
            }
        );
        draw_png!(
            path,
            super::hybrid_plot::plot_hybrid,
            &title,
            &model,
            &run.series,
            hold
        )?;
        if !args.json {
            writeln!(out, "\nwrote plot {}", path.display())?;
        }
    }
    Ok(())
}

/// The debounced glove target at time `t_hold` (the posture the walls are
/// placed at).
fn hold_posture(
    map: &GloveMap,
    trace: &GraspTrace,
    recording: &GloveRecording,
    t_hold: f64,
) -> CliResult<Vec<f64>> {
    let err = |e| CliError::control("glove trace", e);
    let mut stream = GloveStream::new(map.clone(), Debounce::DEFAULT_THRESHOLD, trace.sample_rate)
        .map_err(err)?;
    for (t, reading) in recording.times.iter().zip(&recording.readings) {
        if *t > t_hold {
            break;
        }
        stream.update(*t, reading).map_err(err)?;
    }
    Ok(stream.target().to_vec())
}

/// Trainer settings of the quick network: protocol defaults (10 sigmoid,
/// BFGS, early stopping) with [`TRAIN_EPOCHS`] epochs.
fn quick_protocol() -> ProtocolConfig {
    let mut config = ProtocolConfig::default();
    config.trainer.options.stop.max_epochs = TRAIN_EPOCHS;
    config
}

fn nn_error(item: &'static str) -> impl Fn(hand_nn::NnError) -> CliError {
    move |e| CliError::argument(item, e.to_string())
}

/// Loads `--network`, naming the file when it cannot be used.
fn load_network(path: &Path) -> CliResult<TrainedMlp> {
    hand_nn::load_json(path).map_err(|e| CliError::Read {
        what: "EMG force network (--network)".into(),
        path: path.display().to_string(),
        source: e.into(),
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
fn synthetic_emg(
    args: &HybridArgs,
    trace: &GraspTrace,
    calibration: ForceCalibration,
) -> CliResult<EmgPlayback> {
    let scale = args.duration / DEFAULT_DURATION_S;
    let ramp = 0.25 * scale;
    let config = SyntheticConfig {
        duration_s: args.duration,
        profile: TaskProfile {
            rest_s: trace.open_time + trace.close_time,
            ramp_s: ramp,
            hold_s: trace.hold_time - 2.0 * ramp,
            levels: vec![1.0],
        },
        ..SyntheticConfig::default()
    };
    let err = nn_error("--emg synthetic");
    let session =
        generate_synthetic_emg(&config, Grasp::PowerGrasp, 1000 + args.seed).map_err(&err)?;
    let (network, origin) = match &args.network {
        Some(path) => (load_network(path)?, format!("file {}", path.display())),
        None => {
            let train_config = SyntheticConfig {
                duration_s: TRAIN_SESSION_S,
                ..SyntheticConfig::default()
            };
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
    let metrics = score(&network, &features, truth.as_slice(), "--network")?;
    Ok(EmgPlayback {
        rate_hz: session.sample_rate_hz,
        samples: session.emg.clone(),
        estimator,
        origin,
        description: format!(
            "synthetic power grasp (hand-nn motor-unit generator, seed {}), 8 channels at {} Hz, plateau {:.1} N of the generator",
            1000 + args.seed,
            session.sample_rate_hz,
            Grasp::PowerGrasp.plateau_fraction_mvc() * config.mvc_force_n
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
) -> CliResult<EmgForceEstimator> {
    EmgForceEstimator::new(network.clone(), config, EMG_CHANNELS, scaler, calibration)
        .map_err(|e| CliError::control("--network", e))
}

/// Accuracy and MAE of the network on `features` against `truth`.
fn score(
    network: &TrainedMlp,
    features: &DMatrix<f64>,
    truth: &[f64],
    item: &'static str,
) -> CliResult<Metrics> {
    let err = nn_error(item);
    let predicted = network.predict_batch(features).map_err(&err)?;
    Metrics::compute(truth, predicted.as_slice()).map_err(&err)
}

/// The last 30 % of a real recording (after protocol (a)'s gap), at its
/// 200 Hz, with the feature scaler of its first 70 %.
fn recorded_emg(args: &HybridArgs, calibration: ForceCalibration) -> CliResult<EmgPlayback> {
    let (path, recording) = load_played_recording(args)?;
    let err = |e: hand_nn::NnError| {
        CliError::argument("--recording", format!("`{}`: {e}", path.display()))
    };
    let config = quick_protocol();
    let split = per_session_split(&recording, &config, None).map_err(err)?;
    let (network, origin) = match &args.network {
        Some(p) => (load_network(p)?, format!("file {}", p.display())),
        None => {
            let targets =
                DMatrix::from_column_slice(split.y_train.len(), 1, split.y_train.as_slice());
            let (network, record) =
                train(&config.trainer, &split.x_train, &targets).map_err(err)?;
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
    let data = windowed_dataset(&recording, &config.features).map_err(err)?;
    let n_train = split.x_train.nrows();
    let scaler = MinMaxScaler::fit(&data.features.rows(0, n_train).into_owned()).map_err(err)?;
    let emg = &config.features.emg;
    let gap = emg.window.div_ceil(emg.hop) - 1;
    let start = data.window_starts[n_train + gap];
    let rate = recording.sample_rate_hz;
    let rows = (args.duration * rate).ceil() as usize + 1;
    if start + rows > recording.n_samples() {
        return Err(CliError::argument(
            "--duration",
            format!(
                "{} s needs {rows} rows of recording {} after row {start}; it has {}",
                args.duration,
                recording.name,
                recording.n_samples()
            ),
        ));
    }
    let metrics = score(
        &network,
        &split.x_test,
        split.y_test.as_slice(),
        "--network",
    )?;
    let estimator = bare_estimator(&network, emg, Some(scaler), calibration)?;
    Ok(EmgPlayback {
        samples: recording.emg.rows(start, rows).into_owned(),
        rate_hz: rate,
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

/// `--recording` (or the shared 01.csv), loaded; errors name the file.
fn load_played_recording(args: &HybridArgs) -> CliResult<(PathBuf, Recording)> {
    let path = match &args.recording {
        Some(p) => p.clone(),
        None => default_data_dir()
            .map_err(|e| CliError::argument("--recording", e.to_string()))?
            .join("01.csv"),
    };
    let recording = load_recording(&path, &LoadOptions::default()).map_err(|e| CliError::Read {
        what: "EMG recording (--recording)".into(),
        path: path.display().to_string(),
        source: e.into(),
    })?;
    Ok((path, recording))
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

/// `--model`: the recording streamed through the saved model. The whole
/// recording is streamed once to score the estimates against its measured
/// force (and against the batch `predict` on the same calibration EMG);
/// the closed loop then plays the `--duration` rows after the calibration
/// through a stream primed with the rows before them.
fn streamed_emg(
    args: &HybridArgs,
    model_path: &Path,
    force: ForceCalibration,
) -> CliResult<EmgPlayback> {
    let model = EmgForceModel::load(model_path).map_err(|e| CliError::Read {
        what: "EMG → force model (--model)".into(),
        path: model_path.display().to_string(),
        source: e.into(),
    })?;
    let (path, recording) = load_played_recording(args)?;
    let rate = recording.sample_rate_hz;
    let (calibration, calibration_emg, calibration_label) = match &args.calibration {
        Some(cal) => {
            let c = load_recording(cal, &LoadOptions::default()).map_err(|e| CliError::Read {
                what: "calibration recording (--calibration)".into(),
                path: cal.display().to_string(),
                source: e.into(),
            })?;
            (
                StreamCalibration::Recording(c.emg.clone()),
                c.emg,
                format!("calibration recording {} ({})", c.name, cal.display()),
            )
        }
        None => {
            let t = args.calibration_s.unwrap_or(DEFAULT_CALIBRATION_S);
            if !(t.is_finite() && t > 0.0) {
                return Err(CliError::argument(
                    "--calibration-s",
                    format!("{t} s is not a positive time"),
                ));
            }
            let rows = ((t * rate) as usize).min(recording.n_samples());
            (
                StreamCalibration::FirstSeconds(t),
                recording.emg.rows(0, rows).into_owned(),
                format!("the first {t} s of the recording ({rows} rows)"),
            )
        }
    };
    let named = |item: &'static str| {
        let path = path.clone();
        move |e: hand_nn::NnError| CliError::argument(item, format!("`{}`: {e}", path.display()))
    };
    let mut stream = EmgForceStream::new(&model, rate, &calibration).map_err(named(
        if args.calibration.is_some() {
            "--calibration"
        } else {
            "--calibration-s"
        },
    ))?;
    let start = stream.calibration_rows();
    let mut whole = stream.clone();
    let estimates = push_rows(&mut whole, &recording.emg, 0..recording.n_samples())
        .map_err(named("--recording"))?;
    if estimates.is_empty() {
        return Err(CliError::argument(
            "--recording",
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
        .map_err(named("--recording"))?
        .ok_or_else(|| {
            CliError::argument(
                "--recording",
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
        .map_err(named("--recording"))?;
    let difference = estimates
        .iter()
        .map(|e| (e.force - batch.force[e.window]).abs())
        .fold(0.0, f64::max);
    let rows = (args.duration * rate).ceil() as usize + 1;
    if start + rows > recording.n_samples() {
        return Err(CliError::argument(
            "--duration",
            format!(
                "{} s needs {rows} rows of recording {} after the calibration's {start}; it has {}",
                args.duration,
                recording.name,
                recording.n_samples()
            ),
        ));
    }
    push_rows(&mut stream, &recording.emg, 0..start).map_err(named("--recording"))?;
    let estimator = EmgForceEstimator::from_model(stream, force)
        .map_err(|e| CliError::control("--model", e))?;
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
        samples: recording.emg.rows(start, rows).into_owned(),
        rate_hz: rate,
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

/// What the simulation recorded at each control step.
struct RunResult {
    series: HybridSeries,
    changed_joints: usize,
    changed_samples: usize,
    glove_samples: usize,
}

/// The closed loop: 1 kHz control (glove samples when due, EMG samples
/// when due, reference, law), 10 kHz physics with the walls.
fn simulate(
    model: &Model,
    mut pipeline: HybridPipeline,
    mut walls: TipWalls,
    glove: &GloveRecording,
    emg: &EmgPlayback,
    duration: f64,
) -> CliResult<RunResult> {
    let n = model.nq();
    let fingers = model.fingers().len();
    let sim_err = |e| CliError::control("simulation", e);
    let mut control =
        HybridPostureForce::new(model, &vec![KP; n], &vec![KD; n], true).map_err(sim_err)?;
    let mut data = DynamicsData::new(model);
    let mut reference = Reference::new(model);
    pipeline
        .glove_sample(glove.times[0], &glove.readings[0])
        .map_err(sim_err)?;
    pipeline
        .fill_reference(0.0, &mut reference)
        .map_err(sim_err)?;
    let mut sim = Simulator::new(model.clone(), IntegratorKind::Rk4, SIM_DT)
        .map_err(|e| CliError::dynamics("simulation", e))?;
    sim.set_state(&reference.q, &vec![0.0; n])
        .map_err(|e| CliError::dynamics("simulation", e))?;
    let steps_per_control = (CONTROL_DT / SIM_DT).round() as usize;
    let control_steps = (duration / CONTROL_DT).round() as usize;
    let mut series = HybridSeries::with_capacity(control_steps + 1, n, fingers);
    let mut tau_control = vec![0.0; n];
    let mut glove_index = 1;
    let mut emg_index = 0;
    let mut emg_sample = [0.0; EMG_CHANNELS];
    let mut step = 0usize;
    let eps = 1e-9;
    let mut record_pending = false;
    sim.try_run(
        control_steps as f64 * CONTROL_DT - 0.5 * SIM_DT,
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
            Ok::<(), hand_control::ControlError>(())
        },
    )
    .map_err(sim_err)?;
    Ok(RunResult {
        series,
        changed_joints: pipeline.changed_joints(),
        changed_samples: pipeline.changed_samples(),
        glove_samples: pipeline.glove_samples(),
    })
}

/// RMS and max of `values` (0 for none).
fn rms_max(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut sum, mut max, mut count) = (0.0, 0.0f64, 0usize);
    for v in values {
        sum += v * v;
        max = max.max(v.abs());
        count += 1;
    }
    if count == 0 {
        (0.0, 0.0)
    } else {
        ((sum / count as f64).sqrt(), max)
    }
}

fn report(
    args: &HybridArgs,
    model: &Model,
    emg: &EmgPlayback,
    run: &RunResult,
    hold: [f64; 2],
    calibration: ForceCalibration,
) -> HybridReport {
    let s = &run.series;
    let deg = 180.0 / std::f64::consts::PI;
    let mut joint_tracking = Vec::new();
    let joint_error = |coordinates: &[usize]| {
        rms_max((0..s.len()).flat_map(|k| {
            coordinates
                .iter()
                .map(move |&i| deg * (s.q_desired[k][i] - s.q[k][i]))
        }))
    };
    for finger in model.fingers() {
        let (rms, max) = joint_error(&finger.coordinates);
        joint_tracking.push(JointTracking {
            finger: finger.name.clone(),
            rms_deg: rms,
            max_deg: max,
        });
    }
    let all: Vec<usize> = (0..model.nq()).collect();
    let (rms, max) = joint_error(&all);
    joint_tracking.push(JointTracking {
        finger: "all".into(),
        rms_deg: rms,
        max_deg: max,
    });
    let in_hold: Vec<usize> = (0..s.len())
        .filter(|&k| s.time[k] >= hold[0] && s.time[k] <= hold[1])
        .collect();
    let force_row = |name: String, fingers: &[usize]| {
        let pairs: Vec<(f64, f64)> = in_hold
            .iter()
            .flat_map(|&k| {
                fingers
                    .iter()
                    .map(move |&f| (s.desired[k][f], s.contact[k][f]))
            })
            .collect();
        let count = pairs.len().max(1) as f64;
        let mean_desired = pairs.iter().map(|p| p.0).sum::<f64>() / count;
        let mean_contact = pairs.iter().map(|p| p.1).sum::<f64>() / count;
        let (rms, _) = rms_max(pairs.iter().map(|p| p.1 - p.0));
        ForceTracking {
            finger: name,
            mean_desired_n: mean_desired,
            mean_contact_n: mean_contact,
            rms_error_n: rms,
            rms_error_percent: (mean_desired >= 0.05).then(|| 100.0 * rms / mean_desired),
        }
    };
    let mut force_tracking: Vec<ForceTracking> = model
        .fingers()
        .iter()
        .enumerate()
        .map(|(f, finger)| force_row(finger.name.clone(), &[f]))
        .collect();
    let every: Vec<usize> = (0..model.fingers().len()).collect();
    force_tracking.push(force_row("all".into(), &every));
    let debounce = DebounceCount {
        glove_samples: run.glove_samples,
        raw_joint_values: run.glove_samples.saturating_sub(1) * model.nq(),
        debounced_changes: run.changed_joints,
        samples_with_change: run.changed_samples,
        threshold_deg: Debounce::DEFAULT_THRESHOLD * deg,
    };
    let network = emg.estimator.network();
    let hidden: Vec<usize> = network
        .mlp()
        .architecture()
        .layers()
        .split_last()
        .map(|(_, h)| h.iter().map(|l| l.neurons).collect())
        .unwrap_or_default();
    let network = NetworkInfo {
        origin: emg.origin.clone(),
        inputs: network.inputs(),
        hidden: hidden.clone(),
        epochs: network.metadata().epochs,
        accuracy_percent: emg.metrics.accuracy_percent,
        mae: emg.metrics.mae,
        windows: emg.metrics.n_test,
    };
    let row = |q: &str, p: String, o: String| PaperRow {
        quantity: q.into(),
        paper: p,
        ours: o,
    };
    let all_force = force_tracking.last().expect("the `all` row");
    let mut paper_rows = vec![
        row(
            "EMG force prediction accuracy (%)",
            format!("{} (mean of 4 grasps, 87.8–89.8)", paper::ACCURACY_PERCENT),
            format!(
                "{:.1} ({} windows of the played EMG)",
                network.accuracy_percent, network.windows
            ),
        ),
        row(
            "EMG force MAE (normalised)",
            format!("{}–{} per grasp", paper::MAE_RANGE.0, paper::MAE_RANGE.1),
            format!("{:.3}", network.mae),
        ),
        row(
            "hidden neurons",
            paper::HIDDEN.to_string(),
            format!("{hidden:?}"),
        ),
        row(
            "debounce threshold",
            format!("{} deg", paper::DEBOUNCE_DEG),
            format!("{:.1} deg", debounce.threshold_deg),
        ),
        row(
            "data-glove rate",
            format!("{} Hz", paper::GLOVE_HZ),
            format!("{} Hz", 30.0),
        ),
        row(
            "EMG rate",
            format!("{} Hz", paper::EMG_HZ),
            format!("{} Hz", emg.rate_hz),
        ),
        row(
            "force range",
            format!("0–{} N (sensor)", paper::FORCE_RANGE_N),
            format!("F = {} N · clamp(y, 0, 1)", calibration.max_force_n),
        ),
        row(
            "joint tracking RMS / max (deg)",
            "not reported".into(),
            format!(
                "{:.2} / {:.2}",
                joint_tracking.last().map_or(0.0, |j| j.rms_deg),
                joint_tracking.last().map_or(0.0, |j| j.max_deg)
            ),
        ),
        row(
            "fingertip force RMS error during hold",
            "not reported (thumb force only, no controller loop)".into(),
            match all_force.rms_error_percent {
                Some(p) => format!("{:.3} N ({p:.1} % of mean F_d)", all_force.rms_error_n),
                None => format!("{:.3} N", all_force.rms_error_n),
            },
        ),
    ];
    if let Some(st) = &emg.streaming {
        paper_rows.insert(
            2,
            row(
                "EMG force MAE, a person the model never saw (streamed)",
                format!("target ≤ {} (issue 23)", st.mae_target),
                format!(
                    "{:.3} (R² {:.2}, {} windows after {})",
                    st.mae, st.r_squared, st.scored_windows, st.calibration
                ),
            ),
        );
        paper_rows.insert(
            3,
            row(
                "EMG force latency: filters + window centre",
                "not reported".into(),
                format!(
                    "{:.1} ms + {:.1} ms = {:.1} ms, an estimate every {:.0} ms",
                    st.latency.filters_ms,
                    st.latency.window_ms,
                    st.latency.total_ms,
                    st.latency.hop_ms
                ),
            ),
        );
    }
    HybridReport {
        model: model.name.clone(),
        emg: args.emg,
        emg_description: emg.description.clone(),
        emg_rate_hz: emg.rate_hz,
        duration_s: args.duration,
        hold_s: hold,
        max_force_n: calibration.max_force_n,
        kp: KP,
        kd: KD,
        wall_stiffness: WALL_STIFFNESS,
        wall_damping: WALL_DAMPING,
        network,
        streaming: emg.streaming.clone(),
        joint_tracking,
        force_tracking,
        debounce,
        paper: paper_rows,
    }
}

fn print_report(r: &HybridReport, out: &mut dyn Write) -> CliResult<()> {
    writeln!(
        out,
        "# paper 000 hybrid posture/force: {}, glove + {:?} EMG, {} s\n",
        r.model, r.emg, r.duration_s
    )?;
    writeln!(out, "EMG: {}", r.emg_description)?;
    writeln!(
        out,
        "network: {} ({} inputs, hidden {:?}, {} epochs)",
        r.network.origin, r.network.inputs, r.network.hidden, r.network.epochs
    )?;
    writeln!(
        out,
        "law: tau = sum J^T F_d + Kp (q_d - q) + Kd (qd_d - qd) + G, Kp {} N·m/rad, Kd {} N·m·s/rad, 1 kHz; RK4 {} ms",
        r.kp,
        r.kd,
        SIM_DT * 1e3
    )?;
    writeln!(
        out,
        "walls: k {} N/m, c {} N·s/m, at the fingertips of the hold posture; hold {:.2}–{:.2} s; F_d = share · {} N · clamp(y, 0, 1) (thumb share 1, fingers 1/4)\n",
        r.wall_stiffness, r.wall_damping, r.hold_s[0], r.hold_s[1], r.max_force_n
    )?;
    if let Some(st) = &r.streaming {
        writeln!(out, "## Saved model streamed over the whole recording\n")?;
        writeln!(out, "pipeline: {}", st.pipeline)?;
        writeln!(
            out,
            "normalisation fitted on {}; channel rotation {}",
            st.calibration, st.rotation
        )?;
        writeln!(
            out,
            "force MAE {:.3} (normalised; target ≤ {}), R² {:.3}, accuracy {:.1} % on {} scored of {} estimated windows",
            st.mae, st.mae_target, st.r_squared, st.accuracy_percent, st.scored_windows, st.estimated_windows
        )?;
        writeln!(
            out,
            "stream vs batch predict: max |difference| {:.1e}",
            st.max_stream_batch_difference
        )?;
        let l = &st.latency;
        writeln!(
            out,
            "latency: filters {:.1} ms (group delay at {:.0} Hz) + window centre {:.1} ms = {:.1} ms; an estimate every {:.0} ms, {:.1} ms behind the force it estimates\n",
            l.filters_ms, l.at_hz, l.window_ms, l.total_ms, l.hop_ms, l.behind_force_ms
        )?;
    }
    writeln!(out, "## Joint tracking q_d − q (whole run)\n")?;
    writeln!(out, "| finger | RMS (deg) | max (deg) |")?;
    writeln!(out, "|---|---|---|")?;
    for j in &r.joint_tracking {
        writeln!(
            out,
            "| {} | {:.3} | {:.3} |",
            j.finger, j.rms_deg, j.max_deg
        )?;
    }
    writeln!(
        out,
        "\n## Fingertip force during the hold (F_contact − F_d)\n"
    )?;
    writeln!(
        out,
        "| finger | mean F_d (N) | mean F_contact (N) | RMS error (N) | RMS error (%) |"
    )?;
    writeln!(out, "|---|---|---|---|---|")?;
    for f in &r.force_tracking {
        writeln!(
            out,
            "| {} | {:.3} | {:.3} | {:.3} | {} |",
            f.finger,
            f.mean_desired_n,
            f.mean_contact_n,
            f.rms_error_n,
            f.rms_error_percent
                .map_or("—".to_string(), |p| format!("{p:.1}"))
        )?;
    }
    let d = &r.debounce;
    writeln!(out, "\n## Glove debounce ({:.1}°)\n", d.threshold_deg)?;
    writeln!(
        out,
        "| raw glove samples | raw joint values | debounced target changes | samples with a change |"
    )?;
    writeln!(out, "|---|---|---|---|")?;
    writeln!(
        out,
        "| {} | {} | {} | {} |",
        d.glove_samples, d.raw_joint_values, d.debounced_changes, d.samples_with_change
    )?;
    writeln!(out, "\n## Paper 000 beside ours\n")?;
    writeln!(out, "| quantity | paper 000 | ours |")?;
    writeln!(out, "|---|---|---|")?;
    for p in &r.paper {
        writeln!(out, "| {} | {} | {} |", p.quantity, p.paper, p.ours)?;
    }
    Ok(())
}
