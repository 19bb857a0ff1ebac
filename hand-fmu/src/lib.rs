//! FMI 2.0 co-simulation export of dexhand models.
//!
//! One shared library serves every hand: at instantiation it reads the
//! packaged [`Package`] (a [`Model`] and its [`Settings`]) from the FMU's
//! `resources/model.json`. A version-neutral [`engine`] (variable table,
//! state machine, fixed-step RK4 integration, FMU state) sits under the C
//! ABI layer [`fmi2`]; [`model_description`] generates
//! `modelDescription.xml` from the same variable table and
//! [`package::build_fmu`] writes the `.fmu` archive.

pub mod engine;
pub mod error;
pub mod fmi2;
pub mod fmi3;
pub mod model_description;
pub mod package;
pub mod resources;
pub mod settings;

pub use engine::{FmuState, Instance, Mode, VariableTable};
pub use error::{FmuError, Result};
pub use hand_kinematics::Model;
pub use settings::{Controller, Package, Settings};
