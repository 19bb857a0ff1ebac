//! A trained MLP together with the min–max scalers of its inputs and
//! targets: raw inputs in, raw outputs out.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::{check_count, check_finite, Result};
use crate::mlp::{Mlp, MlpWorkspace};
use crate::optimiser::StopReason;
use crate::scaling::MinMaxScaler;

/// How a [`TrainedMlp`] came to be (stored with it by [`crate::save_json`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelMetadata {
    /// Version of `hand-nn` that trained the model.
    pub crate_version: String,
    /// Optimiser used ("bfgs" or "lbfgs(m)").
    pub optimiser: String,
    /// Seed of the initial weights and of the train/validation split.
    pub seed: u64,
    /// Training samples N_train (the scalers were fitted on these only).
    pub train_samples: usize,
    /// Validation samples N_val (0 without early stopping).
    pub validation_samples: usize,
    /// Epochs run.
    pub epochs: usize,
    /// Epoch whose weights were kept.
    pub best_epoch: usize,
    /// Why training stopped.
    pub stop_reason: StopReason,
    /// Training cost (MSE of the scaled targets) of the kept weights.
    pub train_cost: f64,
    /// Validation cost (MSE of the scaled targets) of the kept weights.
    pub validation_cost: Option<f64>,
}

/// Buffers for [`TrainedMlp::predict_into`]: the scaled input and the
/// network's layer buffers. Create once with [`TrainedMlp::workspace`].
#[derive(Debug, Clone)]
pub struct PredictionWorkspace {
    scaled: Vec<f64>,
    mlp: MlpWorkspace,
}

/// An [`Mlp`] trained on min–max scaled data, with the input scaler
/// (x* = (x − min)/(max − min) per input) and the target scaler (undone on
/// the outputs: y = min + y* (max − min)), both fitted on the training split
/// only.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainedMlp {
    mlp: Mlp,
    input_scaler: MinMaxScaler,
    target_scaler: MinMaxScaler,
    metadata: ModelMetadata,
}

impl TrainedMlp {
    /// Assembles a model; the scaler dimensions must match the network's
    /// inputs and outputs.
    pub fn new(
        mlp: Mlp,
        input_scaler: MinMaxScaler,
        target_scaler: MinMaxScaler,
        metadata: ModelMetadata,
    ) -> Result<Self> {
        let model = Self {
            mlp,
            input_scaler,
            target_scaler,
            metadata,
        };
        model.validate()?;
        Ok(model)
    }

    /// Checks the internal consistency (architecture, parameter count and
    /// finiteness, scaler sizes and finiteness); used after loading.
    pub fn validate(&self) -> Result<()> {
        let arch = self.mlp.architecture();
        arch.validate()?;
        check_count(
            "MLP parameter vector",
            "entries",
            arch.n_params(),
            self.mlp.params().len(),
        )?;
        check_finite("MLP parameter vector", self.mlp.params().as_slice())?;
        for (what, s, n) in [
            ("input scaler", &self.input_scaler, arch.inputs()),
            ("target scaler", &self.target_scaler, arch.outputs()),
        ] {
            check_count(what, "features", n, s.min.len())?;
            check_count(what, "features", n, s.max.len())?;
            check_finite(what, s.min.as_slice())?;
            check_finite(what, s.max.as_slice())?;
        }
        Ok(())
    }

    /// The network (it works on scaled data).
    pub fn mlp(&self) -> &Mlp {
        &self.mlp
    }

    /// The input scaler.
    pub fn input_scaler(&self) -> &MinMaxScaler {
        &self.input_scaler
    }

    /// The target scaler.
    pub fn target_scaler(&self) -> &MinMaxScaler {
        &self.target_scaler
    }

    /// How the model was trained.
    pub fn metadata(&self) -> &ModelMetadata {
        &self.metadata
    }

    /// Number of raw inputs.
    pub fn inputs(&self) -> usize {
        self.mlp.architecture().inputs()
    }

    /// Number of raw outputs.
    pub fn outputs(&self) -> usize {
        self.mlp.architecture().outputs()
    }

    /// Buffers for [`TrainedMlp::predict_into`].
    pub fn workspace(&self) -> PredictionWorkspace {
        PredictionWorkspace {
            scaled: vec![0.0; self.inputs()],
            mlp: self.mlp.workspace(),
        }
    }

    /// Predicts the raw outputs of one raw input sample `x` into `out`:
    /// y = S_t⁻¹(MLP(S_x(x))). Allocates nothing. Inputs outside the
    /// training range extrapolate through the scaler (the sigmoid layers
    /// saturate), so finite inputs give finite outputs; NaN/inf inputs and
    /// wrong lengths are errors.
    pub fn predict_into(
        &self,
        x: &[f64],
        ws: &mut PredictionWorkspace,
        out: &mut [f64],
    ) -> Result<()> {
        check_count("prediction input", "entries", self.inputs(), x.len())?;
        check_count("prediction output", "entries", self.outputs(), out.len())?;
        check_count(
            "prediction workspace",
            "inputs",
            self.inputs(),
            ws.scaled.len(),
        )?;
        ws.scaled.copy_from_slice(x);
        self.input_scaler.transform_in_place(&mut ws.scaled)?;
        let y = self.mlp.forward(&ws.scaled, &mut ws.mlp)?;
        out.copy_from_slice(y);
        self.target_scaler.inverse_in_place(out)
    }

    /// Convenience form of [`TrainedMlp::predict_into`] that allocates.
    pub fn predict(&self, x: &[f64]) -> Result<Vec<f64>> {
        let mut ws = self.workspace();
        let mut out = vec![0.0; self.outputs()];
        self.predict_into(x, &mut ws, &mut out)?;
        Ok(out)
    }

    /// Raw predictions for every row of `inputs` (samples × inputs), as
    /// samples × outputs.
    pub fn predict_batch(&self, inputs: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        let scaled = self.input_scaler.transform(inputs)?;
        let y = self.mlp.forward_batch(&scaled)?;
        self.target_scaler.inverse_transform(&y)
    }
}
