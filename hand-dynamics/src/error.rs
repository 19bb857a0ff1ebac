//! The error type of `hand-dynamics`.

use hand_check::InputError;
use hand_kinematics::KinematicsError;
use thiserror::Error;

/// Everything that can go wrong in the dynamics; each variant names the
/// offending item. A bad argument is always [`DynamicsError::Input`], also
/// when hand-kinematics found it.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// A bad argument: a length mismatch, a value that is not finite or an
    /// invalid parameter (its `source()`).
    #[error("{0}")]
    Input(#[from] InputError),
    /// A model error from hand-kinematics (unknown frame, unsupported
    /// query, …); never its `Input` variant, which becomes
    /// [`DynamicsError::Input`].
    #[error(transparent)]
    Kinematics(KinematicsError),
    /// A matrix that must be invertible is not (M, J, D of ABA).
    #[error("{0} is singular or not positive definite")]
    Singular(String),
    /// The algorithm does not apply to this model.
    #[error("{0}")]
    Unsupported(String),
    /// An iteration stopped at its pass limit before its conditions held
    /// (what it was solving, and where).
    #[error("{0} did not converge")]
    NotConverged(String),
}

impl From<KinematicsError> for DynamicsError {
    /// A bad argument stays a [`DynamicsError::Input`]; any other error is
    /// wrapped.
    fn from(e: KinematicsError) -> Self {
        match e {
            KinematicsError::Input(input) => Self::Input(input),
            other => Self::Kinematics(other),
        }
    }
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, DynamicsError>;

/// Checks that a joint-space vector has length nq and is finite. The test
/// that passes is inlined into the caller (a length compare and one finite
/// test per entry); only a failure calls `Model::check_configuration`, which
/// names the offending entry.
#[inline(always)]
pub(crate) fn check_vector(model: &hand_kinematics::Model, what: &str, v: &[f64]) -> Result<()> {
    if v.len() == model.nq() && v.iter().all(|x| x.is_finite()) {
        return Ok(());
    }
    report_bad_vector(model, what, v)
}

#[cold]
#[inline(never)]
fn report_bad_vector(model: &hand_kinematics::Model, what: &str, v: &[f64]) -> Result<()> {
    model
        .check_configuration(what, v)
        .map_err(DynamicsError::from)
}
