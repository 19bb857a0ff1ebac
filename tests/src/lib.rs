//! Cross-crate tests of the dexhand family live in `tests/`.
