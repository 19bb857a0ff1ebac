//! Scores of a model on recordings with measured force: per recording and
//! pooled, for one train → test pair of recording sets or for
//! leave-one-subject-out folds.
//!
//! The test recordings' force is read only after their predictions are
//! made, and only to score them: each test recording's windows with enough
//! measured force ([`window_force`]) are normalised by that recording's own
//! min–max, F* = (F − min F)/(max F − min F), the unit of its MAE and
//! RMSE (as in the per-session protocol). Pooled metrics are computed over
//! the concatenated normalised windows of all test recordings.

use hand_check::InputError;
use std::time::Instant;

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use super::model::{training_set, EmgForceModel, ForcePrediction};
use super::settings::PipelineSettings;
use crate::cpu_time::thread_cpu_seconds;
use crate::emg::splits::{leave_one_subject_out, stack, Split};
use crate::emg::windowed::{normalise_force, window_force};
use crate::emg::Recording;
use crate::error::{NnError, Result};
use crate::metrics::Metrics;
use crate::training::TrainerConfig;

/// The scored windows of one recording.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordingScore {
    /// Recording name.
    pub name: String,
    /// Metrics on normalised force.
    pub metrics: Metrics,
    /// Channel rotation applied.
    pub rotation: usize,
    /// Indices (into the prediction) of the scored windows.
    #[serde(skip)]
    pub windows: Vec<usize>,
    /// Measured normalised force of the scored windows.
    #[serde(skip)]
    pub measured: Vec<f64>,
    /// Predicted force of the scored windows.
    #[serde(skip)]
    pub predicted: Vec<f64>,
}

/// Scores `prediction` (made by a model with settings `settings`) on the
/// measured force of `recording`; `None` when the recording has no
/// measured force. Errors name the recording.
pub fn score_prediction(
    recording: &Recording,
    prediction: &ForcePrediction,
    settings: &PipelineSettings,
) -> Result<Option<RecordingScore>> {
    if !recording.has_force() {
        return Ok(None);
    }
    let targets = window_force(recording, &prediction.window_starts, &settings.features);
    let windows: Vec<usize> = (0..targets.len())
        .filter(|&j| targets[j].is_some())
        .collect();
    let named = |e: NnError| NnError::InsufficientData {
        what: format!("scores of recording {}", recording.name),
        reason: e.to_string(),
    };
    let force = DVector::from_iterator(windows.len(), windows.iter().filter_map(|&j| targets[j]));
    if force.len() < 2 {
        return Err(named(NnError::InsufficientData {
            what: "measured force".into(),
            reason: format!("{} windows", force.len()),
        }));
    }
    let measured = normalise_force(&force).map_err(named)?;
    let predicted: Vec<f64> = windows.iter().map(|&j| prediction.force[j]).collect();
    Ok(Some(RecordingScore {
        name: recording.name.clone(),
        metrics: Metrics::compute(measured.as_slice(), &predicted).map_err(named)?,
        rotation: prediction.rotation,
        windows,
        measured: measured.as_slice().to_vec(),
        predicted,
    }))
}

/// Metrics over the concatenated windows of `scores`.
pub fn pooled(scores: &[RecordingScore]) -> Result<Metrics> {
    let measured: Vec<f64> = scores.iter().flat_map(|s| s.measured.clone()).collect();
    let predicted: Vec<f64> = scores.iter().flat_map(|s| s.predicted.clone()).collect();
    Metrics::compute(&measured, &predicted)
}

/// How the network of a [`TrainTestReport`] was trained.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrainingSummary {
    /// Training recordings.
    pub recordings: usize,
    /// Training windows.
    pub windows: usize,
    /// EMG → force delay used, rows.
    pub lag: usize,
    /// Optimiser epochs.
    pub epochs: usize,
    /// Cost/gradient evaluations.
    pub evaluations: usize,
    /// Wall-clock seconds of training (not reproducible).
    pub seconds: f64,
    /// CPU seconds of the training thread (`None` where unavailable).
    pub cpu_seconds: Option<f64>,
    /// MAE on the training windows.
    pub train_mae: f64,
}

/// Scores of one trained network on a set of test recordings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrainTestReport {
    /// Label of the test set (e.g. a fold).
    pub name: String,
    /// Per test recording with measured force.
    pub recordings: Vec<RecordingScore>,
    /// Over all scored windows.
    pub pooled: Metrics,
    /// The training.
    pub training: TrainingSummary,
}

/// What [`train_and_score`] returns.
#[derive(Debug, Clone)]
pub struct TrainedAndScored {
    /// The trained model.
    pub model: EmgForceModel,
    /// Its scores.
    pub report: TrainTestReport,
    /// The training windows and the scored test windows as matrices (for
    /// the comparison with scikit-learn; `tests` names each recording's
    /// rows).
    pub split: Split,
}

/// Which EMG of a test recording sets its input normalisation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum TestCalibration {
    /// All of its windows.
    WholeRecording,
    /// Only its first T seconds: a short calibration at the start of a
    /// session.
    FirstSeconds(f64),
}

impl TestCalibration {
    /// The calibration EMG of `recording`: `None` for the whole recording,
    /// else its first ⌊T·fs⌋ rows (all of them if shorter).
    pub fn segment(&self, recording: &Recording) -> Result<Option<DMatrix<f64>>> {
        match *self {
            Self::WholeRecording => Ok(None),
            Self::FirstSeconds(t) => {
                if !(t.is_finite() && t > 0.0) {
                    return Err(NnError::Input(InputError::InvalidParameter {
                        what: "calibration length".into(),
                        reason: format!("{t} s is not a positive time"),
                    }));
                }
                let rows = ((t * recording.sample_rate_hz) as usize).min(recording.emg.nrows());
                Ok(Some(recording.emg.rows(0, rows).into_owned()))
            }
        }
    }
}

/// Trains on every recording of `train`, predicts every recording of
/// `test` from its EMG (normalised as `calibration` says), then scores the
/// predictions (see the module documentation). `name` labels the report.
pub fn train_and_score(
    name: &str,
    train: &[&Recording],
    test: &[&Recording],
    settings: &PipelineSettings,
    trainer: &TrainerConfig,
    calibration: TestCalibration,
) -> Result<TrainedAndScored> {
    let set = training_set(train, settings)?;
    let cpu_start = thread_cpu_seconds();
    let start = Instant::now();
    let (model, record) = EmgForceModel::fit_set(&set, trainer)?;
    let seconds = start.elapsed().as_secs_f64();
    let cpu_seconds = cpu_start.zip(thread_cpu_seconds()).map(|(a, b)| b - a);
    let predictions: Vec<(ForcePrediction, DMatrix<f64>)> = test
        .iter()
        .map(|r| {
            let segment = calibration.segment(r)?;
            let (x, blocks, k) =
                model.inputs(&r.name, &r.emg, r.sample_rate_hz, segment.as_ref())?;
            let p = model.predict_inputs(&x, &blocks.window_starts, k, r.sample_rate_hz)?;
            Ok((p, x))
        })
        .collect::<Result<_>>()?;
    let mut recordings = Vec::new();
    let mut test_parts = Vec::new();
    let mut tests = Vec::new();
    let mut at = 0;
    for (r, (p, x)) in test.iter().zip(&predictions) {
        if let Some(s) = score_prediction(r, p, model.settings())? {
            let n = s.windows.len();
            tests.push((s.name.clone(), at..at + n, s.rotation, x.nrows() - n));
            test_parts.push((
                x.select_rows(&s.windows),
                DVector::from_column_slice(&s.measured),
            ));
            at += n;
            recordings.push(s);
        }
    }
    if recordings.is_empty() {
        return Err(NnError::InsufficientData {
            what: format!("test recordings of {name}"),
            reason: "none has measured force".into(),
        });
    }
    let fit = model.network().predict_batch(&set.x)?;
    let train_mae = crate::metrics::mae(set.y.as_slice(), fit.as_slice())?;
    let (x_test, y_test) = stack(test_parts.iter());
    let report = TrainTestReport {
        name: name.to_string(),
        pooled: pooled(&recordings)?,
        recordings,
        training: TrainingSummary {
            recordings: train.len(),
            windows: set.y.len(),
            lag: set.settings.features.lag,
            epochs: record.epochs,
            evaluations: record.evaluations,
            seconds,
            cpu_seconds,
            train_mae,
        },
    };
    let split = Split {
        name: name.to_string(),
        x_train: set.x,
        y_train: set.y,
        x_test,
        y_test,
        tests,
        lag: set.settings.features.lag,
    };
    Ok(TrainedAndScored {
        model,
        report,
        split,
    })
}

/// Leave-one-subject-out over `recordings` stored in subject order,
/// `per_subject` consecutive recordings per subject
/// ([`leave_one_subject_out`], whose grouping of the shared recordings is
/// an assumption): one [`train_and_score`] per subject.
pub fn leave_one_subject_out_scores(
    recordings: &[Recording],
    per_subject: usize,
    settings: &PipelineSettings,
    trainer: &TrainerConfig,
    calibration: TestCalibration,
) -> Result<Vec<TrainedAndScored>> {
    leave_one_subject_out(recordings, per_subject)?
        .iter()
        .map(|fold| {
            let pick = |inside: bool| -> Vec<&Recording> {
                recordings
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| fold.test.contains(i) == inside)
                    .map(|(_, r)| r)
                    .collect()
            };
            let (train, test) = (pick(false), pick(true));
            train_and_score(&fold.name, &train, &test, settings, trainer, calibration)
        })
        .collect()
}
