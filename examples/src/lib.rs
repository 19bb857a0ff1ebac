//! Runnable examples of the dexhand family live in `examples/`.
