//! The integration tests of this crate, one module per topic, linked into one
//! binary (each test binary costs a link of the whole dependency tree).

mod cli;
mod common;
mod control_current_grasp;
mod control_hybrid;
mod control_track;
mod emg_force;
mod eval_dynamics;
mod fmu_build;
mod grasp;
mod grasp_plan;
mod grasp_quality;
mod simulate;
mod tips;
mod view;
