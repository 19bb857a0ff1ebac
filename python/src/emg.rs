//! `dexhand.EmgForceModel`: a trained EMG → grip-force network of hand-nn
//! with its whole input pipeline (load, save, predict); `dexhand.EmgNetwork`:
//! the bare network (`hand_nn::TrainedMlp`) on features as they are,
//! trained by `hand_nn::train` (train, load, save, predict).

use std::path::PathBuf;

use hand_nn::{
    train, Activation, EmgForceModel, LayerSpec, NnError, Optimiser, StopReason, TrainedMlp,
    TrainerConfig, ValidationSplit,
};
use nalgebra::DMatrix;
use numpy::{PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::arrays::{checked, matrix, vector, Access};
use crate::errors::{error, input_kind, Kind};

/// The armband's channel count: EMG arrays are (N, 8).
const EMG_CHANNELS: usize = 8;

/// A hand-nn error as a `dexhand.Error` subclass.
fn from_nn(e: NnError) -> PyErr {
    let kind = match &e {
        NnError::Io { .. } => Kind::Model,
        NnError::Input(input) => input_kind(input),
        _ => Kind::Base,
    };
    error(kind, e.to_string())
}

/// A trained EMG → force estimator (`hand_nn::EmgForceModel`): the MLP and
/// its input pipeline (feature windows, normalisation, delay, channel
/// reference), as `dexhand emg-force fit` saves it.
#[pyclass(name = "EmgForceModel", module = "dexhand", frozen)]
pub struct PyEmgForceModel {
    model: EmgForceModel,
}

#[pymethods]
impl PyEmgForceModel {
    /// Reads a model saved by `save` or by `dexhand emg-force fit -o`.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        EmgForceModel::load(&path)
            .map(|model| Self { model })
            .map_err(from_nn)
    }

    /// The model from its JSON text (`to_json`).
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        EmgForceModel::from_json(text, "JSON text")
            .map(|model| Self { model })
            .map_err(from_nn)
    }

    /// Writes the model as JSON
    /// (`{"format": "dexhand-emg-force", "version": 1, "model": …}`).
    fn save(&self, path: PathBuf) -> PyResult<()> {
        self.model.save(&path).map_err(from_nn)
    }

    /// The model's JSON text.
    fn to_json(&self) -> PyResult<String> {
        self.model.to_json().map_err(from_nn)
    }

    /// The force estimate of every feature window of `emg` (shape (N, 8),
    /// sampled at `sample_rate_hz`), normalised on the EMG `calibration`
    /// (a rest / maximal-contraction recording, (M, 8)) when given, else on
    /// the recording's own windows. A dict with window_start (first EMG row
    /// s_j of each window), time (t_j = (s_j + L + (w − 1)/2)/fs, s), force
    /// (the normalised unit of training: 0 the lowest grip, 1 the highest)
    /// and rotation (channels rotated by the alignment).
    #[pyo3(signature = (emg, sample_rate_hz=200.0, calibration=None))]
    fn predict<'py>(
        &self,
        py: Python<'py>,
        emg: &Bound<'py, PyAny>,
        sample_rate_hz: f64,
        calibration: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let to_matrix = |arg: &Bound<'py, PyAny>, what: &str| -> PyResult<DMatrix<f64>> {
            let input = checked(arg, what, &[None, Some(EMG_CHANNELS)], Access::GilHeld)?;
            let values = input.values();
            Ok(DMatrix::from_row_slice(
                values.len() / EMG_CHANNELS,
                EMG_CHANNELS,
                &values,
            ))
        };
        let emg = to_matrix(emg, "emg")?;
        let calibration = calibration
            .map(|c| to_matrix(c, "calibration"))
            .transpose()?;
        if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
            return Err(error(
                Kind::Input,
                format!("sample_rate_hz must be finite and > 0, got {sample_rate_hz}"),
            ));
        }
        let prediction = self
            .model
            .predict("emg", &emg, sample_rate_hz, calibration.as_ref())
            .map_err(from_nn)?;
        let out = PyDict::new(py);
        out.set_item("window_start", prediction.window_starts)?;
        out.set_item("time", vector(py, &prediction.times_s))?;
        out.set_item("force", vector(py, &prediction.force))?;
        out.set_item("rotation", prediction.rotation)?;
        Ok(out)
    }
}

/// The activation named `name` (of `option`).
fn activation(name: &str, option: &str) -> PyResult<Activation> {
    match name {
        "sigmoid" => Ok(Activation::Sigmoid),
        "tanh" => Ok(Activation::Tanh),
        "linear" => Ok(Activation::Linear),
        other => Err(error(
            Kind::Input,
            format!("{option} must be sigmoid, tanh or linear, got {other:?}"),
        )),
    }
}

/// The name of a stop reason.
fn stop_reason(reason: StopReason) -> &'static str {
    match reason {
        StopReason::Goal => "goal",
        StopReason::MaxEpochs => "max_epochs",
        StopReason::MinGradient => "min_gradient",
        StopReason::ValidationFailures => "validation_failures",
        StopReason::LineSearchFailed => "line_search_failed",
    }
}

/// A checked (N, d) float64 array with N, d ≥ 1 as a matrix; errors name `what`.
fn samples(arg: &Bound<'_, PyAny>, what: &str, rows: Option<usize>) -> PyResult<DMatrix<f64>> {
    let one_dimensional = arg
        .cast::<PyUntypedArray>()
        .is_ok_and(|a| a.ndim() == 1 && rows.is_some());
    let shape: &[Option<usize>] = if one_dimensional {
        &[rows]
    } else {
        &[rows, None]
    };
    let input = checked(arg, what, shape, Access::GilHeld)?;
    let values = input.values();
    let n = rows.unwrap_or_else(|| arg.cast::<PyUntypedArray>().map_or(0, |a| a.shape()[0]));
    let columns = values.len().checked_div(n).unwrap_or(0);
    if n == 0 || columns == 0 {
        return Err(error(
            Kind::Shape,
            format!("{what} is empty ({n} rows × {columns} columns): need at least one of each"),
        ));
    }
    Ok(DMatrix::from_row_slice(n, columns, &values))
}

/// A feed-forward network y = f_out(W_L … f(W_1 x* + b_1) … + b_L) trained on
/// min–max scaled data (`hand_nn::TrainedMlp`): x* = (x − min)/(max − min)
/// per feature, the output unscaled as y = min_t + y* (max_t − min_t), both
/// scalers fitted on the training rows. `EmgNetwork.train` fits one to
/// features and targets as `dexhand emg-force train-features` does;
/// `dexhand emg-force train -o` saves one on EMG features.
#[pyclass(name = "EmgNetwork", module = "dexhand", frozen)]
pub struct PyEmgNetwork {
    network: TrainedMlp,
}

#[pymethods]
impl PyEmgNetwork {
    /// Trains a network on `features` (N, d) → `targets` (N,) or (N, m), both
    /// float64 and finite, with hand-nn's trainer (`hand_nn::train`): the
    /// rows split into training and validation (`validation` "random":
    /// round(validation_fraction · N) rows drawn with `seed`, "tail": the last
    /// ones, "none": no early stopping), min–max scalers fitted on the
    /// training rows, Nguyen–Widrow initial weights w₀ drawn with `seed`, then
    /// `optimiser` "bfgs" (dense BFGS, MATLAB's trainbfg with the srchbac
    /// line search) or "lbfgs" (`memory` pairs) minimises the training cost
    /// C(w) = (1 / (N_train m)) Σᵢ ‖y*(x*ᵢ; w) − t*ᵢ‖² (scaled targets)
    /// until C ≤ goal, ‖∇C‖ < min_grad, max_epochs, or max_fail epochs in a
    /// row without a new validation minimum (the weights of the lowest
    /// validation cost are kept). `hidden` is the sizes of the hidden layers
    /// (an int or a sequence), of `activation` "sigmoid", "tanh" or "linear";
    /// the output layer is `output_activation`. Every option left None is
    /// that of `dexhand emg-force` (the study's network): hidden 10 sigmoid,
    /// linear output, bfgs, max_epochs 200, goal 0, min_grad 1e-6, max_fail
    /// 20, line-search β 0.9, validation "random" 0.15, seed 0. The same
    /// arrays and options give the same network bit for bit.
    ///
    /// Returns (network, report): report is a dict of epochs, stop_reason,
    /// best_epoch (the epoch kept), train_cost, validation_cost (per epoch
    /// from epoch 0, the MSE of the scaled targets; validation_cost empty
    /// without a split), grad_norm (‖∇C‖ per epoch), evaluations,
    /// train_mse and validation_mse (those of the kept epoch; None without a
    /// split), train_indices and validation_indices (rows of each split).
    #[staticmethod]
    #[pyo3(signature = (features, targets, *, hidden=None, activation=None, output_activation=None, seed=None, max_epochs=None, goal=None, min_grad=None, max_fail=None, validation=None, validation_fraction=None, optimiser=None, memory=None))]
    #[allow(clippy::too_many_arguments)]
    fn train<'py>(
        py: Python<'py>,
        features: &Bound<'py, PyAny>,
        targets: &Bound<'py, PyAny>,
        hidden: Option<&Bound<'py, PyAny>>,
        activation: Option<&str>,
        output_activation: Option<&str>,
        seed: Option<u64>,
        max_epochs: Option<usize>,
        goal: Option<f64>,
        min_grad: Option<f64>,
        max_fail: Option<usize>,
        validation: Option<&str>,
        validation_fraction: Option<f64>,
        optimiser: Option<&str>,
        memory: Option<usize>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let x = samples(features, "features", None)?;
        let y = samples(targets, "targets", Some(x.nrows()))?;
        let mut config = TrainerConfig::emg_force();
        let hidden_activation = match activation {
            Some(name) => self::activation(name, "activation")?,
            None => config
                .hidden
                .first()
                .map_or(Activation::Sigmoid, |l| l.activation),
        };
        let sizes: Option<Vec<usize>> = match hidden {
            None => None,
            Some(h) => Some(match h.extract::<usize>() {
                Ok(n) => vec![n],
                Err(_) => h.extract::<Vec<usize>>().map_err(|_| {
                    error(
                        Kind::Input,
                        "hidden must be an int or a sequence of ints ≥ 1",
                    )
                })?,
            }),
        };
        if let Some(sizes) = &sizes {
            if sizes.contains(&0) {
                return Err(error(
                    Kind::Input,
                    format!("hidden must hold sizes ≥ 1, got {sizes:?}"),
                ));
            }
        }
        let sizes = sizes.unwrap_or_else(|| config.hidden.iter().map(|l| l.neurons).collect());
        config.hidden = sizes
            .iter()
            .map(|&n| LayerSpec::new(n, hidden_activation))
            .collect();
        if let Some(name) = output_activation {
            config.output_activation = self::activation(name, "output_activation")?;
        }
        if let Some(seed) = seed {
            config.seed = seed;
        }
        let stop = &mut config.options.stop;
        if let Some(v) = max_epochs {
            stop.max_epochs = v;
        }
        if let Some(v) = goal {
            stop.goal = v;
        }
        if let Some(v) = min_grad {
            stop.min_grad = v;
        }
        if let Some(v) = max_fail {
            stop.max_fail = v;
        }
        let fraction = match (validation_fraction, config.split) {
            (Some(f), _) => f,
            (None, ValidationSplit::Random { fraction } | ValidationSplit::Tail { fraction }) => {
                fraction
            }
            (None, ValidationSplit::None) => 0.15,
        };
        if validation != Some("none") && !(fraction > 0.0 && fraction < 1.0) {
            return Err(error(
                Kind::Input,
                format!("validation_fraction must be in (0, 1), got {fraction}"),
            ));
        }
        config.split = match validation {
            None | Some("random") => ValidationSplit::Random { fraction },
            Some("tail") => ValidationSplit::Tail { fraction },
            Some("none") => ValidationSplit::None,
            Some(other) => {
                return Err(error(
                    Kind::Input,
                    format!("validation must be random, tail or none, got {other:?}"),
                ))
            }
        };
        config.optimiser = match (optimiser, memory) {
            (None | Some("bfgs"), None) => Optimiser::Bfgs,
            (Some("bfgs"), Some(_)) | (None, Some(_)) => {
                return Err(error(
                    Kind::Input,
                    "memory is an option of optimiser=\"lbfgs\"",
                ))
            }
            (Some("lbfgs"), memory) => {
                let memory = memory.unwrap_or(10);
                if memory == 0 {
                    return Err(error(Kind::Input, "memory must be ≥ 1, got 0"));
                }
                Optimiser::Lbfgs { memory }
            }
            (Some(other), _) => {
                return Err(error(
                    Kind::Input,
                    format!("optimiser must be bfgs or lbfgs, got {other:?}"),
                ))
            }
        };
        let (network, record) = py
            .detach(|| train(&config, &x, &y))
            .map_err(from_nn_input)?;
        let report = PyDict::new(py);
        report.set_item("epochs", record.epochs)?;
        report.set_item("stop_reason", stop_reason(record.stop_reason))?;
        report.set_item("best_epoch", record.best_epoch)?;
        report.set_item("train_cost", vector(py, &record.train_cost))?;
        report.set_item("validation_cost", vector(py, &record.validation_cost))?;
        report.set_item("grad_norm", vector(py, &record.grad_norm))?;
        report.set_item("evaluations", record.evaluations)?;
        report.set_item("train_mse", record.train_cost[record.best_epoch])?;
        report.set_item(
            "validation_mse",
            record.validation_cost.get(record.best_epoch).copied(),
        )?;
        report.set_item("train_indices", record.train_indices)?;
        report.set_item("validation_indices", record.validation_indices)?;
        let network = Bound::new(py, Self { network })?;
        PyTuple::new(py, [network.into_any(), report.into_any()])
    }

    /// Reads a network saved by `save`, by `dexhand emg-force train -o` or
    /// `dexhand emg-force train-features -o`.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        hand_nn::load_json(&path)
            .map(|network| Self { network })
            .map_err(from_nn)
    }

    /// The network from its JSON text (`to_json`).
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        hand_nn::from_json(text, "JSON text")
            .map(|network| Self { network })
            .map_err(from_nn)
    }

    /// Writes the network as JSON (`{"format": "dexhand-mlp", …}`, with its
    /// scalers and training metadata).
    fn save(&self, path: PathBuf) -> PyResult<()> {
        hand_nn::save_json(&self.network, &path).map_err(from_nn)
    }

    /// The network's JSON text.
    fn to_json(&self) -> PyResult<String> {
        hand_nn::to_json(&self.network).map_err(from_nn)
    }

    /// The raw outputs y (N, m) of every row of `features` (N, d):
    /// y = unscale(f_out(W_L … f(W_1 x* + b_1) … + b_L)), x* the scaled row.
    fn predict<'py>(
        &self,
        py: Python<'py>,
        features: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let d = self.network.inputs();
        let input = checked(features, "features", &[None, Some(d)], Access::GilHeld)?;
        let values = input.values();
        let x = DMatrix::from_row_slice(values.len() / d.max(1), d, &values);
        let y = self.network.predict_batch(&x).map_err(from_nn)?;
        Ok(matrix(py, &y))
    }

    /// Number of features d.
    #[getter]
    fn inputs(&self) -> usize {
        self.network.inputs()
    }

    /// Number of outputs m.
    #[getter]
    fn outputs(&self) -> usize {
        self.network.outputs()
    }
}

/// A hand-nn error of bad training input or options as a
/// `dexhand.InputError` (other errors as `from_nn`).
fn from_nn_input(e: NnError) -> PyErr {
    match &e {
        NnError::Io { .. } => from_nn(e),
        _ => error(Kind::Input, e.to_string()),
    }
}
