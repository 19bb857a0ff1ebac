//! The error type of `hand-sim`.

use thiserror::Error;

/// Everything that can go wrong building a scene; each variant names the
/// offending item.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum SimError {
    /// An object specification that cannot be read (the text and why).
    #[error("object `{spec}`: {reason}")]
    ObjectSpec {
        /// The specification as given.
        spec: String,
        /// What is wrong with it.
        reason: String,
    },
    /// An object parameter out of its range (which, and why).
    #[error("object `{object}`: {what} {reason}")]
    InvalidObject {
        /// The object's name.
        object: String,
        /// The parameter.
        what: String,
        /// Why it is refused.
        reason: String,
    },
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, SimError>;
