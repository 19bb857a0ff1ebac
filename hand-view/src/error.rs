//! The error type of `hand-view` (a file that cannot be read is a
//! [`KinematicsError::Io`]).

use hand_kinematics::KinematicsError;
use thiserror::Error;

/// Everything building a view can fail with; every variant names its item.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ViewError {
    /// A model or collision error from `hand-kinematics`.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// An input that cannot be shown (a run sample, a shape, an option).
    #[error("{what}: {reason}")]
    Invalid {
        /// The item, such as `run sample 12`.
        what: String,
        /// Why it is rejected.
        reason: String,
    },
}

impl ViewError {
    /// An [`ViewError::Invalid`] for `what`.
    pub fn invalid(what: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::Invalid {
            what: what.into(),
            reason: reason.into(),
        }
    }
}

/// `Result` with [`ViewError`].
pub type Result<T> = std::result::Result<T, ViewError>;
