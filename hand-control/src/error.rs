//! The error type of `hand-control`.

use hand_check::InputError;
use hand_dynamics::DynamicsError;
use hand_kinematics::KinematicsError;
use thiserror::Error;

pub(crate) use hand_check::{
    check_len, check_non_negative, check_non_negative_entries, check_positive, check_slice, invalid,
};

/// Everything that can go wrong when building or running a controller, a
/// trajectory or a grasp analysis; each variant names the offending item. A
/// bad argument is always [`ControlError::Input`], also when hand-kinematics
/// or hand-dynamics found it.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ControlError {
    /// A bad argument: a length mismatch, a value that is not finite or an
    /// invalid parameter such as a gain (its `source()`).
    #[error("{0}")]
    Input(#[from] InputError),
    /// A model error from hand-kinematics (unknown frame, …); never its
    /// `Input` variant, which becomes [`ControlError::Input`].
    #[error(transparent)]
    Kinematics(KinematicsError),
    /// A dynamics algorithm failed (singular matrix, unsupported model);
    /// never its `Input` variant, which becomes [`ControlError::Input`].
    #[error(transparent)]
    Dynamics(DynamicsError),
    /// A numerical problem has no solution (singular matrix, infeasible
    /// program).
    #[error("{0}")]
    Infeasible(String),
}

impl From<KinematicsError> for ControlError {
    /// A bad argument stays a [`ControlError::Input`]; any other error is
    /// wrapped.
    fn from(e: KinematicsError) -> Self {
        match e {
            KinematicsError::Input(input) => Self::Input(input),
            other => Self::Kinematics(other),
        }
    }
}

impl From<DynamicsError> for ControlError {
    /// A bad argument stays a [`ControlError::Input`]; a wrapped
    /// hand-kinematics error becomes [`ControlError::Kinematics`].
    fn from(e: DynamicsError) -> Self {
        match e {
            DynamicsError::Input(input) => Self::Input(input),
            DynamicsError::Kinematics(k) => Self::from(k),
            other => Self::Dynamics(other),
        }
    }
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, ControlError>;
