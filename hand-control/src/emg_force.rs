//! The EMG → fingertip-force estimator of paper 000 for a control loop: a
//! trained network ([`hand_nn::TrainedMlp`]) applied to a stream of raw EMG
//! samples through the feature pipeline it was trained with
//! ([`hand_nn::emg::EmgStream`]), with a calibration to newtons.

use std::path::Path;

use hand_nn::emg::{EmgConfig, EmgStream, Features, EMG_CHANNELS};
use hand_nn::emg_force::EmgForceStream;
use hand_nn::{MinMaxScaler, PredictionWorkspace, TrainedMlp};

use crate::error::{check_positive, check_slice, invalid, Result};

/// Normalised network output y → force in newtons:
///
/// F = F_max · clamp(y, 0, 1).
///
/// The networks of paper 000's EMG protocols (`hand_experiments::emg_protocols`,
/// `dexhand emg-force train`)
/// learn the force normalised per recording, F* = (F − min F)/(max F − min F),
/// so y = 1 stands for the recording's strongest grip. The grip-force data
/// set (`shared/data/emg_grip_force`) gives its force in raw ATI Mini45
/// counts with no calibration to newtons, so there is no recording
/// calibration to use; [`ForceCalibration::paper`] takes the 0–10 N range of
/// paper 000's thumb force sensor: the strongest grip of the training
/// session is 10 N. The clamp keeps an extrapolating network from pulling
/// (y < 0) or from asking more than the sensor range (y > 1).
///
/// ```
/// use hand_control::ForceCalibration;
/// let c = ForceCalibration::paper();
/// assert_eq!(c.newtons(0.25), 2.5);
/// assert_eq!(c.newtons(-0.1), 0.0);
/// assert_eq!(c.newtons(1.3), 10.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceCalibration {
    /// F_max (N): the force of y = 1.
    pub max_force_n: f64,
}

impl ForceCalibration {
    /// The 0–10 N range of paper 000's thumb force sensor.
    pub const PAPER_SENSOR_RANGE_N: f64 = 10.0;

    /// F_max = [`Self::PAPER_SENSOR_RANGE_N`].
    pub fn paper() -> Self {
        Self {
            max_force_n: Self::PAPER_SENSOR_RANGE_N,
        }
    }

    /// F_max = `max_force_n` (finite, > 0; the error names it).
    pub fn new(max_force_n: f64) -> Result<Self> {
        check_positive("EMG force calibration F_max", max_force_n)?;
        Ok(Self { max_force_n })
    }

    /// F = F_max · clamp(y, 0, 1) (N).
    #[inline]
    pub fn newtons(&self, y: f64) -> f64 {
        self.max_force_n * y.clamp(0.0, 1.0)
    }
}

/// A trained EMG → force network run sample by sample.
///
/// Per raw EMG sample x (one value per channel, at the rate of the
/// [`EmgConfig`]) the stream of `hand-nn` filters each channel
/// (notch → band-pass) and, every `hop` samples once `window` samples are
/// in, forms the feature vector [MAV, RMS, WL, ZC] per channel of the last
/// `window` filtered values (min–max scaled by the optional per-session
/// feature scaler); the network then predicts
///
/// y = S_t⁻¹(MLP(S_x(features))),  F = F_max · clamp(y, 0, 1),
///
/// held (zero-order) until the next window; before the first window y = 0.
/// It is exactly the pipeline of `hand_nn::emg::process_batch` +
/// `TrainedMlp::predict_batch` the network was trained and scored with,
/// evaluated causally: the estimate after sample t uses samples ≤ t only.
/// [`EmgForceEstimator::push`] allocates nothing.
///
/// The model file stores the network and its own scalers but not the EMG
/// chain's settings: the caller passes the [`EmgConfig`] the network was
/// trained with (e.g. `SyntheticRecording::emg_config` for synthetic
/// sessions, `FeatureConfig::default().emg` for the Myo recordings), and,
/// for networks trained on per-session scaled features (protocol (a) of
/// `hand_experiments::emg_protocols`), the session's feature scaler. The only check
/// possible is the size: 4 features × channels network inputs, 1 output.
///
/// ```
/// use hand_control::{EmgForceEstimator, ForceCalibration};
/// use hand_nn::emg::EmgConfig;
/// use hand_nn::{Architecture, MinMaxScaler, Mlp, ModelMetadata, StopReason, TrainedMlp};
/// use nalgebra::{DMatrix, DVector};
///
/// // A 4-input linear "network" y = mav (weights by hand), 1 channel.
/// let arch = Architecture::new(4, &[], hand_nn::LayerSpec::new(1, hand_nn::Activation::Linear)).unwrap();
/// let mlp = Mlp::new(arch, DVector::from_vec(vec![1.0, 0.0, 0.0, 0.0, 0.0])).unwrap();
/// let unit = |n| MinMaxScaler::fit(&DMatrix::from_fn(2, n, |i, _| i as f64)).unwrap();
/// let meta = ModelMetadata {
///     crate_version: "0".into(), optimiser: "bfgs".into(), seed: 0, train_samples: 2,
///     validation_samples: 0, epochs: 0, best_epoch: 0, stop_reason: StopReason::MaxEpochs,
///     train_cost: 0.0, validation_cost: None,
/// };
/// let network = TrainedMlp::new(mlp, unit(4), unit(1), meta).unwrap();
/// let mut config = EmgConfig::surface_1khz();
/// config.band_hz = None;
/// config.notch_hz = None;
/// config.window = 10;
/// config.hop = 5;
/// let mut estimator =
///     EmgForceEstimator::new(network, &config, 1, None, ForceCalibration::paper()).unwrap();
/// for t in 0..10 {
///     let ready = estimator.push(&[if t % 2 == 0 { 0.3 } else { -0.3 }]).unwrap();
///     assert_eq!(ready, t == 9); // the first window ends at sample 9
/// }
/// assert!((estimator.normalised() - 0.3).abs() < 1e-12); // MAV of ±0.3
/// assert!((estimator.force() - 3.0).abs() < 1e-12); // 10 N · 0.3
/// ```
///
/// [`EmgForceEstimator::from_model`] runs a saved `hand_nn::EmgForceModel`
/// instead (its own EMG chain, features, delay and rest/MVC normalisation,
/// [`hand_nn::emg_force::EmgForceStream`]).
#[derive(Debug, Clone)]
pub struct EmgForceEstimator {
    source: Source,
    calibration: ForceCalibration,
    normalised: f64,
    estimates: usize,
}

/// What turns the EMG samples into the normalised force y.
#[derive(Debug, Clone)]
enum Source {
    /// A bare network on the [MAV, RMS, WL, ZC] features of an [`EmgStream`].
    Network(Box<BareNetwork>),
    /// A saved model with its whole input pipeline.
    Model(Box<EmgForceStream>),
}

/// A bare network, its feature stream and prediction buffers.
#[derive(Debug, Clone)]
struct BareNetwork {
    network: TrainedMlp,
    stream: EmgStream,
    workspace: PredictionWorkspace,
    output: [f64; 1],
}

/// A `hand-nn` error about `what` as a [`crate::ControlError`].
fn nn_error(what: &str, e: hand_nn::NnError) -> crate::ControlError {
    invalid(what, e.to_string()).into()
}

impl EmgForceEstimator {
    /// The estimator of `network` on `channels` EMG channels processed with
    /// `emg`, features scaled by `feature_scaler` (4 · channels columns)
    /// when given. Errors name the item: `EMG force network inputs` /
    /// `outputs` for a network of the wrong size, `EMG feature pipeline`
    /// for bad settings, `EMG feature scaler` for a scaler of the wrong
    /// size.
    pub fn new(
        network: TrainedMlp,
        emg: &EmgConfig,
        channels: usize,
        feature_scaler: Option<MinMaxScaler>,
        calibration: ForceCalibration,
    ) -> Result<Self> {
        check_positive("EMG force calibration F_max", calibration.max_force_n)?;
        let mut stream =
            EmgStream::new(emg, channels).map_err(|e| nn_error("EMG feature pipeline", e))?;
        if let Some(scaler) = feature_scaler {
            stream = stream
                .with_scaler(scaler)
                .map_err(|e| nn_error("EMG feature scaler", e))?;
        }
        let features = Features::COUNT * channels;
        if network.inputs() != features {
            return Err(invalid(
                "EMG force network inputs",
                format!(
                    "the network takes {} inputs; the feature pipeline gives {} features × {channels} channels = {features}",
                    network.inputs(),
                    Features::COUNT
                ),
            ).into());
        }
        if network.outputs() != 1 {
            return Err(invalid(
                "EMG force network outputs",
                format!(
                    "the network has {} outputs; the estimator needs 1 (the normalised force)",
                    network.outputs()
                ),
            )
            .into());
        }
        let workspace = network.workspace();
        Ok(Self {
            source: Source::Network(Box::new(BareNetwork {
                network,
                stream,
                workspace,
                output: [0.0],
            })),
            calibration,
            normalised: 0.0,
            estimates: 0,
        })
    }

    /// The estimator of a saved EMG → force model run by `stream` (8
    /// channels at the model's rate, normalised as the stream's
    /// calibration says); y = 0 until the first estimate.
    pub fn from_model(stream: EmgForceStream, calibration: ForceCalibration) -> Result<Self> {
        check_positive("EMG force calibration F_max", calibration.max_force_n)?;
        Ok(Self {
            source: Source::Model(Box::new(stream)),
            calibration,
            normalised: 0.0,
            estimates: 0,
        })
    }

    /// [`EmgForceEstimator::new`] with the network of a model file written
    /// by `hand_nn::save_json` (`dexhand emg-force train -o model.json`);
    /// an unreadable or malformed file is an error naming it
    /// (`EMG force model file `path``).
    pub fn from_file(
        path: impl AsRef<Path>,
        emg: &EmgConfig,
        channels: usize,
        feature_scaler: Option<MinMaxScaler>,
        calibration: ForceCalibration,
    ) -> Result<Self> {
        let path = path.as_ref();
        let network = hand_nn::load_json(path)
            .map_err(|e| nn_error(&format!("EMG force model file `{}`", path.display()), e))?;
        Self::new(network, emg, channels, feature_scaler, calibration)
    }

    /// Feeds one raw EMG sample (one finite value per channel); returns
    /// `true` when a feature window ended here and the estimate was
    /// updated. Errors name the sample entry (`EMG sample[3]` for a NaN).
    /// Allocates nothing.
    pub fn push(&mut self, sample: &[f64]) -> Result<bool> {
        check_slice("EMG sample", self.channels(), sample)?;
        let updated = match &mut self.source {
            Source::Network(bare) => {
                let BareNetwork {
                    network,
                    stream,
                    workspace,
                    output,
                } = bare.as_mut();
                let ready = stream.push(sample).map_err(|e| nn_error("EMG sample", e))?;
                if ready {
                    network
                        .predict_into(stream.features(), workspace, output)
                        .map_err(|e| nn_error("EMG force network prediction", e))?;
                }
                ready.then_some(output[0])
            }
            Source::Model(stream) => stream
                .push(sample)
                .map_err(|e| nn_error("EMG sample", e))?
                .map(|e| e.force),
        };
        if let Some(y) = updated {
            self.normalised = y;
            self.estimates += 1;
        }
        Ok(updated.is_some())
    }

    /// The last network output y (normalised force, not clamped; 0 before
    /// the first window).
    pub fn normalised(&self) -> f64 {
        self.normalised
    }

    /// The last force estimate F = F_max · clamp(y, 0, 1) (N).
    pub fn force(&self) -> f64 {
        self.calibration.newtons(self.normalised)
    }

    /// The last input vector the network saw (the features after the
    /// feature scaler, or the saved model's normalised inputs).
    pub fn features(&self) -> &[f64] {
        match &self.source {
            Source::Network(bare) => bare.stream.features(),
            Source::Model(stream) => stream.inputs(),
        }
    }

    /// How many estimates (feature windows) so far.
    pub fn estimates(&self) -> usize {
        self.estimates
    }

    /// Number of EMG channels.
    pub fn channels(&self) -> usize {
        match &self.source {
            Source::Network(bare) => bare.stream.n_channels(),
            Source::Model(_) => EMG_CHANNELS,
        }
    }

    /// The calibration to newtons.
    pub fn calibration(&self) -> ForceCalibration {
        self.calibration
    }

    /// The network.
    pub fn network(&self) -> &TrainedMlp {
        match &self.source {
            Source::Network(bare) => &bare.network,
            Source::Model(stream) => stream.model().network(),
        }
    }

    /// The saved model's stream (`None` for a bare network).
    pub fn model_stream(&self) -> Option<&EmgForceStream> {
        match &self.source {
            Source::Network(_) => None,
            Source::Model(stream) => Some(stream),
        }
    }

    /// Clears the filters and windows; the estimate returns to 0.
    pub fn reset(&mut self) {
        match &mut self.source {
            Source::Network(bare) => bare.stream.reset(),
            Source::Model(stream) => stream.reset(),
        }
        self.normalised = 0.0;
        self.estimates = 0;
    }
}
