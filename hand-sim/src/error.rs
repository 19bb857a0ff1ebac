//! The error type of `hand-sim`.

use hand_kinematics::Model;
use thiserror::Error;

/// Everything that can go wrong building a scene; each variant names the
/// offending item.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SimError {
    /// An object specification that cannot be read (the text and why).
    #[error("object `{spec}`: {reason}")]
    ObjectSpec {
        /// The specification as given.
        spec: String,
        /// What is wrong with it.
        reason: String,
    },
    /// An object parameter out of its range (which, and why).
    #[error("object `{object}`: {what} {reason}")]
    InvalidObject {
        /// The object's name.
        object: String,
        /// The parameter.
        what: String,
        /// Why it is refused.
        reason: String,
    },
    /// A hand model that cannot be simulated (which part, and why).
    #[error("hand `{hand}`: {what} {reason}")]
    InvalidHand {
        /// The model's name.
        hand: String,
        /// The part of the model.
        what: String,
        /// Why it is refused.
        reason: String,
    },
    /// The hand's kinematic model refused a call (a posture, a frame): the
    /// hand named, the kinematics error as the source.
    #[error("hand `{hand}`: {source}")]
    Kinematics {
        /// The model's name.
        hand: String,
        /// What hand-kinematics reported.
        #[source]
        source: hand_kinematics::KinematicsError,
    },
    /// The grasp's controller refused its configuration or a step: the
    /// control error as the source.
    #[error("grasp controller: {source}")]
    Control {
        /// What hand-control reported.
        #[source]
        source: hand_control::ControlError,
    },
    /// A grasp trial that cannot run (which setting, and why).
    #[error("grasp: {what} {reason}")]
    InvalidGrasp {
        /// The setting.
        what: String,
        /// Why it is refused.
        reason: String,
    },
    /// The grasp planner found no force-closure grasp.
    #[error(
        "no grasp found of object `{object}` by hand `{hand}`: none of {candidates} candidates is force closure ({closed} closed onto 3 contacts or more); best ε = {best_epsilon:.3e}"
    )]
    NoGrasp {
        /// The object's name.
        object: String,
        /// The hand model's name.
        hand: String,
        /// Candidates proposed.
        candidates: usize,
        /// Candidates that closed onto three contacts or more.
        closed: usize,
        /// The best Ferrari–Canny ε among the scored candidates (0 when
        /// none is force closure).
        best_epsilon: f64,
    },
    /// The simulation blew up: a body's state turned non-finite or too fast.
    #[error("the simulation blew up at t = {time:.4} s: {body}: {reason}")]
    BlewUp {
        /// Simulated time (s).
        time: f64,
        /// The body.
        body: String,
        /// What was out of bounds.
        reason: String,
    },
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, SimError>;

/// A kinematics error of `model` as the hand's error, the source kept.
pub(crate) fn kinematics(model: &Model, e: hand_kinematics::KinematicsError) -> SimError {
    SimError::Kinematics {
        hand: model.name.clone(),
        source: e,
    }
}

/// A control error as the grasp's error, the source kept.
pub(crate) fn control(e: hand_control::ControlError) -> SimError {
    SimError::Control { source: e }
}
