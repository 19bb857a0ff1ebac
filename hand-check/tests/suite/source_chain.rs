//! `input_error` finds the `InputError` at any depth of a `source()` chain,
//! and nothing where there is none.

use std::error::Error;
use std::fmt;

use hand_check::{check_len, InputError, InputErrorSource};

/// A wrapper that reports `inner` as its source (as a crate's error does
/// with another crate's).
#[derive(Debug)]
struct Wrapper(Box<dyn Error + Send + Sync>);

impl fmt::Display for Wrapper {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "wrapped: {}", self.0)
    }
}

impl Error for Wrapper {
    fn source(&self) -> Option<&(dyn Error + 'static)> {
        Some(&*self.0)
    }
}

#[test]
fn the_input_error_is_found_through_two_wrappers() {
    let inner = check_len("q", 4, 3).unwrap_err();
    let outer = Wrapper(Box::new(Wrapper(Box::new(inner.clone()))));
    assert_eq!(outer.input_error(), Some(&inner));
    let as_dyn: &(dyn Error + 'static) = &outer;
    assert_eq!(as_dyn.input_error(), Some(&inner));
    let boxed: Box<dyn Error + Send + Sync> = Box::new(outer);
    assert_eq!(boxed.as_ref().input_error(), Some(&inner));
}

#[test]
fn a_chain_without_an_input_error_finds_none() {
    let io = std::io::Error::other("disk full");
    let outer = Wrapper(Box::new(io));
    assert!(outer.input_error().is_none());
}

#[test]
fn an_input_error_is_its_own_input_error() {
    let e = InputError::InvalidParameter {
        what: "kp".into(),
        reason: "negative".into(),
    };
    assert_eq!(e.input_error(), Some(&e));
}
