//! The error type of `hand-nn`.

use hand_check::InputError;
use thiserror::Error;

/// Everything that can go wrong in the estimators; each variant names the
/// offending item.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum NnError {
    /// A bad argument: a count mismatch, a value that is not finite or an
    /// invalid parameter (its `source()`).
    #[error("{0}")]
    Input(#[from] InputError),
    /// There is not enough data for the requested operation.
    #[error("{what}: not enough data ({reason})")]
    InsufficientData {
        /// What lacks data.
        what: String,
        /// How much there is.
        reason: String,
    },
    /// A linear system is singular or too ill-conditioned to solve.
    #[error("{0} is singular or ill-conditioned")]
    Singular(String),
    /// A file could not be read or written.
    #[error("cannot access {path}: {source}")]
    Io {
        /// The file or directory.
        path: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// Text that our own readers (recording CSV, model files' format tag)
    /// reject.
    #[error("cannot parse {source_name}: {message}")]
    Parse {
        /// The file or text parsed (with the line where there is one).
        source_name: String,
        /// What is wrong with it.
        message: String,
    },
    /// JSON that serde_json cannot read or write.
    #[error("cannot parse {source_name}: {source}")]
    Syntax {
        /// The file or text.
        source_name: String,
        /// serde_json's error (with line and column).
        #[source]
        source: serde_json::Error,
    },
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, NnError>;

pub(crate) use hand_check::{check_count, check_finite};
