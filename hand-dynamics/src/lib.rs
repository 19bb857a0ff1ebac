//! Rigid-body dynamics of dexterous hands: M(q) q̈ + C(q, q̇) q̇ + G(q) = τ.
//!
//! Free functions on `(&Model, &mut DynamicsData, …)` in the manner of
//! Pinocchio, one algorithm per file: [`rnea()`], [`crba()`], [`coriolis_matrix()`],
//! [`gravity()`], [`nonlinear_effects`], [`aba()`], [`forward_dynamics()`],
//! [`kinetic_energy()`], [`potential_energy()`], the derivatives
//! [`rnea_derivatives()`] and [`forward_dynamics_derivatives()`], and the
//! fingertip terms of [`operational_space()`]; [`batch`] evaluates RNEA,
//! CRBA and ABA for many states at once, SIMD lanes across states. They work in world coordinates
//! at the world origin (the base of a hand is fixed), except [`crba()`],
//! which works in body frames and needs no world poses, take the independent
//! coordinates q of the model and reduce through its couplings
//! (M_r = Sᵀ M S, and so on).
//!
//! ```
//! use hand_dynamics::{crba, rnea, DynamicsData};
//! let model = hand_kinematics::builtin::seed_finger().unwrap();
//! let mut data = DynamicsData::new(&model);
//! let q = [0.1, 0.5, 0.4, 0.2];
//! let tau = rnea(&model, &mut data, &q, &[0.0; 4], &[1.0, 0.0, 0.0, 0.0]).unwrap().to_vec();
//! let g = hand_dynamics::gravity(&model, &mut data, &q).unwrap().to_vec();
//! let m = crba(&model, &mut data, &q).unwrap();
//! assert!((tau[0] - g[0] - m[(0, 0)]).abs() < 1e-12);
//! ```

#![warn(missing_docs)]

mod aba;
pub mod actuator;
pub mod batch;
mod coriolis_matrix;
mod crba;
mod data;
mod energy;
mod error;
mod forward_dynamics;
mod forward_dynamics_derivatives;
mod gravity;
mod integrator;
mod joint_limits;
mod kinematic_terms;
mod local_transform;
mod operational_space;
mod rnea;
mod rnea_derivatives;
mod simulator;
pub mod spatial;
mod step_stability;
mod task_dynamics;
mod validation;

pub use aba::aba;
pub use coriolis_matrix::coriolis_matrix;
pub use crba::crba;
pub use data::DynamicsData;
pub use energy::{kinetic_energy, mechanical_power, potential_energy, trajectory_energy};
pub use error::{DynamicsError, Result};
pub use forward_dynamics::{
    add_passive_torques, cholesky_factor, forward_dynamics, solve_with_factor,
};
pub use forward_dynamics_derivatives::forward_dynamics_derivatives;
pub use gravity::{gravity, nonlinear_effects};
pub use hand_check::{InputError, InputErrorSource};
pub use integrator::{Integrator, IntegratorKind};
pub use joint_limits::JointLimitStop;
pub use operational_space::{
    operational_space, Inversion, OperationalSpace, OperationalTask, TaskSpace,
};
pub use rnea::{rnea, rnea_with_wrenches, ExternalWrench};
pub use rnea_derivatives::rnea_derivatives;
pub use simulator::{Simulator, Trajectory};
pub use step_stability::{
    check_explicit_step, stable_step, HeldLaw, PdStepStability, StepCheck, MAX_SUBSTEPS,
};
pub use task_dynamics::TaskDynamics;
pub use validation::check_mass_matrix;

/// The examples of the crate's README, compiled and run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
