//! The checks that build an [`InputError`]. Each passes in one comparison
//! (or one finiteness test per entry) and names the item when it fails.

use crate::InputError;

/// Shorthand for the result of a check.
pub type Result<T = ()> = std::result::Result<T, InputError>;

/// The error "`what` is invalid: `reason`".
pub fn invalid(what: impl Into<String>, reason: impl Into<String>) -> InputError {
    InputError::InvalidParameter {
        what: what.into(),
        reason: reason.into(),
    }
}

/// `got` must equal `expected` for the vector `what` ("`what` has length
/// `got`, expected `expected`").
#[inline]
pub fn check_len(what: &str, expected: usize, got: usize) -> Result {
    check(what, None, expected, got)
}

/// `got` must equal `expected` for a count of `unit` (`rows`, `features`)
/// of `what` ("`what` has `got` `unit`, expected `expected`").
#[inline]
pub fn check_count(what: &str, unit: &'static str, expected: usize, got: usize) -> Result {
    check(what, Some(unit), expected, got)
}

#[inline]
fn check(what: &str, unit: Option<&'static str>, expected: usize, got: usize) -> Result {
    if expected == got {
        Ok(())
    } else {
        Err(InputError::LengthMismatch {
            what: what.to_string(),
            unit,
            expected,
            got,
        })
    }
}

/// Every entry of `values` must be finite; the error names the first that
/// is not.
#[inline]
pub fn check_finite(what: &str, values: &[f64]) -> Result {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(InputError::NotFinite {
            what: what.to_string(),
            index,
            value: values[index],
        }),
    }
}

/// `values` must have length `expected` and be finite.
#[inline]
pub fn check_slice(what: &str, expected: usize, values: &[f64]) -> Result {
    check_len(what, expected, values.len())?;
    check_finite(what, values)
}

/// The scalar `value` must be finite ("`what` is invalid: `value` is not
/// finite").
#[inline]
pub fn check_finite_value(what: &str, value: f64) -> Result {
    if value.is_finite() {
        Ok(())
    } else {
        Err(invalid(what, format!("{value} is not finite")))
    }
}

/// `value` must be finite and > 0.
#[inline]
pub fn check_positive(what: &str, value: f64) -> Result {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(what, format!("{value} is not a finite value > 0")))
    }
}

/// `value` must be finite and ≥ 0.
#[inline]
pub fn check_non_negative(what: &str, value: f64) -> Result {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(invalid(what, format!("{value} is not a finite value ≥ 0")))
    }
}

/// `values` must have length `expected` and every entry must be finite and
/// ≥ 0 (gains, thresholds); the error names `what[i]`.
pub fn check_non_negative_entries(what: &str, expected: usize, values: &[f64]) -> Result {
    check_len(what, expected, values.len())?;
    match values.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
        None => Ok(()),
        Some(i) => check_non_negative(&format!("{what}[{i}]"), values[i]),
    }
}
