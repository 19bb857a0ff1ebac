//! The report of the hybrid experiment ([`HybridReport`]) and the metrics
//! it is built from: joint tracking per finger, fingertip force tracking
//! during the hold, the debounce count, the network's scores and the
//! paper's figures beside ours.

use hand_control::glove::Debounce;
use hand_control::ForceCalibration;
use hand_kinematics::Model;
use serde::Serialize;

use super::closed_loop::ClosedLoopRun;
use super::config::{EmgSource, HybridConfig};
use super::emg_playback::EmgPlayback;
use super::streaming_info::StreamingInfo;
use super::{paper, KD, KP, WALL_DAMPING, WALL_STIFFNESS};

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
    /// estimator reproduces it, `hand-control/tests/suite/hybrid_pipeline.rs`);
    /// with a saved model, of the streamed estimates over the whole recording.
    pub accuracy_percent: f64,
    /// Test MAE on the played EMG (normalised force).
    pub mae: f64,
    /// Test windows scored.
    pub windows: usize,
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

/// The whole report of [`run_hybrid`](super::run_hybrid).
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
    /// The saved model streamed over the whole recording ([`HybridEmg::Streamed`](super::HybridEmg::Streamed)).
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

/// The report of a run of `config` on `model`: the metrics of `run`, the
/// network of `emg`, the hold phase `hold` (s) and the force calibration.
pub(crate) fn report(
    config: &HybridConfig,
    model: &Model,
    emg: &EmgPlayback,
    run: &ClosedLoopRun,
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
            format!("{} Hz", emg.samples.rate_hz),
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
        emg: config.emg.source(),
        emg_description: emg.description.clone(),
        emg_rate_hz: emg.samples.rate_hz,
        duration_s: config.duration_s,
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
