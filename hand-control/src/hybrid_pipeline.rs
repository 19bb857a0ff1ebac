//! The hybrid posture/force pipeline of paper 000 in one piece: data glove
//! (30 Hz) → posture reference, EMG (1 kHz) → fingertip force set-points,
//! for the [`crate::HybridPostureForce`] law.

use hand_kinematics::Model;

use crate::emg_force::EmgForceEstimator;
use crate::error::{check_len, invalid, Result};
use crate::glove::{GloveStream, SampleReport};
use crate::grasp_directions::GraspDirections;
use crate::reference::Reference;

/// Owns the glove stream (map y = K(x − a) → 5° debounce → linear
/// interpolation over a glove period, [`GloveStream`]), the EMG force
/// estimator ([`EmgForceEstimator`]) and the grasp directions
/// ([`GraspDirections`]), and fills the [`Reference`] of the hybrid law
///
/// τ = Σ_f J_fᵀ F_d,f + K_p (q_d − q) + K_d (q̇_d − q̇) (+ G)
///
/// at each control step:
///
/// q_d, q̇_d = glove stream at t,  q̈_d = 0,
/// F_d,f = s_f · F_max · clamp(y, 0, 1) · n_f,
///
/// y the last network estimate. Glove samples and EMG samples arrive at
/// their own rates through [`HybridPipeline::glove_sample`] and
/// [`HybridPipeline::emg_sample`]; [`HybridPipeline::fill_reference`] may
/// be called at any rate (1 kHz in `dexhand control hybrid`). None of the
/// three allocates. The law itself is the existing
/// [`crate::HybridPostureForce`]; this struct only feeds it.
///
/// ```
/// use hand_control::glove::{GloveMap, GloveSensorModel, GloveStream};
/// use hand_control::{EmgForceEstimator, ForceCalibration, GraspDirections, HybridPipeline, Reference};
/// # use hand_nn::{Architecture, MinMaxScaler, Mlp, ModelMetadata, StopReason, TrainedMlp};
/// # use nalgebra::{DMatrix, DVector};
/// let model = hand_kinematics::builtin::seed_hand()?;
/// let glove = GloveStream::new(GloveMap::seed_hand_glove22(&model)?, 5f64.to_radians(), 30.0)?;
/// # let arch = Architecture::new(4, &[], hand_nn::LayerSpec::new(1, hand_nn::Activation::Linear))?;
/// # let mlp = Mlp::new(arch, DVector::from_vec(vec![1.0, 0.0, 0.0, 0.0, 0.0]))?;
/// # let unit = |n| MinMaxScaler::fit(&DMatrix::from_fn(2, n, |i, _| i as f64)).unwrap();
/// # let meta = ModelMetadata { crate_version: "0".into(), optimiser: "bfgs".into(), seed: 0,
/// #     train_samples: 2, validation_samples: 0, epochs: 0, best_epoch: 0,
/// #     stop_reason: StopReason::MaxEpochs, train_cost: 0.0, validation_cost: None };
/// # let network = TrainedMlp::new(mlp, unit(4), unit(1), meta)?;
/// // `network`: a TrainedMlp on the 4 features of 1 channel, y = MAV.
/// let mut config = hand_nn::emg::EmgConfig::surface_1khz();
/// config.band_hz = None;
/// config.notch_hz = None;
/// config.window = 10;
/// config.hop = 5;
/// let estimator = EmgForceEstimator::new(network, &config, 1, None, ForceCalibration::paper())?;
/// let q_grasp = hand_control::glove::seed_hand_fist_posture();
/// let directions = GraspDirections::thumb_opposed(&model, &q_grasp)?;
/// let mut pipeline = HybridPipeline::new(&model, glove, estimator, directions)?;
/// pipeline.glove_sample(0.0, &GloveSensorModel::generic22().fist_reading())?;
/// for t in 0..10 {
///     pipeline.emg_sample(&[if t % 2 == 0 { 0.2 } else { -0.2 }])?;
/// }
/// let mut reference = Reference::new(&model);
/// pipeline.fill_reference(0.01, &mut reference)?;
/// assert!((reference.q[5] - 1.45).abs() < 1e-9); // index_j2 of the fist
/// assert!((reference.tips[0].force.norm() - 2.0).abs() < 1e-9); // thumb: 10 N · 0.2
/// assert!((reference.tips[1].force.norm() - 0.5).abs() < 1e-9); // a quarter each
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct HybridPipeline {
    glove: GloveStream,
    estimator: EmgForceEstimator,
    directions: GraspDirections,
    glove_samples: usize,
    changed_joints: usize,
    changed_samples: usize,
}

impl HybridPipeline {
    /// The pipeline for `model`: the glove map must have nq coordinates and
    /// the directions one entry per finger (errors name which).
    pub fn new(
        model: &Model,
        glove: GloveStream,
        estimator: EmgForceEstimator,
        directions: GraspDirections,
    ) -> Result<Self> {
        if glove.map().coordinate_count() != model.nq() {
            return Err(invalid(
                format!("glove map for model `{}`", model.name),
                format!(
                    "it maps onto {} coordinates; the model has {}",
                    glove.map().coordinate_count(),
                    model.nq()
                ),
            )
            .into());
        }
        check_len(
            "grasp force directions",
            model.fingers().len(),
            directions.len(),
        )?;
        Ok(Self {
            glove,
            estimator,
            directions,
            glove_samples: 0,
            changed_joints: 0,
            changed_samples: 0,
        })
    }

    /// A raw glove reading (one value per sensor) arrived at time `t` (s,
    /// after the previous one); errors name the reading entry or the time.
    pub fn glove_sample(&mut self, t: f64, reading: &[f64]) -> Result<SampleReport> {
        let first = self.glove_samples == 0;
        let report = self.glove.update(t, reading)?;
        self.glove_samples += 1;
        // The first sample primes the debounce: not a change.
        if !first && report.changed > 0 {
            self.changed_joints += report.changed;
            self.changed_samples += 1;
        }
        Ok(report)
    }

    /// A raw EMG sample (one value per channel); `true` when the force
    /// estimate was updated. Errors name the sample entry.
    pub fn emg_sample(&mut self, sample: &[f64]) -> Result<bool> {
        self.estimator.push(sample)
    }

    /// Writes q_d(t), q̇_d(t), q̈_d = 0 and the tip forces F_d,f into
    /// `reference` (sized for the model); leaves the tip positions,
    /// velocities and accelerations as they are. An error before the first
    /// glove sample.
    pub fn fill_reference(&self, t: f64, reference: &mut Reference) -> Result<()> {
        check_len(
            "reference tips",
            self.directions.len(),
            reference.tips.len(),
        )?;
        check_len(
            "reference qdd",
            self.glove.map().coordinate_count(),
            reference.qdd.len(),
        )?;
        self.glove
            .reference(t, &mut reference.q, &mut reference.qd)?;
        reference.qdd.fill(0.0);
        let force = self.estimator.force();
        for (f, tip) in reference.tips.iter_mut().enumerate() {
            tip.force = self.directions.force(f, force);
        }
        Ok(())
    }

    /// The current grip force estimate F (N).
    pub fn force(&self) -> f64 {
        self.estimator.force()
    }

    /// Raw glove samples received.
    pub fn glove_samples(&self) -> usize {
        self.glove_samples
    }

    /// Joint targets the debounce let through after the first sample
    /// (summed over joints and samples).
    pub fn changed_joints(&self) -> usize {
        self.changed_joints
    }

    /// Glove samples after the first that changed at least one target.
    pub fn changed_samples(&self) -> usize {
        self.changed_samples
    }

    /// The glove stream.
    pub fn glove(&self) -> &GloveStream {
        &self.glove
    }

    /// The EMG force estimator.
    pub fn estimator(&self) -> &EmgForceEstimator {
        &self.estimator
    }

    /// The grasp directions.
    pub fn directions(&self) -> &GraspDirections {
        &self.directions
    }
}
