//! The integration tests of this crate, one module per topic, linked into one
//! binary (each test binary costs a link of the whole dependency tree).

/// Counts each thread's allocations for the allocation-free checks.
#[global_allocator]
static GLOBAL: dexhand_tests::CountingAllocator = dexhand_tests::CountingAllocator;

mod batch;
mod common;
mod cross_checks;
mod current_calibration;
mod derivatives;
mod dynamics_allocations;
mod held_derivatives;
mod implicit_integrator;
mod integrators;
mod motor_driven_joint;
mod operational_space;
mod pinocchio_reference;
mod polynomial_fit;
mod simulation_allocations;
mod simulator;
mod step_stability;
mod task_dynamics;
mod task_dynamics_allocations;
