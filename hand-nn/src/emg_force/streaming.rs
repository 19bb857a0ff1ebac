//! A saved [`EmgForceModel`] applied to raw EMG as it arrives, one sample
//! at a time.
//!
//! Per 8-channel sample x the stream runs the model's EMG chain causally
//! ([`EmgStream`]: notch → band-pass per channel, a ring buffer of the last
//! w filtered values); every hop samples once w are in, window j (rows
//! [s_j, s_j + w), s_j = j·hop) gives its [MAV, RMS, WL, ZC] block b_j, and
//!
//! y_j = MLP(N(select(rot_k(b_j)))),
//!
//! rot_k the armband rotation, select the model's features, N the rest/MVC
//! (or min–max) normalisation, each applied to one row by the same
//! function the batch path applies to every row ([`rotate_channels_into`],
//! [`FeatureSet::select_into`](super::FeatureSet::select_into),
//! [`ColumnAffine::apply_in_place`]), and the batch filters are the same
//! recursions run from zero state ([`crate::emg::Biquad::filter_into`]).
//! The batch [`EmgForceModel::predict`] is causal once its normalisation
//! is fixed, and its network runs row by row the arithmetic of
//! [`crate::TrainedMlp::predict_into`], so the two agree window for window
//! bit for bit (`hand-nn/tests/suite/emg_force_streaming.rs`).
//!
//! The normalisation N (and the rotation k, with alignment) is fitted once,
//! by [`fit_normalisation`] — never on the force — from
//! [`StreamCalibration`]:
//!
//! - `Recording(emg)`: a separate calibration recording of the person (rest
//!   and maximal grips), before the stream starts; every window is
//!   estimated. Equals `predict(.., Some(emg))`.
//! - `FirstSeconds(T)`: the first ⌊T·fs⌋ rows of the stream itself; their
//!   windows (those ending before row ⌊T·fs⌋) are buffered, the
//!   normalisation is fitted when the last of those rows arrives (the only
//!   allocation after construction), and windows from then on are
//!   estimated; the calibration windows get none. Equals
//!   `predict(.., Some(first ⌊T·fs⌋ rows))` on the windows estimated.
//!
//! After construction (and, with `FirstSeconds`, after the calibration)
//! [`EmgForceStream::push`] allocates nothing.

use hand_check::InputError;
use nalgebra::DMatrix;

use super::inputs::{feature_blocks, fit_normalisation, FeatureBlocks};
use super::model::EmgForceModel;
use super::normalisation::ColumnAffine;
use crate::emg::alignment::{activation_pattern, best_rotation, rotate_channels_into};
use crate::emg::{EmgStream, Features, EMG_CHANNELS};
use crate::error::{check_count, NnError, Result};
use crate::trained_mlp::PredictionWorkspace;

/// Where the stream's input normalisation comes from (module docs).
#[derive(Debug, Clone, PartialEq)]
pub enum StreamCalibration {
    /// The EMG (N × 8) of a separate calibration recording of the person.
    Recording(DMatrix<f64>),
    /// The first T seconds of the stream itself.
    FirstSeconds(f64),
}

/// One force estimate of the stream.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StreamEstimate {
    /// Window index j (counting every window of the stream, calibration
    /// windows included).
    pub window: usize,
    /// First row s_j = j·hop of the window.
    pub window_start: usize,
    /// Time of the force it estimates (s), as [`EmgForceModel::force_time_s`].
    pub time_s: f64,
    /// Normalised force y (not clamped).
    pub force: f64,
}

/// The delays of the stream (module docs of [`EmgForceStream::latency`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StreamLatency {
    /// Frequency at which the filters' group delay is taken (Hz): the
    /// geometric centre √(f_lo f_hi) of the band-pass.
    pub at_hz: f64,
    /// Group delay of notch + band-pass at `at_hz` (ms).
    pub filters_ms: f64,
    /// Delay of the window's centre behind its last sample, (w − 1)/2 (ms).
    pub window_ms: f64,
    /// filters_ms + window_ms: how far the features lag the EMG.
    pub total_ms: f64,
    /// Time between estimates, hop/fs (ms).
    pub hop_ms: f64,
    /// How far an estimate, when it is ready, lags the force it estimates:
    /// ((w − 1)/2 − L)/fs (ms), L the model's EMG → force delay.
    pub behind_force_ms: f64,
}

#[derive(Debug, Clone, PartialEq)]
enum Stage {
    /// Buffering the blocks of the calibration windows.
    Calibrating {
        blocks: DMatrix<f64>,
        windows: usize,
    },
    /// Normalisation fitted.
    Ready { rotation: usize, map: ColumnAffine },
}

/// A saved EMG → force model run sample by sample (module docs).
#[derive(Debug, Clone)]
pub struct EmgForceStream {
    model: EmgForceModel,
    sample_rate_hz: f64,
    stream: EmgStream,
    stage: Stage,
    calibration_rows: usize,
    rotated: Vec<f64>,
    inputs: Vec<f64>,
    workspace: PredictionWorkspace,
    output: [f64; 1],
    samples: usize,
    windows: usize,
    last: Option<StreamEstimate>,
}

/// Windows of w rows every hop that end before row `rows`.
fn windows_within(rows: usize, window: usize, hop: usize) -> usize {
    if rows >= window {
        (rows - window) / hop + 1
    } else {
        0
    }
}

impl EmgForceStream {
    /// The stream of `model` on EMG sampled at `sample_rate_hz` (the
    /// model's rate), normalised as `calibration` says. Errors name the
    /// item: the sample rate, a calibration recording of the wrong width
    /// or too short for a window, a calibration time that is not positive
    /// or shorter than one window.
    pub fn new(
        model: &EmgForceModel,
        sample_rate_hz: f64,
        calibration: &StreamCalibration,
    ) -> Result<Self> {
        model.validate()?;
        let settings = model.settings();
        let emg = &settings.features.emg;
        if (sample_rate_hz - emg.sample_rate_hz).abs() > 1e-9 {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "EMG stream sample rate".into(),
                reason: format!(
                    "{sample_rate_hz} Hz, the model's EMG chain is set for {} Hz",
                    emg.sample_rate_hz
                ),
            }));
        }
        let (stage, calibration_rows) = match calibration {
            StreamCalibration::Recording(cal) => {
                let blocks = feature_blocks(settings, "calibration", cal, sample_rate_hz)?;
                (Self::fit(model, &blocks)?, 0)
            }
            StreamCalibration::FirstSeconds(t) => {
                if !(t.is_finite() && *t > 0.0) {
                    return Err(NnError::Input(InputError::InvalidParameter {
                        what: "stream calibration length".into(),
                        reason: format!("{t} s is not a positive time"),
                    }));
                }
                let rows = (t * sample_rate_hz) as usize;
                let windows = windows_within(rows, emg.window, emg.hop);
                if windows < 2 {
                    return Err(NnError::InsufficientData {
                        what: "stream calibration".into(),
                        reason: format!(
                            "the first {t} s hold {rows} rows, {windows} windows of {} rows; at least 2 are needed",
                            emg.window
                        ),
                    });
                }
                (
                    Stage::Calibrating {
                        blocks: DMatrix::zeros(windows, Features::COUNT * EMG_CHANNELS),
                        windows: 0,
                    },
                    rows,
                )
            }
        };
        let network = model.network();
        Ok(Self {
            sample_rate_hz,
            stream: EmgStream::new(emg, EMG_CHANNELS)?,
            stage,
            calibration_rows,
            rotated: vec![0.0; Features::COUNT * EMG_CHANNELS],
            inputs: vec![0.0; settings.feature_set.inputs()],
            workspace: network.workspace(),
            output: [0.0],
            samples: 0,
            windows: 0,
            last: None,
            model: model.clone(),
        })
    }

    /// The rotation (against the model's reference, with alignment) and
    /// the normalisation fitted on calibration `blocks`, as the batch path
    /// fits them.
    fn fit(model: &EmgForceModel, blocks: &FeatureBlocks) -> Result<Stage> {
        let rotation = model
            .reference()
            .map_or(0, |r| best_rotation(&blocks.pattern, r));
        Ok(Stage::Ready {
            rotation,
            map: fit_normalisation(model.settings(), blocks, rotation)?,
        })
    }

    /// Feeds one raw 8-channel EMG sample; returns the new estimate when a
    /// window ended here and the normalisation is fitted. Errors name the
    /// sample (`EMG sample` for a wrong length or a NaN); a rejected
    /// sample leaves the stream unchanged.
    pub fn push(&mut self, sample: &[f64]) -> Result<Option<StreamEstimate>> {
        check_count("EMG sample", "channels", EMG_CHANNELS, sample.len())?;
        let ready = self.stream.push(sample)?;
        let row = self.samples;
        self.samples += 1;
        let mut estimate = None;
        if ready {
            let window = self.windows;
            self.windows += 1;
            match &mut self.stage {
                Stage::Calibrating { blocks, windows } => {
                    blocks
                        .row_mut(*windows)
                        .iter_mut()
                        .zip(self.stream.features())
                        .for_each(|(b, v)| *b = *v);
                    *windows += 1;
                }
                Stage::Ready { rotation, map } => {
                    rotate_channels_into(self.stream.features(), *rotation, &mut self.rotated)?;
                    let settings = self.model.settings();
                    settings
                        .feature_set
                        .select_into(&self.rotated, &mut self.inputs)?;
                    map.apply_in_place(&mut self.inputs)?;
                    self.model.network().predict_into(
                        &self.inputs,
                        &mut self.workspace,
                        &mut self.output,
                    )?;
                    let start = row + 1 - settings.features.emg.window;
                    estimate = Some(StreamEstimate {
                        window,
                        window_start: start,
                        time_s: self.model.force_time_s(start, self.sample_rate_hz),
                        force: self.output[0],
                    });
                    self.last = estimate;
                }
            }
        }
        if self.samples == self.calibration_rows {
            self.finish_calibration()?;
        }
        Ok(estimate)
    }

    /// Fits the normalisation on the buffered calibration windows.
    fn finish_calibration(&mut self) -> Result<()> {
        if let Stage::Calibrating { blocks, windows } = &self.stage {
            let emg = &self.model.settings().features.emg;
            let blocks = blocks.rows(0, *windows).into_owned();
            let calibration = FeatureBlocks {
                pattern: activation_pattern(&blocks)?,
                window_starts: (0..*windows).map(|j| j * emg.hop).collect(),
                blocks,
            };
            self.stage = Self::fit(&self.model, &calibration)?;
        }
        Ok(())
    }

    /// Clears the filters, windows and estimates; a calibration on the
    /// stream's first seconds starts again, a calibration recording's
    /// normalisation is kept.
    pub fn reset(&mut self) {
        self.stream.reset();
        self.samples = 0;
        self.windows = 0;
        self.last = None;
        if self.calibration_rows > 0 {
            let emg = &self.model.settings().features.emg;
            let rows = windows_within(self.calibration_rows, emg.window, emg.hop);
            self.stage = Stage::Calibrating {
                blocks: DMatrix::zeros(rows, Features::COUNT * EMG_CHANNELS),
                windows: 0,
            };
        }
    }

    /// The network inputs of the last estimate (rotated, selected and
    /// normalised features).
    pub fn inputs(&self) -> &[f64] {
        &self.inputs
    }

    /// Whether the normalisation is fitted (estimates are being made).
    pub fn is_calibrated(&self) -> bool {
        matches!(self.stage, Stage::Ready { .. })
    }

    /// The channel rotation in use (`None` while calibrating).
    pub fn rotation(&self) -> Option<usize> {
        match self.stage {
            Stage::Ready { rotation, .. } => Some(rotation),
            Stage::Calibrating { .. } => None,
        }
    }

    /// The last estimate (`None` before the first).
    pub fn last(&self) -> Option<StreamEstimate> {
        self.last
    }

    /// Rows pushed so far.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Rows of the stream used for the calibration (0 for a separate
    /// calibration recording).
    pub fn calibration_rows(&self) -> usize {
        self.calibration_rows
    }

    /// The model.
    pub fn model(&self) -> &EmgForceModel {
        &self.model
    }

    /// The stream's delays: the group delay τ of notch + band-pass at the
    /// band's geometric centre (the delay of the EMG amplitude, whose
    /// carrier lies in the band), the window's centre (w − 1)/2 behind its
    /// last row, the hop between estimates, and (w − 1)/2 − L, how far an
    /// estimate lags the force it estimates when it is ready.
    pub fn latency(&self) -> StreamLatency {
        let f = &self.model.settings().features;
        let emg = &f.emg;
        let fs = emg.sample_rate_hz;
        let at_hz = emg.band_hz.map_or(0.25 * fs, |(lo, hi)| (lo * hi).sqrt());
        let mut samples = 0.0;
        if let Some((lo, hi)) = emg.band_hz {
            if let Ok(b) = crate::emg::BandPass::new(fs, lo, hi) {
                samples += b.group_delay(at_hz, fs);
            }
        }
        if let Some(f0) = emg.notch_hz {
            if let Ok(n) = crate::emg::Biquad::notch(fs, f0, emg.notch_q) {
                samples += n.group_delay(at_hz, fs);
            }
        }
        let ms = |rows: f64| 1e3 * rows / fs;
        let half = 0.5 * (emg.window as f64 - 1.0);
        StreamLatency {
            at_hz,
            filters_ms: ms(samples),
            window_ms: ms(half),
            total_ms: ms(samples + half),
            hop_ms: ms(emg.hop as f64),
            behind_force_ms: ms(half - f.lag as f64),
        }
    }
}
