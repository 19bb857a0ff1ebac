//! Controllers for dexterous hands: joint PID, computed torque, joint and
//! fingertip impedance, operational-space control, hybrid posture/force,
//! trajectories and grasp analysis, on any `hand_kinematics::Model`; the
//! current-feedback grasp loop of one finger motor ([`current_feedback`]) and
//! the glove + EMG pipeline of paper 000 ([`HybridPipeline`]). The papers'
//! experiments that run these laws on their plants are in
//! `hand-experiments`.
//!
//! Every law implements [`Controller`]: it maps (model, t, q, q̇,
//! [`Reference`]) to the joint torques in a caller's buffer and allocates
//! nothing per call; gains are checked when the controller is built. The
//! FMU, `dexhand simulate` and the grasp simulation call these laws.
//!
//! ```
//! use hand_control::{ComputedTorque, Controller, Reference, State};
//! use hand_dynamics::{DynamicsData, IntegratorKind, Simulator};
//! let model = hand_kinematics::builtin::seed_finger().unwrap();
//! let mut data = DynamicsData::new(&model);
//! let mut control = ComputedTorque::critically_damped(&model, 20.0).unwrap();
//! let reference = Reference::hold(&model, &[0.1, 0.5, 0.4, 0.3]).unwrap();
//! let mut sim = Simulator::new(model.clone(), IntegratorKind::Rk4, 1e-3).unwrap();
//! sim.try_run(1.0, |t, q, qd, tau| {
//!     control.torque(&model, &mut data, &State::new(t, q, qd), &reference, tau)
//! })
//! .unwrap();
//! assert!((sim.q()[1] - 0.5).abs() < 1e-4);
//! ```

#![warn(missing_docs)]

mod cartesian_impedance;
mod computed_torque;
mod controller;
pub mod current_feedback;
mod emg_force;
mod error;
pub mod glove;
pub mod grasp;
mod grasp_directions;
mod hybrid;
mod hybrid_pipeline;
mod model_gains;
pub mod model_variants;
mod null_space;
mod operational_space_control;
mod pid;
mod pid_core;
mod rbf_adaptive;
mod reference;
mod tip_forces;
pub mod trajectory;

pub use cartesian_impedance::{CartesianImpedance, CartesianImpedanceConfig};
pub use computed_torque::ComputedTorque;
pub use controller::{Controller, State};
pub use emg_force::{EmgForceEstimator, ForceCalibration};
pub use error::{ControlError, Result};
pub use grasp::{distribute_forces, grasp_quality, Contact, GraspQuality, GraspQualityOptions};
pub use grasp_directions::GraspDirections;
pub use hand_check::{InputError, InputErrorSource};
pub use hybrid::HybridPostureForce;
pub use hybrid_pipeline::HybridPipeline;
pub use model_gains::{
    model_pd_gains, GainDesign, ModelGains, DEFAULT_BANDWIDTH, DEFAULT_DAMPING_RATIO,
};
pub use null_space::NULL_SPACE_REGULARISATION;
pub use operational_space_control::{OperationalSpaceConfig, OperationalSpaceControl};
pub use pid::{Pid, PidConfig};
pub use rbf_adaptive::{
    RbfAdaptive, RbfAdaptiveConfig, RbfBasisConfig, RbfFingerGains, RobustTerm,
};
pub use reference::{Reference, TipReference};
pub use tip_forces::{add_transpose_force, TipForceMap};

/// The examples of the crate's README, compiled and run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
