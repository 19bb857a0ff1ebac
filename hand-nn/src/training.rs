//! The trainer: data checks, train/validation split, min–max scaling fitted
//! on the training split, Nguyen–Widrow initialisation and a quasi-Newton
//! optimiser with early stopping, as MATLAB's `train` with `trainbfg`.

use hand_check::InputError;
use nalgebra::DMatrix;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::activation::Activation;
use crate::bfgs::bfgs;
use crate::error::{check_count, check_finite, NnError, Result};
use crate::initialisation::nguyen_widrow;
use crate::lbfgs::lbfgs;
use crate::mlp::{Architecture, LayerSpec, Mlp};
use crate::mse_objective::MseObjective;
use crate::optimiser::{OptimOptions, OptimResult, StopReason};
use crate::scaling::MinMaxScaler;
use crate::trained_mlp::{ModelMetadata, TrainedMlp};

/// Which quasi-Newton method trains the network.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Optimiser {
    /// Dense BFGS ([`crate::bfgs()`]), O(P²) memory: the study's method, fine up
    /// to a few thousand parameters.
    Bfgs,
    /// L-BFGS with `memory` pairs ([`crate::lbfgs()`]), O(m·P) memory.
    Lbfgs {
        /// Number of stored (s, y) pairs.
        memory: usize,
    },
}

/// How the held-out validation samples (for early stopping) are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ValidationSplit {
    /// No validation split: no early stopping, all samples train.
    None,
    /// round(fraction · N) samples drawn at random (seeded; MATLAB's
    /// `dividerand`), 0 < fraction < 1.
    Random {
        /// Fraction of the samples held out.
        fraction: f64,
    },
    /// The last round(fraction · N) samples (MATLAB's `divideblock`), for
    /// time series where neighbouring samples are correlated.
    Tail {
        /// Fraction of the samples held out.
        fraction: f64,
    },
}

/// Everything [`train`] needs besides the data: start from `Default` (or
/// [`TrainerConfig::emg_force`]) and set the fields.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct TrainerConfig {
    /// Hidden layers. Default: one layer of 10 sigmoid neurons (the study).
    pub hidden: Vec<LayerSpec>,
    /// Transfer function of the output layer. Default linear.
    pub output_activation: Activation,
    /// Optimiser. Default [`Optimiser::Bfgs`].
    pub optimiser: Optimiser,
    /// Stopping criteria and line search. Default: 500 epochs, goal 0,
    /// min_grad 1e-6, max_fail 6, `srchbac` line search.
    pub options: OptimOptions,
    /// Validation split. Default 15 % at random (MATLAB's default share).
    pub split: ValidationSplit,
    /// Seed of the initial weights and of the random split. Default 0.
    pub seed: u64,
}

impl Default for TrainerConfig {
    fn default() -> Self {
        Self {
            hidden: vec![LayerSpec::new(10, Activation::Sigmoid)],
            output_activation: Activation::Linear,
            optimiser: Optimiser::Bfgs,
            options: OptimOptions::default(),
            split: ValidationSplit::Random { fraction: 0.15 },
            seed: 0,
        }
    }
}

impl TrainerConfig {
    /// The EMG → force network of the study: [`TrainerConfig::default`]
    /// (10 sigmoid hidden neurons, linear output, BFGS with the `srchbac`
    /// line search, early stopping on 15 % of the training windows drawn at
    /// random) with three settings that differ from MATLAB's defaults:
    ///
    /// * max_fail = 20 instead of 6: with a few hundred windows per session
    ///   the first BFGS epochs make the validation cost volatile and 6
    ///   failures stop training long before the fit is good (see [`train`]);
    /// * at most 200 epochs instead of 500 (scikit-learn's `max_iter`);
    /// * line search β = 0.9 instead of `srchbac`'s 0.1 (the curvature
    ///   constant of the scipy L-BFGS-B line search that scikit-learn uses):
    ///   with 0.1 the slope after a unit BFGS step is nearly always "still
    ///   steep", the step is doubled and later epochs backtrack, 2.4
    ///   evaluations per epoch on the cross-session problems; with 0.9 about
    ///   1.03, and the test errors are the same within their spread
    ///   (BENCHMARKS.md, comparison with scikit-learn). The line search
    ///   algorithm itself is unchanged.
    pub fn emg_force() -> Self {
        let mut trainer = Self::default();
        trainer.options.stop.max_fail = 20;
        trainer.options.stop.max_epochs = 200;
        trainer.options.line_search.beta = 0.9;
        trainer
    }
}

/// What happened during [`train`]. Costs are the MSE (mean over samples and
/// outputs, no ½) of the min–max *scaled* targets; index k of each vector is
/// epoch k (0 = initial weights). No wall-clock times are recorded, so the
/// record is reproducible.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainingRecord {
    /// Epochs run.
    pub epochs: usize,
    /// Why training stopped.
    pub stop_reason: StopReason,
    /// Epoch whose weights were kept (lowest validation cost, or the last).
    pub best_epoch: usize,
    /// Training cost per epoch.
    pub train_cost: Vec<f64>,
    /// Validation cost per epoch (empty without a validation split).
    pub validation_cost: Vec<f64>,
    /// ‖∇C‖₂ per epoch.
    pub grad_norm: Vec<f64>,
    /// Total cost/gradient evaluations.
    pub evaluations: usize,
    /// Cost/gradient evaluations per epoch (index 0: the starting point).
    pub epoch_evaluations: Vec<usize>,
    /// Row indices of the training samples.
    pub train_indices: Vec<usize>,
    /// Row indices of the validation samples.
    pub validation_indices: Vec<usize>,
}

fn split_indices(n: usize, split: ValidationSplit, seed: u64) -> Result<(Vec<usize>, Vec<usize>)> {
    let mut all: Vec<usize> = (0..n).collect();
    let fraction = match split {
        ValidationSplit::None => return Ok((all, Vec::new())),
        ValidationSplit::Random { fraction } | ValidationSplit::Tail { fraction } => fraction,
    };
    if !(fraction > 0.0 && fraction < 1.0) {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: "validation fraction".into(),
            reason: format!("{fraction} is not in (0, 1)"),
        }));
    }
    let n_val = (fraction * n as f64).round() as usize;
    if n_val == 0 || n_val >= n {
        return Err(NnError::InsufficientData {
            what: "validation split".into(),
            reason: format!("{n} samples give {n_val} validation samples"),
        });
    }
    if let ValidationSplit::Random { .. } = split {
        all.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
    }
    let val = all.split_off(n - n_val);
    let mut train = all;
    train.sort_unstable();
    let mut val = val;
    val.sort_unstable();
    Ok((train, val))
}

/// Trains an MLP on `inputs` (N × n_in) → `targets` (N × m), both raw.
///
/// 1. checks the data (non-empty, same number of rows, finite) and the
///    configuration (no zero-sized layer);
/// 2. splits the rows into training and validation per `config.split`;
/// 3. fits the input and target min–max scalers on the training rows only
///    and scales everything onto [0, 1];
/// 4. draws the initial weights by [`nguyen_widrow`] with `config.seed`;
/// 5. minimises the training MSE C(w) with the chosen optimiser, evaluating
///    the validation MSE after every epoch for early stopping; the weights
///    of lowest validation MSE are kept.
///
/// Deterministic: the same data, configuration and seed give the same
/// weights bit for bit.
///
/// Early stopping on a small validation split is volatile (as with MATLAB's
/// defaults): the first epochs of BFGS move the weights a lot, and 6 epochs
/// without a new validation minimum can come before the fit is good. With
/// little or noise-free data prefer [`ValidationSplit::None`] or a larger
/// `max_fail`.
///
/// ```
/// use hand_nn::{train, TrainerConfig};
/// use nalgebra::DMatrix;
/// let x = DMatrix::from_fn(60, 1, |i, _| i as f64 / 59.0);
/// let t = x.map(|v| (3.0 * v).sin());
/// let (model, record) = train(&TrainerConfig::default(), &x, &t).unwrap();
/// assert!(record.train_cost[record.best_epoch] < 1e-2);
/// let y = model.predict(&[0.5]).unwrap();
/// assert!((y[0] - 1.5f64.sin()).abs() < 0.1);
/// ```
pub fn train(
    config: &TrainerConfig,
    inputs: &DMatrix<f64>,
    targets: &DMatrix<f64>,
) -> Result<(TrainedMlp, TrainingRecord)> {
    if inputs.nrows() == 0 || inputs.ncols() == 0 {
        return Err(NnError::InsufficientData {
            what: "training inputs".into(),
            reason: format!("{} × {} matrix", inputs.nrows(), inputs.ncols()),
        });
    }
    if targets.ncols() == 0 {
        return Err(NnError::InsufficientData {
            what: "training targets".into(),
            reason: "no target columns".into(),
        });
    }
    check_count("training targets", "rows", inputs.nrows(), targets.nrows())?;
    check_finite("training inputs", inputs.as_slice())?;
    check_finite("training targets", targets.as_slice())?;
    let architecture = Architecture::new(
        inputs.ncols(),
        &config.hidden,
        LayerSpec::new(targets.ncols(), config.output_activation),
    )?;
    config.options.validate()?;

    let (train_idx, val_idx) = split_indices(inputs.nrows(), config.split, config.seed)?;
    let x_train = inputs.select_rows(&train_idx);
    let t_train = targets.select_rows(&train_idx);
    let input_scaler = MinMaxScaler::fit(&x_train)?;
    let target_scaler = MinMaxScaler::fit(&t_train)?;
    let mut train_obj = MseObjective::new(
        architecture.clone(),
        &input_scaler.transform(&x_train)?,
        &target_scaler.transform(&t_train)?,
    )?;
    let mut val_obj = if val_idx.is_empty() {
        None
    } else {
        Some(MseObjective::new(
            architecture.clone(),
            &input_scaler.transform(&inputs.select_rows(&val_idx))?,
            &target_scaler.transform(&targets.select_rows(&val_idx))?,
        )?)
    };

    let w0 = nguyen_widrow(&architecture, (0.0, 1.0), config.seed)?;
    let mut val_fn = val_obj
        .as_mut()
        .map(|obj| move |w: &nalgebra::DVector<f64>| obj.cost(w));
    let validation = val_fn
        .as_mut()
        .map(|f| f as &mut dyn FnMut(&nalgebra::DVector<f64>) -> Result<f64>);
    let result: OptimResult = match config.optimiser {
        Optimiser::Bfgs => bfgs(&mut train_obj, &w0, &config.options, validation)?,
        Optimiser::Lbfgs { memory } => {
            lbfgs(&mut train_obj, &w0, memory, &config.options, validation)?
        }
    };

    let best = result.best_epoch;
    let record = TrainingRecord {
        epochs: result.epochs,
        stop_reason: result.stop_reason,
        best_epoch: best,
        train_cost: result.history.iter().map(|h| h.cost).collect(),
        validation_cost: result
            .history
            .iter()
            .filter_map(|h| h.validation_cost)
            .collect(),
        grad_norm: result.history.iter().map(|h| h.grad_norm).collect(),
        evaluations: result.evaluations,
        epoch_evaluations: result.history.iter().map(|h| h.evaluations).collect(),
        train_indices: train_idx,
        validation_indices: val_idx,
    };
    let metadata = ModelMetadata {
        crate_version: env!("CARGO_PKG_VERSION").to_string(),
        optimiser: match config.optimiser {
            Optimiser::Bfgs => "bfgs".to_string(),
            Optimiser::Lbfgs { memory } => format!("lbfgs({memory})"),
        },
        seed: config.seed,
        train_samples: record.train_indices.len(),
        validation_samples: record.validation_indices.len(),
        epochs: result.epochs,
        best_epoch: best,
        stop_reason: result.stop_reason,
        train_cost: result.cost,
        validation_cost: record.validation_cost.get(best).copied(),
    };
    let mlp = Mlp::new(architecture, result.x)?;
    let model = TrainedMlp::new(mlp, input_scaler, target_scaler, metadata)?;
    Ok((model, record))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_are_disjoint_complete_and_seeded() {
        let (t, v) = split_indices(20, ValidationSplit::Random { fraction: 0.25 }, 3).unwrap();
        assert_eq!(v.len(), 5);
        let mut all: Vec<usize> = t.iter().chain(&v).copied().collect();
        all.sort_unstable();
        assert_eq!(all, (0..20).collect::<Vec<_>>());
        assert_eq!(
            (t.clone(), v.clone()),
            split_indices(20, ValidationSplit::Random { fraction: 0.25 }, 3).unwrap()
        );
        let (_, tail) = split_indices(20, ValidationSplit::Tail { fraction: 0.25 }, 3).unwrap();
        assert_eq!(tail, vec![15, 16, 17, 18, 19]);
        assert!(split_indices(3, ValidationSplit::Random { fraction: 0.1 }, 0).is_err());
        assert!(split_indices(3, ValidationSplit::Random { fraction: 1.0 }, 0).is_err());
    }
}
