//! The error type of `hand-nn`.

use thiserror::Error;

/// Everything that can go wrong in the estimators; each variant names the
/// offending item.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum NnError {
    /// A vector or matrix argument has the wrong size.
    #[error("{what} has {got} {unit}, expected {expected}")]
    DimensionMismatch {
        what: String,
        unit: &'static str,
        expected: usize,
        got: usize,
    },
    /// An input contains NaN or an infinity.
    #[error("{what} is not finite (entry {index} = {value})")]
    NonFinite {
        what: String,
        index: usize,
        value: f64,
    },
    /// A parameter is outside its admissible range.
    #[error("{what} is invalid: {reason}")]
    InvalidParameter { what: String, reason: String },
    /// There is not enough data for the requested operation.
    #[error("{what}: not enough data ({reason})")]
    InsufficientData { what: String, reason: String },
    /// A linear system is singular or too ill-conditioned to solve.
    #[error("{0} is singular or ill-conditioned")]
    Singular(String),
    /// A file could not be read or written.
    #[error("cannot access {path}: {message}")]
    Io { path: String, message: String },
    /// A file or string could not be parsed.
    #[error("cannot parse {source_name}: {message}")]
    Parse {
        source_name: String,
        message: String,
    },
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, NnError>;

/// Checks that every entry of `values` is finite.
pub fn check_finite(what: &str, values: &[f64]) -> Result<()> {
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
pub fn check_len(what: &str, unit: &'static str, expected: usize, got: usize) -> Result<()> {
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
