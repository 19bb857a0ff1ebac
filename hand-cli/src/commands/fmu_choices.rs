//! The choices of `dexhand fmu build`: the controller around the plant and
//! the FMI interfaces, as `hand_fmu`'s types.

use clap::ValueEnum;
use hand_fmu::{Controller, Interface};

/// The controller the FMU runs around the plant (`hand_fmu::Controller`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ControllerArg {
    /// Inputs are joint torques τ (N·m).
    None,
    /// Inputs are set-points q_ref and fingertip force set-points F_d:
    /// τ = kp (q_ref − q) − kd q̇ + Σ Jᵀ F_d.
    Pd,
    /// Computed torque: inputs q_ref, q̇_ref, q̈_ref and F_d;
    /// τ = M(q) (q̈_ref + kp (q_ref − q) + kd (q̇_ref − q̇)) + C q̇ + G + Σ Jᵀ F_d.
    ComputedTorque,
}

/// The FMI interfaces the FMU offers (`hand_fmu::Interface`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum InterfaceArg {
    /// Co-simulation: the FMU integrates itself.
    CoSimulation,
    /// Model exchange: the importer integrates x = (q, q̇); joint stops are
    /// state events.
    ModelExchange,
    /// Both interfaces in one FMU.
    Both,
}

impl From<ControllerArg> for Controller {
    fn from(arg: ControllerArg) -> Self {
        match arg {
            ControllerArg::None => Controller::None,
            ControllerArg::Pd => Controller::Pd,
            ControllerArg::ComputedTorque => Controller::ComputedTorque,
        }
    }
}

impl From<InterfaceArg> for Interface {
    fn from(arg: InterfaceArg) -> Self {
        match arg {
            InterfaceArg::CoSimulation => Interface::CoSimulation,
            InterfaceArg::ModelExchange => Interface::ModelExchange,
            InterfaceArg::Both => Interface::Both,
        }
    }
}
