//! The error type of `hand-fmu`.

use hand_check::InputError;
use hand_control::ControlError;
use hand_dynamics::DynamicsError;
use hand_kinematics::KinematicsError;
use thiserror::Error;

use crate::engine::Mode;

/// Everything that can go wrong in an FMU instance or while packaging one;
/// every variant names the offending item. The ABI layers log the message
/// and return an error status. A bad argument or value is always
/// [`FmuError::Input`], also when the dynamics or a controller found it.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum FmuError {
    /// A function called in a mode the FMI state machine does not allow.
    #[error("{function} is not allowed in mode {mode:?}")]
    CallOrder {
        /// The FMI function (without prefix), e.g. `DoStep`.
        function: &'static str,
        /// The mode the instance was in.
        mode: Mode,
    },
    /// A value reference the variable table does not hold (or of another type).
    #[error("unknown value reference {0} (of this type)")]
    UnknownValueReference(u32),
    /// A bad value or argument: a length mismatch, a value that is not
    /// finite or an invalid parameter (its `source()`).
    #[error("{0}")]
    Input(#[from] InputError),
    /// The packaged model or its resources cannot be used (a bad URI, a
    /// library that is not found, an invalid packaged model).
    #[error("resource `{path}`: {message}")]
    Resource {
        /// File or URI.
        path: String,
        /// What failed.
        message: String,
    },
    /// A file of the FMU or of its resources could not be read, written,
    /// archived or parsed.
    #[error("resource `{path}`: {source}")]
    ResourceAccess {
        /// The file (or `fmu archive`, `model.json`).
        path: String,
        /// The I/O, zip or JSON error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A function this FMU does not implement.
    #[error("{0} is not supported by this FMU")]
    Unsupported(&'static str),
    /// The dynamics failed (singular mass matrix, …); never its `Input`
    /// variant, which becomes [`FmuError::Input`].
    #[error(transparent)]
    Dynamics(DynamicsError),
    /// The controller failed (an infeasible law); never its `Input`,
    /// `Kinematics` or `Dynamics` variant, which become [`FmuError::Input`]
    /// and [`FmuError::Dynamics`].
    #[error("controller: {0}")]
    Control(#[source] ControlError),
}

impl From<DynamicsError> for FmuError {
    /// A bad argument stays a [`FmuError::Input`]; any other error is
    /// wrapped.
    fn from(e: DynamicsError) -> Self {
        match e {
            DynamicsError::Input(input) => Self::Input(input),
            other => Self::Dynamics(other),
        }
    }
}

impl From<KinematicsError> for FmuError {
    /// Through [`DynamicsError`]: a bad argument stays a
    /// [`FmuError::Input`].
    fn from(e: KinematicsError) -> Self {
        Self::from(DynamicsError::from(e))
    }
}

impl From<ControlError> for FmuError {
    /// A bad argument stays a [`FmuError::Input`], a model or dynamics
    /// error a [`FmuError::Dynamics`].
    fn from(e: ControlError) -> Self {
        match e {
            ControlError::Input(input) => Self::Input(input),
            ControlError::Kinematics(k) => Self::from(k),
            ControlError::Dynamics(d) => Self::from(d),
            other => Self::Control(other),
        }
    }
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, FmuError>;

pub(crate) use hand_check::invalid;
