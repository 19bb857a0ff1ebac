//! The error type of `hand-control`.

use hand_dynamics::DynamicsError;
use hand_kinematics::KinematicsError;
use thiserror::Error;

/// Everything that can go wrong when building or running a controller, a
/// trajectory or a grasp analysis; each variant names the offending item.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ControlError {
    /// Bad kinematic input (q length, NaN, frame index, …).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// A dynamics algorithm failed (singular matrix, unsupported model).
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// A gain, limit or other parameter is out of range.
    #[error("{what} is invalid: {reason}")]
    InvalidParameter {
        /// The parameter (e.g. `PID gain kp[3]`).
        what: String,
        /// Why it is refused.
        reason: String,
    },
    /// A vector argument has the wrong length.
    #[error("{what} has length {got}, expected {expected}")]
    DimensionMismatch {
        /// The argument.
        what: String,
        /// The length it must have.
        expected: usize,
        /// The length it has.
        got: usize,
    },
    /// A numerical problem has no solution (singular matrix, infeasible
    /// program).
    #[error("{0}")]
    Infeasible(String),
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, ControlError>;

/// The error "`what` is invalid: `reason`".
pub(crate) fn invalid(what: impl Into<String>, reason: impl Into<String>) -> ControlError {
    ControlError::InvalidParameter {
        what: what.into(),
        reason: reason.into(),
    }
}

/// `values` must have length `expected`.
pub(crate) fn check_len(what: &str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(ControlError::DimensionMismatch {
            what: what.into(),
            expected,
            got,
        })
    }
}

/// `values` must have length `expected` and be finite; errors name the
/// first bad entry.
pub(crate) fn check_vector(what: &str, expected: usize, values: &[f64]) -> Result<()> {
    check_len(what, expected, values.len())?;
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(invalid(
            format!("{what}[{i}]"),
            format!("{} is not finite", values[i]),
        )),
    }
}

/// `value` must be finite and ≥ 0.
pub(crate) fn check_non_negative(what: &str, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(invalid(what, format!("{value} is not a finite value ≥ 0")))
    }
}

/// `value` must be finite and > 0.
pub(crate) fn check_positive(what: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(what, format!("{value} is not a finite value > 0")))
    }
}

/// Every entry of `values` must be finite and ≥ 0; errors name
/// `what[i]`.
pub(crate) fn check_gains(what: &str, expected: usize, values: &[f64]) -> Result<()> {
    check_len(what, expected, values.len())?;
    for (i, &v) in values.iter().enumerate() {
        check_non_negative(&format!("{what}[{i}]"), v)?;
    }
    Ok(())
}
