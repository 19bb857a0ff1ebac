//! The integration tests of this crate, one module per topic, linked into one
//! binary (each test binary costs a link of the whole dependency tree).

/// Counts each thread's allocations for the allocation-free checks.
#[global_allocator]
static GLOBAL: dexhand_tests::CountingAllocator = dexhand_tests::CountingAllocator;

mod argmin_crosscheck;
mod emg_force_model;
mod emg_force_stream_alloc;
mod emg_force_streaming;
mod emg_pipeline;
mod gradient_check;
mod mlp_alloc_free;
mod optimisers;
mod rbf_alloc_free;
mod rbf_fit;
mod real_recordings;
mod rpcl_clusters;
mod synthetic_alloc;
mod synthetic_generator;
mod synthetic_pool;
mod synthetic_training;
mod training;
mod weights;
