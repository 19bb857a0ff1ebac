//! The error type of `hand-fmu`.

use hand_dynamics::DynamicsError;
use hand_kinematics::KinematicsError;
use thiserror::Error;

use crate::engine::Mode;

/// Everything that can go wrong in an FMU instance or while packaging one;
/// every variant names the offending item. The ABI layers log the message
/// and return an error status.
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
    /// A bad value or argument.
    #[error("{what}: {reason}")]
    Invalid {
        /// The offending variable or argument.
        what: String,
        /// Why it is rejected.
        reason: String,
    },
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
    /// The dynamics failed (singular mass matrix, bad state, …).
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
}

impl From<KinematicsError> for FmuError {
    fn from(e: KinematicsError) -> Self {
        FmuError::Dynamics(DynamicsError::Kinematics(e))
    }
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, FmuError>;

/// The error "`what`: `reason`".
pub(crate) fn invalid(what: impl Into<String>, reason: impl Into<String>) -> FmuError {
    FmuError::Invalid {
        what: what.into(),
        reason: reason.into(),
    }
}
