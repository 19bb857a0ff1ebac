//! `dexhand.EmgForceModel`: a trained EMG → grip-force network of hand-nn
//! with its whole input pipeline (load, save, predict).

use std::path::PathBuf;

use hand_nn::{EmgForceModel, NnError};
use nalgebra::DMatrix;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{checked, vector, Access};
use crate::errors::{error, Kind};

/// The armband's channel count: EMG arrays are (N, 8).
const EMG_CHANNELS: usize = 8;

/// A hand-nn error as a `dexhand.Error` subclass.
fn from_nn(e: NnError) -> PyErr {
    let kind = match &e {
        NnError::Io { .. } => Kind::Model,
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
