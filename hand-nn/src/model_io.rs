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

/// `{"format": format, "version": version, "model": model}` as
/// pretty-printed JSON; `what` names the model in errors.
pub(crate) fn to_tagged_json<M: Serialize>(
    format: &str,
    version: u32,
    model: &M,
    what: &str,
) -> Result<String> {
    let file = ModelFile {
        format: format.to_string(),
        version,
        model,
    };
    serde_json::to_string_pretty(&file).map_err(|source| NnError::Syntax {
        source_name: format!("{what} (serialising)"),
        source,
    })
}

/// Parses what [`to_tagged_json`] wrote; rejects another format tag or
/// version, naming both. `source_name` names the text in errors.
pub(crate) fn from_tagged_json<M: serde::de::DeserializeOwned>(
    text: &str,
    source_name: &str,
    format: &str,
    version: u32,
) -> Result<M> {
    let parse = |message: String| NnError::Parse {
        source_name: source_name.to_string(),
        message,
    };
    #[derive(Deserialize)]
    struct Tag {
        format: String,
        version: u32,
    }
    let syntax = |source| NnError::Syntax {
        source_name: source_name.to_string(),
        source,
    };
    let tag: Tag = serde_json::from_str(text).map_err(syntax)?;
    if tag.format != format {
        return Err(parse(format!(
            "format is \"{}\", expected \"{format}\"",
            tag.format
        )));
    }
    if tag.version != version {
        return Err(parse(format!(
            "version {} is not supported (expected {version}); train the model again with this dexhand",
            tag.version
        )));
    }
    let file: ModelFile<M> = serde_json::from_str(text).map_err(syntax)?;
    Ok(file.model)
}

/// Writes `text` to `path`.
pub(crate) fn write_text(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|e| NnError::Io {
        path: path.display().to_string(),
        source: e,
    })
}

/// Reads `path` as text.
pub(crate) fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| NnError::Io {
        path: path.display().to_string(),
        source: e,
    })
}

/// The model as a pretty-printed JSON string.
pub fn to_json(model: &TrainedMlp) -> Result<String> {
    to_tagged_json(MODEL_FORMAT, MODEL_FORMAT_VERSION, model, "MLP model")
}

/// Parses a model from JSON text; `source_name` names the text in errors.
/// Rejects another format tag or version and an inconsistent model
/// ([`TrainedMlp::validate`]).
pub fn from_json(text: &str, source_name: &str) -> Result<TrainedMlp> {
    let model: TrainedMlp =
        from_tagged_json(text, source_name, MODEL_FORMAT, MODEL_FORMAT_VERSION)?;
    model.validate()?;
    Ok(model)
}

/// Writes the model to `path` as JSON.
pub fn save_json(model: &TrainedMlp, path: impl AsRef<Path>) -> Result<()> {
    write_text(path.as_ref(), &to_json(model)?)
}

/// Reads a model written by [`save_json`].
pub fn load_json(path: impl AsRef<Path>) -> Result<TrainedMlp> {
    let path = path.as_ref();
    from_json(&read_text(path)?, &path.display().to_string())
}
