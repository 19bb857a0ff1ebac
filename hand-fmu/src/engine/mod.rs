//! The version-neutral FMU engine: variable table, state machine, stepping
//! and FMU state, without any FMI type. The ABI layers ([`crate::fmi2`])
//! translate C calls into these.

mod actuation;
pub mod continuous;
pub mod dependencies;
mod directional;
pub mod instance;
pub mod mode;
pub mod start_posture;
pub mod state;
pub mod variables;

pub use continuous::EventUpdate;
pub use dependencies::direct_dependencies;
pub use instance::Instance;
pub use mode::Mode;
pub use start_posture::start_posture;
pub use state::FmuState;
pub use variables::{Causality, Quantity, Variability, Variable, VariableTable, UNITS};

#[cfg(test)]
mod tests;
