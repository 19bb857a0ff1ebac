//! The error type of `hand-dynamics`.

use hand_kinematics::KinematicsError;
use thiserror::Error;

/// Everything that can go wrong in the dynamics; each variant names the
/// offending item.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// Bad kinematic input (q length, NaN, frame index, …).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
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
