//! FMI 2.0 and 3.0 co-simulation and model-exchange export of dexhand
//! models.
//!
//! One shared library (`libhand_fmu.so`, packaged as `hand_fmu.so`) serves
//! every hand: at instantiation it reads the packaged [`Package`] (a
//! [`Model`] and its [`Settings`]) from the FMU's `resources/model.json`.
//! A version-neutral [`engine`] (variable table, state machine, fixed-step
//! integration of M q̈ + C q̇ + G = τ + Jᵀ F_ext + τ_p (implicit in the
//! velocity by default, RK4 or semi-implicit Euler on request), controllers,
//! FMU state) sits under two thin C ABI layers, [`fmi2`] and [`fmi3`],
//! which share their version-neutral half (instance wrapper, arrays, FMU
//! states) in a private `abi` module; [`model_description`] generates
//! `modelDescription.xml` from the same variable table (GUID /
//! instantiation token = a hash of the XML) and [`package::build_fmu`]
//! writes the reproducible `.fmu` archive.
//!
//! Model exchange ([`Interface`]; [`engine::continuous`]) gives the
//! importer the continuous states x = (q, q̇), ẋ = (q̇, q̈) from the same
//! forward dynamics with joint stops and the same controller code as
//! co-simulation, the joint stops as state events with an inelastic impact
//! in the event update, and directional derivatives of ẋ (analytic
//! dynamics, `hand_dynamics::forward_dynamics_derivatives`).
//!
//! `dexhand fmu build MODEL --fmi 2|3 --controller none|pd|computed-torque
//! [--interface co-simulation|model-exchange|both] -o X.fmu` (the CLI)
//! builds an FMU; the binary `dexhand-fmu-reference`
//! writes the Rust `Simulator` trajectory an FMU must reproduce
//! (`scripts/fmu/check_fmus.sh` compares them).
//!
//! The engine runs without the C ABI, as an importer would drive it:
//!
//! ```
//! use hand_fmu::{Controller, Instance, Package, Settings};
//! let model = hand_kinematics::builtin::seed_finger()?;
//! let package = Package::new(model, Settings::for_controller(Controller::None))?;
//! let mut fmu = Instance::new(package)?;
//! fmu.enter_initialization_mode()?;
//! fmu.exit_initialization_mode()?;
//! fmu.do_step(0.0, 0.01)?;
//! let time = fmu.table().by_name("time").map(|v| v.value_reference);
//! let mut t = [0.0];
//! fmu.get_real(&[time.unwrap()], &mut t)?;
//! assert!((t[0] - 0.01).abs() < 1e-12);
//! # Ok::<(), hand_fmu::FmuError>(())
//! ```

#![warn(missing_docs)]

mod abi;
pub mod engine;
mod error;
pub mod fmi2;
pub mod fmi3;
mod fnv;
pub mod log_categories;
pub mod model_description;
pub mod package;
#[cfg(test)]
mod panic_tests;
pub mod resources;
mod settings;

pub use engine::{FmuState, Instance, Mode, VariableTable};
pub use error::{FmuError, Result};
pub use hand_check::{InputError, InputErrorSource};
pub use hand_kinematics::Model;
pub use model_description::FmiVersion;
pub use settings::{Controller, Gains, Interface, Package, Settings, EXPLICIT_DEFAULT_STEP};

/// The examples of the crate's README, compiled and run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
