//! JSON save/load of a [`TrainedMlp`] with its scalers and metadata.
//!
//! The file is `{"format": "dexhand-mlp", "version": 1, "model": {...}}`;
//! floats are written in shortest round-trip form and parsed exactly
//! (serde_json's `float_roundtrip`), so a loaded model predicts bit for bit
//! like the saved one.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{NnError, Result};
use crate::trained_mlp::TrainedMlp;

/// The `format` tag of model files.
pub const MODEL_FORMAT: &str = "dexhand-mlp";
/// The current model file version.
pub const MODEL_FORMAT_VERSION: u32 = 1;

#[derive(Serialize, Deserialize)]
struct ModelFile<M> {
    format: String,
    version: u32,
    model: M,
}

/// The model as a pretty-printed JSON string.
pub fn to_json(model: &TrainedMlp) -> Result<String> {
    let file = ModelFile {
        format: MODEL_FORMAT.to_string(),
        version: MODEL_FORMAT_VERSION,
        model,
    };
    serde_json::to_string_pretty(&file).map_err(|e| NnError::Parse {
        source_name: "MLP model (serialising)".into(),
        message: e.to_string(),
    })
}

/// Parses a model from JSON text; `source_name` names the text in errors.
/// Rejects another format tag or version and an inconsistent model
/// ([`TrainedMlp::validate`]).
pub fn from_json(text: &str, source_name: &str) -> Result<TrainedMlp> {
    let parse = |message: String| NnError::Parse {
        source_name: source_name.to_string(),
        message,
    };
    let file: ModelFile<TrainedMlp> =
        serde_json::from_str(text).map_err(|e| parse(e.to_string()))?;
    if file.format != MODEL_FORMAT {
        return Err(parse(format!(
            "format is \"{}\", expected \"{MODEL_FORMAT}\"",
            file.format
        )));
    }
    if file.version != MODEL_FORMAT_VERSION {
        return Err(parse(format!(
            "version {} is not supported (expected {MODEL_FORMAT_VERSION})",
            file.version
        )));
    }
    file.model.validate()?;
    Ok(file.model)
}

/// Writes the model to `path` as JSON.
pub fn save_json(model: &TrainedMlp, path: impl AsRef<Path>) -> Result<()> {
    let path = path.as_ref();
    std::fs::write(path, to_json(model)?).map_err(|e| NnError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// Reads a model written by [`save_json`].
pub fn load_json(path: impl AsRef<Path>) -> Result<TrainedMlp> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| NnError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    from_json(&text, &path.display().to_string())
}
