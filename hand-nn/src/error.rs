//! The error type of `hand-nn`.

use thiserror::Error;

/// Everything that can go wrong in the estimators; each variant names the
/// offending item.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum NnError {
    /// A vector or matrix argument has the wrong size.
    #[error("{what} has {got} {unit}, expected {expected}")]
    DimensionMismatch {
        /// The argument.
        what: String,
        /// What is counted (`entries`, `rows`, `columns`, …).
        unit: &'static str,
        /// The count it must have.
        expected: usize,
        /// The count it has.
        got: usize,
    },
    /// An input contains NaN or an infinity.
    #[error("{what} is not finite (entry {index} = {value})")]
    NonFinite {
        /// The argument.
        what: String,
        /// The first entry that is not finite.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A parameter is outside its admissible range.
    #[error("{what} is invalid: {reason}")]
    InvalidParameter {
        /// The parameter.
        what: String,
        /// Why it is refused.
        reason: String,
    },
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

/// Checks that every entry of `values` is finite.
pub(crate) fn check_finite(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(NnError::NonFinite {
            what: what.to_string(),
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// Checks that `got == expected`.
pub(crate) fn check_len(what: &str, unit: &'static str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(NnError::DimensionMismatch {
            what: what.to_string(),
            unit,
            expected,
            got,
        })
    }
}
