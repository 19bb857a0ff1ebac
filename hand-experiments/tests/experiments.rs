//! The experiments of hand-experiments, one module per experiment (one test
//! binary for the crate).

mod experiments {
    pub mod emg_protocols;
    pub mod hybrid;
    pub mod input_errors;
    pub mod track;
}
