//! The error type of `hand-plot`.

use std::path::{Path, PathBuf};

use thiserror::Error;

/// A PNG that could not be drawn or written.
#[derive(Debug, Error)]
#[error("cannot write {what} `{}`: {source}", path.display())]
pub struct PlotError {
    /// What the PNG is (`simulation plot`).
    pub what: &'static str,
    /// Its path (`(font)` when the embedded font could not be loaded).
    pub path: PathBuf,
    /// The drawing backend's or encoder's error.
    #[source]
    pub source: Box<dyn std::error::Error + Send + Sync>,
}

impl PlotError {
    /// The error `source` of the plot `what` at `path`.
    pub fn new(
        what: &'static str,
        path: impl AsRef<Path>,
        source: impl Into<Box<dyn std::error::Error + Send + Sync>>,
    ) -> Self {
        Self {
            what,
            path: path.as_ref().to_path_buf(),
            source: source.into(),
        }
    }
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, PlotError>;
