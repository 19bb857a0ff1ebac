//! The experiments of hand-experiments, one module per experiment (one test
//! binary for the crate).

mod experiments {
    pub mod current_grasp;
    pub mod emg_protocols;
    pub mod hybrid;
    pub mod input_errors;
    pub mod simulation;
    pub mod track;
}
