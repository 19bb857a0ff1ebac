//! The integration tests of this crate, one module per topic, linked into one
//! binary (each test binary costs a link of the whole dependency tree).

/// Counts each thread's allocations for the allocation-free checks.
#[global_allocator]
static GLOBAL: dexhand_tests::CountingAllocator = dexhand_tests::CountingAllocator;

mod bad_input;
mod builtin_models;
mod collision_alloc;
mod collision_distance;
mod collision_hand;
mod dexterity;
mod fk_allocations;
mod ik_allocations;
mod inverse_kinematics;
mod jacobian_properties;
mod model_summary;
mod physical_inertias;
mod pinch;
mod urdf_errors;
mod urdf_reference;
mod urdf_round_trip;
mod urdf_seed_files;
mod urdf_tips;
mod workspace;
