//! Argument checks shared by the actuator models, the integrators and the
//! simulator: each failure is an `Err` naming the offending parameter.

use hand_kinematics::KinematicsError;

use crate::error::{DynamicsError, Result};

/// The error "`what` is invalid: `reason`".
pub(crate) fn invalid(what: impl Into<String>, reason: impl Into<String>) -> DynamicsError {
    DynamicsError::Kinematics(KinematicsError::InvalidParameter {
        what: what.into(),
        reason: reason.into(),
    })
}

/// `value` must be finite and > 0.
pub(crate) fn check_positive(what: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(what, format!("{value} is not a finite value > 0")))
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

/// `value` must be finite.
pub(crate) fn check_finite_value(what: &str, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(invalid(what, format!("{value} is not finite")))
    }
}

/// `got` must equal `expected` for an argument called `what`.
pub(crate) fn check_len(what: &str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(DynamicsError::Kinematics(
            KinematicsError::DimensionMismatch {
                what: what.to_string(),
                expected,
                got,
            },
        ))
    }
}

/// Every entry of `values` must be finite.
pub(crate) fn check_finite(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(DynamicsError::Kinematics(KinematicsError::NonFinite {
            what: what.to_string(),
            index,
            value: values[index],
        })),
        None => Ok(()),
    }
}

/// `values` must have length `expected` and be finite.
pub(crate) fn check_slice(what: &str, expected: usize, values: &[f64]) -> Result<()> {
    check_len(what, expected, values.len())?;
    check_finite(what, values)
}
