//! A saved EMG → force estimator: the input pipeline, the armband's
//! reference activation pattern, the chosen delay and the network.

use hand_check::InputError;
use std::path::Path;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::inputs::{feature_blocks, model_inputs, FeatureBlocks};
use super::settings::PipelineSettings;
use crate::emg::alignment::{align_to_reference, best_rotation};
use crate::emg::lag::search_lag;
use crate::emg::splits::stack;
use crate::emg::windowed::{normalise_force, window_force};
use crate::emg::{Recording, EMG_CHANNELS};
use crate::error::{check_count, NnError, Result};
use crate::model_io::{from_tagged_json, read_text, to_tagged_json, write_text};
use crate::trained_mlp::TrainedMlp;
use crate::training::{train, TrainerConfig, TrainingRecord};

/// The `format` tag of EMG → force model files.
pub const EMG_FORCE_FORMAT: &str = "dexhand-emg-force";
/// The current EMG → force model file version.
pub const EMG_FORCE_FORMAT_VERSION: u32 = 1;

/// The pooled training windows of [`training_set`].
#[derive(Debug, Clone, PartialEq)]
pub struct TrainingSet {
    /// Inputs, one row per kept window of every recording.
    pub x: DMatrix<f64>,
    /// Force normalised per recording, F* = (F − min F)/(max F − min F).
    pub y: DVector<f64>,
    /// The settings with the chosen delay in `features.lag` (and no
    /// candidates left).
    pub settings: PipelineSettings,
    /// The reference activation pattern (with alignment).
    pub reference: Option<[f64; EMG_CHANNELS]>,
    /// (recording name, rotation, kept windows) per recording.
    pub recordings: Vec<(String, usize, usize)>,
}

/// Builds the training windows: the delay L is searched on `recordings`
/// when `settings.lag_candidates` is set; with alignment, the recordings
/// are rotated onto their common reference
/// ([`crate::emg::align_to_reference`]); inputs come from each
/// recording's EMG ([`model_inputs`]); targets are the windows' mean
/// measured force ([`window_force`]) normalised per recording; windows
/// without enough measured force are left out.
pub fn training_set(recordings: &[&Recording], settings: &PipelineSettings) -> Result<TrainingSet> {
    settings.validate()?;
    if recordings.is_empty() {
        return Err(NnError::InsufficientData {
            what: "EMG → force training".into(),
            reason: "no recordings".into(),
        });
    }
    let mut settings = settings.clone();
    if let Some(c) = settings.lag_candidates.take() {
        settings.features.lag = search_lag(recordings, &c, &settings.features)?.lag;
    }
    let blocks: Vec<FeatureBlocks> = recordings
        .iter()
        .map(|r| feature_blocks(&settings, &r.name, &r.emg, r.sample_rate_hz))
        .collect::<Result<_>>()?;
    let (rotations, reference) = if settings.channel_alignment {
        let patterns: Vec<_> = blocks.iter().map(|b| b.pattern).collect();
        let (rot, reference) = align_to_reference(&patterns)?;
        (rot, Some(reference))
    } else {
        (vec![0; blocks.len()], None)
    };
    let mut parts = Vec::with_capacity(recordings.len());
    let mut summary = Vec::with_capacity(recordings.len());
    for ((r, b), &k) in recordings.iter().zip(&blocks).zip(&rotations) {
        let x = model_inputs(&settings, b, k, None)?;
        let targets = window_force(r, &b.window_starts, &settings.features);
        let kept: Vec<usize> = (0..targets.len())
            .filter(|&j| targets[j].is_some())
            .collect();
        if kept.len() < 2 {
            return Err(NnError::InsufficientData {
                what: format!("training recording {}", r.name),
                reason: format!("{} windows with measured force", kept.len()),
            });
        }
        let force = DVector::from_iterator(kept.len(), kept.iter().filter_map(|&j| targets[j]));
        let y = normalise_force(&force).map_err(|e| NnError::InsufficientData {
            what: format!("training recording {}", r.name),
            reason: e.to_string(),
        })?;
        summary.push((r.name.clone(), k, kept.len()));
        parts.push((x.select_rows(&kept), y));
    }
    let (x, y) = stack(parts.iter());
    Ok(TrainingSet {
        x,
        y,
        settings,
        reference,
        recordings: summary,
    })
}

/// The network's force estimate for each EMG window of one recording.
#[derive(Debug, Clone, PartialEq)]
pub struct ForcePrediction {
    /// First EMG row s_j of each window.
    pub window_starts: Vec<usize>,
    /// Time of the force each window estimates: the centre of its force
    /// window, t_j = (s_j + L + (w − 1)/2)/fs, s.
    pub times_s: Vec<f64>,
    /// Estimated force in the normalised unit of training
    /// (0 = the recording's lowest, 1 = its highest grip).
    pub force: Vec<f64>,
    /// Channel rotation applied (0 without alignment).
    pub rotation: usize,
}

/// A trained EMG → force estimator (see the module documentation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EmgForceModel {
    settings: PipelineSettings,
    reference: Option<[f64; EMG_CHANNELS]>,
    network: TrainedMlp,
}

impl EmgForceModel {
    /// Trains the network with `trainer` on [`training_set`] of `recordings`.
    pub fn fit(
        recordings: &[&Recording],
        settings: &PipelineSettings,
        trainer: &TrainerConfig,
    ) -> Result<(Self, TrainingRecord)> {
        Self::fit_set(&training_set(recordings, settings)?, trainer)
    }

    /// Trains the network with `trainer` on a built training set.
    pub fn fit_set(set: &TrainingSet, trainer: &TrainerConfig) -> Result<(Self, TrainingRecord)> {
        let t = DMatrix::from_column_slice(set.y.len(), 1, set.y.as_slice());
        let (network, record) = train(trainer, &set.x, &t)?;
        let model = Self {
            settings: set.settings.clone(),
            reference: set.reference,
            network,
        };
        model.validate()?;
        Ok((model, record))
    }

    /// Checks that the parts fit together (used after loading).
    pub fn validate(&self) -> Result<()> {
        self.settings.validate()?;
        self.network.validate()?;
        check_count(
            "EMG → force network",
            "inputs",
            self.settings.feature_set.inputs(),
            self.network.inputs(),
        )?;
        check_count("EMG → force network", "outputs", 1, self.network.outputs())?;
        if self.settings.channel_alignment != self.reference.is_some() {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "EMG → force model".into(),
                reason: "channel alignment needs exactly one reference pattern".into(),
            }));
        }
        Ok(())
    }

    /// The input pipeline (with the chosen delay).
    pub fn settings(&self) -> &PipelineSettings {
        &self.settings
    }

    /// The network.
    pub fn network(&self) -> &TrainedMlp {
        &self.network
    }

    /// The reference activation pattern of the armband (with alignment).
    pub fn reference(&self) -> Option<&[f64; EMG_CHANNELS]> {
        self.reference.as_ref()
    }

    /// The network inputs of a recording's EMG (its feature windows and
    /// the rotation used), normalised on the EMG `calibration` (a short
    /// rest / maximal-contraction recording, same sample rate) when given,
    /// else on the recording's own windows ([`model_inputs`]). With
    /// alignment, the rotation is found on the same EMG as the
    /// normalisation (the calibration when given), so that a calibrated
    /// prediction reads nothing of the recording ahead of each window.
    pub fn inputs(
        &self,
        name: &str,
        emg: &DMatrix<f64>,
        sample_rate_hz: f64,
        calibration: Option<&DMatrix<f64>>,
    ) -> Result<(DMatrix<f64>, FeatureBlocks, usize)> {
        let blocks = feature_blocks(&self.settings, name, emg, sample_rate_hz)?;
        let calibration = calibration
            .map(|c| {
                feature_blocks(
                    &self.settings,
                    &format!("{name} (calibration)"),
                    c,
                    sample_rate_hz,
                )
            })
            .transpose()?;
        let pattern = calibration.as_ref().map_or(&blocks.pattern, |c| &c.pattern);
        let rotation = self.reference.map_or(0, |r| best_rotation(pattern, &r));
        Ok((
            model_inputs(&self.settings, &blocks, rotation, calibration.as_ref())?,
            blocks,
            rotation,
        ))
    }

    /// Estimates the force of every window of `emg` (N × 8, recording
    /// `name`, sampled at `sample_rate_hz`) from the EMG alone, normalised
    /// on the EMG `calibration` when given ([`EmgForceModel::inputs`]).
    pub fn predict(
        &self,
        name: &str,
        emg: &DMatrix<f64>,
        sample_rate_hz: f64,
        calibration: Option<&DMatrix<f64>>,
    ) -> Result<ForcePrediction> {
        let (x, blocks, rotation) = self.inputs(name, emg, sample_rate_hz, calibration)?;
        self.predict_inputs(&x, &blocks.window_starts, rotation, sample_rate_hz)
    }

    /// The force estimates of inputs `x` made by [`EmgForceModel::inputs`]
    /// for windows starting at `window_starts`.
    pub fn predict_inputs(
        &self,
        x: &DMatrix<f64>,
        window_starts: &[usize],
        rotation: usize,
        sample_rate_hz: f64,
    ) -> Result<ForcePrediction> {
        check_count("window starts", "windows", x.nrows(), window_starts.len())?;
        let force = self.network.predict_batch(x)?.as_slice().to_vec();
        Ok(ForcePrediction {
            times_s: window_starts
                .iter()
                .map(|&s| self.force_time_s(s, sample_rate_hz))
                .collect(),
            window_starts: window_starts.to_vec(),
            force,
            rotation,
        })
    }

    /// Time of the force the window starting at row s estimates: the
    /// centre of its force window, t = (s + L + (w − 1)/2)/fs (s).
    pub fn force_time_s(&self, window_start: usize, sample_rate_hz: f64) -> f64 {
        let f = &self.settings.features;
        (window_start as f64 + f.lag as f64 + (f.emg.window as f64 - 1.0) / 2.0) / sample_rate_hz
    }

    /// The model as JSON, `{"format": "dexhand-emg-force", "version": 1, "model": …}`.
    pub fn to_json(&self) -> Result<String> {
        to_tagged_json(
            EMG_FORCE_FORMAT,
            EMG_FORCE_FORMAT_VERSION,
            self,
            "EMG → force model",
        )
    }

    /// Parses [`EmgForceModel::to_json`]; another format or version, or
    /// parts that do not fit, are errors naming `source_name`.
    pub fn from_json(text: &str, source_name: &str) -> Result<Self> {
        let model: Self = from_tagged_json(
            text,
            source_name,
            EMG_FORCE_FORMAT,
            EMG_FORCE_FORMAT_VERSION,
        )?;
        model.validate().map_err(|e| NnError::Parse {
            source_name: source_name.to_string(),
            message: e.to_string(),
        })?;
        Ok(model)
    }

    /// Writes [`EmgForceModel::to_json`] to `path`.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        write_text(path.as_ref(), &self.to_json()?)
    }

    /// Reads a model written by [`EmgForceModel::save`].
    pub fn load(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        Self::from_json(&read_text(path)?, &path.display().to_string())
    }
}
