//! [`InputError`] and the search for it along an error's `source()` chain.

use std::error::Error;

use thiserror::Error;

/// An argument a dexhand function refuses; every variant names the item.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum InputError {
    /// A vector or matrix argument has the wrong size: "`what` has length
    /// `got`, expected `expected`" or, with a `unit`, "`what` has `got`
    /// `unit`, expected `expected`".
    #[error("{what} has {}, expected {expected}", count_text(*unit, *got))]
    LengthMismatch {
        /// The argument.
        what: String,
        /// What is counted (`rows`, `features`, …); `None` for the length of
        /// a vector.
        unit: Option<&'static str>,
        /// The count it must have.
        expected: usize,
        /// The count it has.
        got: usize,
    },
    /// An input contains NaN or an infinity.
    #[error("{what} is not finite (entry {index} = {value})")]
    NotFinite {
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
}

/// "length 3" or "3 rows".
fn count_text(unit: Option<&'static str>, got: usize) -> String {
    match unit {
        None => format!("length {got}"),
        Some(unit) => format!("{got} {unit}"),
    }
}

impl InputError {
    /// The item the error names (the argument or parameter).
    pub fn what(&self) -> &str {
        match self {
            Self::LengthMismatch { what, .. }
            | Self::NotFinite { what, .. }
            | Self::InvalidParameter { what, .. } => what,
        }
    }
}

/// The [`InputError`] an error is or was caused by.
///
/// Implemented for every error type: the error itself and then each
/// `source()` in turn is asked whether it is an [`InputError`]. Every dexhand
/// crate's error returns its `Input` variant's [`InputError`] as its
/// `source()`, and wrappers of another crate's error return that error, so
/// the search reaches it through any number of crates.
pub trait InputErrorSource {
    /// The first [`InputError`] on the `source()` chain, starting with the
    /// error itself.
    fn input_error(&self) -> Option<&InputError>;
}

impl<E: Error + 'static> InputErrorSource for E {
    fn input_error(&self) -> Option<&InputError> {
        find(self)
    }
}

impl InputErrorSource for dyn Error + 'static {
    fn input_error(&self) -> Option<&InputError> {
        find(self)
    }
}

impl InputErrorSource for dyn Error + Send + Sync + 'static {
    fn input_error(&self) -> Option<&InputError> {
        find(self)
    }
}

/// Walks `error`'s `source()` chain for an [`InputError`].
fn find<'a>(error: &'a (dyn Error + 'static)) -> Option<&'a InputError> {
    let mut next = Some(error);
    while let Some(e) = next {
        if let Some(input) = e.downcast_ref::<InputError>() {
            return Some(input);
        }
        next = e.source();
    }
    None
}
