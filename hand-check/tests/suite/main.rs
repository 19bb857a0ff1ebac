//! The integration tests of `hand-check`.

mod checks;
mod source_chain;
