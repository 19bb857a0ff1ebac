//! The integration tests of this crate, one module per topic, linked into one
//! binary (each test binary costs a link of the whole dependency tree).

/// Counts each thread's allocations for the allocation-free checks.
#[global_allocator]
static GLOBAL: dexhand_tests::CountingAllocator = dexhand_tests::CountingAllocator;

mod common;
mod contact_wrenches;
mod current_feedback;
mod force_closure;
mod grasp_law;
mod grasp_plan;
mod grasp_protocol;
mod hand_free_motion;
mod hybrid;
mod mesh_objects;
mod meshes_as_they_come;
mod objects;
mod pick;
mod pinch;
mod plan_verification;
mod step_allocations;
mod table_world;
