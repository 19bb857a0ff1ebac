//! A fixed-step simulation of the hand under constant joint torques and/or
//! a `hand_control` law tracking a target posture ([`run_simulation`], the
//! run of `dexhand simulate`).
//!
//! The torque at time t is τ = τ_const + the law of
//! [`SimulationConfig::law`] tracking [`SimulationConfig::target`] (PD by
//! default: K_p (q_ref − q) − K_d q̇, + G(q) with gravity compensation),
//! held over each step of [`hand_dynamics::Simulator`]. Without explicit
//! gains the PD / PID gains come from the model (`hand_control::model_pd_gains`
//! at ω_n = [`SimulationConfig::omega`], ζ = 1).
//!
//! The default integrator is implicit in the velocity
//! ([`hand_dynamics::IntegratorKind::ImplicitVelocity`]): joint damping, and
//! the PD gains of the pd / pid laws passed to it as its linear feedback,
//! are integrated implicitly. With an explicit scheme the step is checked
//! against [`hand_dynamics::stable_step`] at the initial posture; a step
//! above that bound h* is split into k = ⌈dt / h*⌉ sub-steps (the
//! controller runs at every sub-step, the trajectory is recorded every dt)
//! and the report says so ([`StepSplit`]).
//!
//! With [`SimulationConfig::min_jerk`] the reference follows a
//! rest-to-rest minimum-jerk path to the target, and the report gives each
//! fingertip's RMSE against the forward kinematics of the path
//! ([`fingertip_rmse`], paper 001's accuracy figure).

mod config;
mod controlled_torque;
mod fingertip_rmse;
mod gains;
mod report;
mod report_text;
mod run;
mod step_split;

pub use config::{SimulationConfig, SimulationLaw};
pub use fingertip_rmse::fingertip_rmse;
pub use report::{CoordinateState, DefaultGains, FingertipRmse, SimulationReport, SimulationRun};
pub use run::run_simulation;
pub use step_split::StepSplit;
