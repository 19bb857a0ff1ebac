//! The two evaluation protocols on real (or synthetic) recordings.
//!
//! * **(a) per-session calibration** ([`per_session`]), the way a prosthesis
//!   is calibrated: for each recording the first 70 % of its windows train,
//!   the last 30 % test. The windows that overlap the boundary
//!   (⌈w/hop⌉ − 1 of them) are left out, so no EMG row is in both parts.
//!   Features are min–max scaled per recording with the range of its
//!   training part; the force is normalised per recording,
//!   F* = (F − min F)/(max F − min F) over all its kept windows (the unit of
//!   the reported MAE and RMSE; a maximum-contraction calibration would
//!   give the same unit).
//! * **(b) generalisation** ([`cross_session`]): train on some recordings,
//!   test on recordings never seen, by [`Fold`]s such as
//!   [`hand_nn::emg::leave_one_subject_out`]. Targets are per-recording normalised force
//!   as in (a). Without remedies the features are the raw windowed features
//!   (the trainer's min–max scaler is fitted on the pooled training rows).
//!   The [`Remedies`]: per-session min–max normalisation of the features
//!   (each recording over its own windows, EMG only, no force needed),
//!   channel-rotation alignment ([`hand_nn::emg::alignment`]) and an EMG → force
//!   delay chosen on the training recordings ([`hand_nn::emg::lag`]).
//!
//! Metrics per test recording: accuracy % ([`hand_nn::prediction_accuracy_percent`]),
//! MAE, RMSE, R² (all on normalised force). Training is deterministic
//! (seeded by [`TrainerConfig::seed`]); only the measured training times
//! vary between runs.

use hand_nn::InputError;
use std::time::Instant;

use nalgebra::{DMatrix, DVector};

use hand_nn::emg::{
    activation_pattern, align_to_reference, best_rotation, normalise_force, rotate_channels,
    scale_per_session, search_lag, stack, windowed_dataset, FeatureConfig, Fold, Recording, Split,
    WindowedData,
};
use hand_nn::{
    mae, thread_cpu_seconds, train, Activation, LayerSpec, Metrics, NnError, Result, TrainerConfig,
};

use super::mean_sd::MeanSd;

/// Settings shared by both protocols: start from `Default` (or
/// [`ProtocolConfig::with_hidden`]) and set the fields.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ProtocolConfig {
    /// Features and targets.
    pub features: FeatureConfig,
    /// The MLP and its training.
    pub trainer: TrainerConfig,
    /// Share of each recording's windows that trains in protocol (a).
    pub train_fraction: f64,
}

impl Default for ProtocolConfig {
    /// [`FeatureConfig::default`], the study's network
    /// ([`TrainerConfig::emg_force`]: 10 sigmoid hidden neurons, BFGS, early
    /// stopping) and a 70 % training share.
    fn default() -> Self {
        Self {
            features: FeatureConfig::default(),
            trainer: TrainerConfig::emg_force(),
            train_fraction: 0.7,
        }
    }
}

impl ProtocolConfig {
    /// The same settings with one hidden layer of `neurons` sigmoid neurons.
    pub fn with_hidden(&self, neurons: usize) -> Self {
        let mut c = self.clone();
        c.trainer.hidden = vec![LayerSpec::new(neurons, Activation::Sigmoid)];
        c
    }
}

/// The literature's remedies for cross-session (b) evaluation.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Remedies {
    /// Min–max scale each recording's features over its own windows.
    pub per_session_normalisation: bool,
    /// Rotate each recording's channels onto the training reference.
    pub channel_alignment: bool,
    /// Search the EMG → force delay (rows) among these on the training data;
    /// `None` uses [`FeatureConfig::lag`].
    pub lag_candidates: Option<Vec<usize>>,
}

impl Remedies {
    /// A short label such as `norm+align+lag`, or `none`.
    pub fn label(&self) -> String {
        let mut parts = Vec::new();
        if self.per_session_normalisation {
            parts.push("norm");
        }
        if self.channel_alignment {
            parts.push("align");
        }
        if self.lag_candidates.is_some() {
            parts.push("lag");
        }
        if parts.is_empty() {
            "none".into()
        } else {
            parts.join("+")
        }
    }
}

/// The result of one test recording.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RecordingResult {
    /// Recording name.
    pub name: String,
    /// Test metrics.
    pub metrics: Metrics,
    /// MAE on the training rows of the model that was tested.
    pub train_mae: f64,
    /// Wall-clock seconds of the `train` call (not reproducible).
    pub train_seconds: f64,
    /// CPU seconds of the `train` call ([`hand_nn::thread_cpu_seconds`];
    /// `None` where unavailable). Less dependent on other load than
    /// `train_seconds`.
    pub train_cpu_seconds: Option<f64>,
    /// Optimiser epochs run.
    pub epochs: usize,
    /// Cost/gradient evaluations of the optimiser.
    pub evaluations: usize,
    /// EMG → force delay used, rows.
    pub lag: usize,
    /// Channel rotation applied (0 without alignment).
    pub rotation: usize,
    /// Windows dropped for too few measured force samples.
    pub dropped_windows: usize,
}

/// The first `rows` rows of a recording (its dropped list cut to match).
fn head(recording: &Recording, rows: usize) -> Recording {
    Recording {
        name: recording.name.clone(),
        sample_rate_hz: recording.sample_rate_hz,
        emg: recording.emg.rows(0, rows).into_owned(),
        force: recording.force.rows(0, rows).into_owned(),
        force_valid: recording.force_valid[..rows].to_vec(),
        dropped: recording
            .dropped
            .iter()
            .filter(|d| d.row < rows)
            .cloned()
            .collect(),
        emg_updates: recording.emg_updates,
    }
}

/// The protocol (a) split of one recording. With `lag_candidates` the delay
/// is searched on the training part of the recording only.
pub fn per_session_split(
    recording: &Recording,
    config: &ProtocolConfig,
    lag_candidates: Option<&[usize]>,
) -> Result<Split> {
    let f = config.train_fraction;
    if !(f > 0.0 && f < 1.0) {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: "train_fraction".into(),
            reason: format!("{f} is not in (0, 1)"),
        }));
    }
    let lag = match lag_candidates {
        Some(c) => {
            let cut = (f * recording.n_samples() as f64).round() as usize;
            search_lag(&[&head(recording, cut)], c, &config.features)?.lag
        }
        None => config.features.lag,
    };
    let data = windowed_dataset(recording, &config.features.with_lag(lag))?;
    let n = data.len();
    let n_train = (f * n as f64).round() as usize;
    let gap = config.features.emg.window.div_ceil(config.features.emg.hop) - 1;
    if n_train < 2 || n_train + gap + 2 > n {
        return Err(NnError::InsufficientData {
            what: format!("per-session split of recording {}", recording.name),
            reason: format!("{n} windows"),
        });
    }
    let x = scale_per_session(&data.features, 0..n_train)?;
    let y = normalise_force(&data.force)?;
    let test = n_train + gap..n;
    Ok(Split {
        name: recording.name.clone(),
        x_train: x.rows(0, n_train).into_owned(),
        y_train: y.rows(0, n_train).into_owned(),
        x_test: x.rows(test.start, test.len()).into_owned(),
        y_test: y.rows(test.start, test.len()).into_owned(),
        tests: vec![(recording.name.clone(), 0..test.len(), 0, data.dropped())],
        lag,
    })
}

/// The protocol (b) split of `fold`: training on every recording not in
/// `fold.test`, with the requested remedies.
pub fn cross_session_split(
    recordings: &[Recording],
    fold: &Fold,
    remedies: &Remedies,
    config: &ProtocolConfig,
) -> Result<Split> {
    if let Some(&i) = fold.test.iter().find(|&&i| i >= recordings.len()) {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: format!("fold {}", fold.name),
            reason: format!("test index {i} but {} recordings", recordings.len()),
        }));
    }
    let train_idx: Vec<usize> = (0..recordings.len())
        .filter(|i| !fold.test.contains(i))
        .collect();
    if train_idx.is_empty() || fold.test.is_empty() {
        return Err(NnError::InsufficientData {
            what: format!("fold {}", fold.name),
            reason: format!(
                "{} training and {} test recordings",
                train_idx.len(),
                fold.test.len()
            ),
        });
    }
    let lag = match &remedies.lag_candidates {
        Some(c) => {
            let train: Vec<&Recording> = train_idx.iter().map(|&i| &recordings[i]).collect();
            search_lag(&train, c, &config.features)?.lag
        }
        None => config.features.lag,
    };
    let cfg = config.features.with_lag(lag);
    let data: Vec<WindowedData> = train_idx
        .iter()
        .chain(&fold.test)
        .map(|&i| windowed_dataset(&recordings[i], &cfg))
        .collect::<Result<_>>()?;
    let rotations = if remedies.channel_alignment {
        let patterns: Vec<_> = data
            .iter()
            .map(|d| activation_pattern(&d.features))
            .collect::<Result<_>>()?;
        let n_train = train_idx.len();
        let (mut rot, reference) = align_to_reference(&patterns[..n_train])?;
        rot.extend(
            patterns[n_train..]
                .iter()
                .map(|p| best_rotation(p, &reference)),
        );
        rot
    } else {
        vec![0; data.len()]
    };
    let prepared: Vec<(DMatrix<f64>, DVector<f64>)> = data
        .iter()
        .zip(&rotations)
        .map(|(d, &k)| {
            let mut x = rotate_channels(&d.features, k)?;
            if remedies.per_session_normalisation {
                x = scale_per_session(&x, 0..d.len())?;
            }
            Ok((x, normalise_force(&d.force)?))
        })
        .collect::<Result<_>>()?;
    let n_train = train_idx.len();
    let (x_train, y_train) = stack(prepared[..n_train].iter());
    let (x_test, y_test) = stack(prepared[n_train..].iter());
    let mut tests = Vec::new();
    let mut at = 0;
    for (j, d) in data[n_train..].iter().enumerate() {
        tests.push((
            d.name.clone(),
            at..at + d.len(),
            rotations[n_train + j],
            d.dropped(),
        ));
        at += d.len();
    }
    Ok(Split {
        name: fold.name.clone(),
        x_train,
        y_train,
        x_test,
        y_test,
        tests,
        lag,
    })
}

/// Trains on `split` and scores each of its test recordings.
pub fn fit_and_score(split: &Split, trainer: &TrainerConfig) -> Result<Vec<RecordingResult>> {
    let t_train = DMatrix::from_column_slice(split.y_train.len(), 1, split.y_train.as_slice());
    let cpu_start = thread_cpu_seconds();
    let start = Instant::now();
    let (model, record) = train(trainer, &split.x_train, &t_train)?;
    let train_seconds = start.elapsed().as_secs_f64();
    let train_cpu_seconds = cpu_start.zip(thread_cpu_seconds()).map(|(a, b)| b - a);
    let fit = model.predict_batch(&split.x_train)?;
    let train_mae = mae(split.y_train.as_slice(), fit.as_slice())?;
    let pred = model.predict_batch(&split.x_test)?;
    split
        .tests
        .iter()
        .map(|(name, rows, rotation, dropped)| {
            let truth = &split.y_test.as_slice()[rows.clone()];
            let p = &pred.as_slice()[rows.clone()];
            Ok(RecordingResult {
                name: name.clone(),
                metrics: Metrics::compute(truth, p).map_err(|e| {
                    NnError::Input(InputError::InvalidParameter {
                        what: format!("metrics of recording {name} in split {}", split.name),
                        reason: e.to_string(),
                    })
                })?,
                train_mae,
                train_seconds,
                train_cpu_seconds,
                epochs: record.epochs,
                evaluations: record.evaluations,
                lag: split.lag,
                rotation: *rotation,
                dropped_windows: *dropped,
            })
        })
        .collect()
}

/// The results of protocol (a).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PerSessionReport {
    /// Whether the delay was searched.
    pub lag_search: bool,
    /// One result per recording.
    pub results: Vec<RecordingResult>,
}

/// Protocol (a) on every recording (see the module documentation).
pub fn per_session(
    recordings: &[Recording],
    config: &ProtocolConfig,
    lag_candidates: Option<&[usize]>,
) -> Result<PerSessionReport> {
    let mut results = Vec::with_capacity(recordings.len());
    for r in recordings {
        let split = per_session_split(r, config, lag_candidates)?;
        results.extend(fit_and_score(&split, &config.trainer)?);
    }
    Ok(PerSessionReport {
        lag_search: lag_candidates.is_some(),
        results,
    })
}

/// The results of one protocol (b) fold.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FoldResult {
    /// The fold.
    pub fold: Fold,
    /// One result per test recording.
    pub results: Vec<RecordingResult>,
}

/// The results of protocol (b) with one set of remedies.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CrossSessionReport {
    /// [`Remedies::label`].
    pub remedies: String,
    /// One entry per fold.
    pub folds: Vec<FoldResult>,
}

impl CrossSessionReport {
    /// Every test recording's result, fold by fold.
    pub fn results(&self) -> impl Iterator<Item = &RecordingResult> {
        self.folds.iter().flat_map(|f| &f.results)
    }
}

/// Protocol (b) over `folds` with `remedies`.
pub fn cross_session(
    recordings: &[Recording],
    folds: &[Fold],
    remedies: &Remedies,
    config: &ProtocolConfig,
) -> Result<CrossSessionReport> {
    let folds = folds
        .iter()
        .map(|fold| {
            let split = cross_session_split(recordings, fold, remedies, config)?;
            Ok(FoldResult {
                fold: fold.clone(),
                results: fit_and_score(&split, &config.trainer)?,
            })
        })
        .collect::<Result<_>>()?;
    Ok(CrossSessionReport {
        remedies: remedies.label(),
        folds,
    })
}

/// One row of [`hidden_size_sweep`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SweepRow {
    /// Hidden neurons.
    pub hidden: usize,
    /// Training MAE over the recordings.
    pub train_mae: MeanSd,
    /// Test MAE over the recordings.
    pub test_mae: MeanSd,
    /// Test accuracy % over the recordings.
    pub accuracy_percent: MeanSd,
}

/// Protocol (a) for each hidden-layer size in `sizes`.
pub fn hidden_size_sweep(
    recordings: &[Recording],
    sizes: &[usize],
    config: &ProtocolConfig,
) -> Result<Vec<SweepRow>> {
    sizes
        .iter()
        .map(|&h| {
            let report = per_session(recordings, &config.with_hidden(h), None)?;
            let r = &report.results;
            Ok(SweepRow {
                hidden: h,
                train_mae: MeanSd::of(r.iter().map(|x| x.train_mae)),
                test_mae: MeanSd::of(r.iter().map(|x| x.metrics.mae)),
                accuracy_percent: MeanSd::of(r.iter().map(|x| x.metrics.accuracy_percent)),
            })
        })
        .collect()
}
