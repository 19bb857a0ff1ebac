//! The experiments of hand-experiments, one module per experiment (one test
//! binary for the crate).

/// Counts each thread's allocations for the allocation-free checks.
#[global_allocator]
static GLOBAL: dexhand_tests::CountingAllocator = dexhand_tests::CountingAllocator;

mod experiments {
    pub mod current_feedback_loop;
    pub mod current_grasp;
    pub mod emg_protocols;
    pub mod hybrid;
    pub mod input_errors;
    pub mod published_calibration;
    pub mod simulation;
    pub mod track;
}
