//! The integration tests of this crate, one module per topic, linked into one
//! binary (each test binary costs a link of the whole dependency tree).

/// Counts each thread's allocations for the allocation-free checks.
#[global_allocator]
static GLOBAL: dexhand_tests::CountingAllocator = dexhand_tests::CountingAllocator;

mod common;
mod computed_torque_implicit;
mod controller_allocations;
mod current_feedback;
mod glove;
mod grasp;
mod hybrid_pipeline;
mod hybrid_wall;
mod laws;
mod minimum_jerk;
mod pid;
mod rbf_adaptive;
mod stability;
mod trajectory_glove_allocations;
