//! The error type of `hand-view` (a file that cannot be read is a
//! [`KinematicsError::Io`]).

use hand_check::InputError;
use hand_kinematics::KinematicsError;
use thiserror::Error;

/// Everything building a view can fail with; every variant names its item.
/// A bad argument is always [`ViewError::Input`], also when hand-kinematics
/// found it.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ViewError {
    /// A bad argument (a run sample, a shape, an option): a length mismatch,
    /// a value that is not finite or an invalid parameter (its `source()`).
    #[error("{0}")]
    Input(#[from] InputError),
    /// A model or collision error from `hand-kinematics`; never its `Input`
    /// variant, which becomes [`ViewError::Input`].
    #[error(transparent)]
    Kinematics(KinematicsError),
    /// A file or scene the page cannot embed (a three.js file whose hash is
    /// not the pinned one, a scene that does not serialise).
    #[error("{what}: {reason}")]
    Unusable {
        /// The item, such as the three.js file.
        what: String,
        /// Why it cannot be used.
        reason: String,
    },
}

impl From<KinematicsError> for ViewError {
    /// A bad argument stays a [`ViewError::Input`]; any other error is
    /// wrapped.
    fn from(e: KinematicsError) -> Self {
        match e {
            KinematicsError::Input(input) => Self::Input(input),
            other => Self::Kinematics(other),
        }
    }
}

/// `Result` with [`ViewError`].
pub type Result<T> = std::result::Result<T, ViewError>;
