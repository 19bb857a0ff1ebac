//! The argument checks of the dexhand crates.
//!
//! [`InputError`] is the one error for an argument a dexhand function
//! refuses: a [length mismatch](InputError::LengthMismatch), a value that is
//! [not finite](InputError::NotFinite) or an
//! [invalid parameter](InputError::InvalidParameter), each naming the item.
//! Every crate of the family builds it with the checks of [`checks`] and
//! carries it in its own error's `Input` variant (as that variant's
//! `source()`); [`InputErrorSource::input_error`] finds it in any error whose
//! `source()` chain reaches it, so
//!
//! ```
//! use hand_check::{InputError, InputErrorSource};
//!
//! fn is_short_vector(e: &(dyn std::error::Error + 'static)) -> bool {
//!     matches!(e.input_error(), Some(InputError::LengthMismatch { .. }))
//! }
//! # assert!(is_short_vector(&hand_check::check_len("q", 4, 3).unwrap_err()));
//! ```
//!
//! answers the same for a hand-kinematics, hand-dynamics, hand-control or
//! hand-nn error.

#![warn(missing_docs)]

pub mod checks;
mod input_error;

pub use checks::{
    check_count, check_finite, check_finite_value, check_len, check_non_negative,
    check_non_negative_entries, check_positive, check_slice, invalid,
};
pub use input_error::{InputError, InputErrorSource};
