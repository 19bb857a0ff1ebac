//! The error type of `hand-sim`.

use hand_check::InputError;
use hand_control::ControlError;
use hand_dynamics::DynamicsError;
use hand_kinematics::{KinematicsError, Model};
use thiserror::Error;

/// Everything that can go wrong building a scene; each variant names the
/// offending item. A bad argument is always [`SimError::Input`], also when
/// hand-kinematics, hand-dynamics or hand-control found it, so a length
/// mismatch is matched as `SimError::Input(InputError::LengthMismatch { .. })`
/// from any of them.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SimError {
    /// A bad argument: a length mismatch, a value that is not finite or an
    /// invalid parameter (its `source()`).
    #[error("{0}")]
    Input(#[from] InputError),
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
    /// The hand's kinematic model refused a call (a frame, a model the
    /// call does not support): the hand named, the kinematics error as the
    /// source; never its `Input` variant, which becomes [`SimError::Input`].
    #[error("hand `{hand}`: {source}")]
    Kinematics {
        /// The model's name.
        hand: String,
        /// What hand-kinematics reported.
        #[source]
        source: KinematicsError,
    },
    /// A dynamics algorithm or actuator refused a step (`what`: the part of
    /// the simulation), its error as the source; never its `Input` variant.
    #[error("{what}: {source}")]
    Dynamics {
        /// The part of the simulation (`current-feedback finger `index``).
        what: String,
        /// What hand-dynamics reported.
        #[source]
        source: DynamicsError,
    },
    /// A control law, a trajectory or a grasp-quality measure refused its
    /// configuration or a step (`what`: the grasp controller, the palm
    /// path, …), its error as the source; never its `Input` variant.
    #[error("{what}: {source}")]
    Control {
        /// The part of the simulation.
        what: String,
        /// What hand-control reported.
        #[source]
        source: ControlError,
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

/// A kinematics error of `model` as the hand's error, the source kept; a
/// bad argument as [`SimError::Input`].
pub(crate) fn kinematics(model: &Model, e: KinematicsError) -> SimError {
    match e {
        KinematicsError::Input(input) => SimError::Input(input),
        source => SimError::Kinematics {
            hand: model.name.clone(),
            source,
        },
    }
}

/// A control error of the grasp's controller, the source kept; a bad
/// argument as [`SimError::Input`].
pub(crate) fn control(e: ControlError) -> SimError {
    control_in("grasp controller")(e)
}

/// Maps a control error of `what` (the palm path, …) to a [`SimError`],
/// the source kept; a bad argument as [`SimError::Input`].
pub(crate) fn control_in(what: impl Into<String>) -> impl FnOnce(ControlError) -> SimError {
    move |e| match e {
        ControlError::Input(input) => SimError::Input(input),
        source => SimError::Control {
            what: what.into(),
            source,
        },
    }
}

/// A hand model that cannot be simulated: its part `what` and why.
pub(crate) fn invalid_hand(model: &Model, what: &str, reason: String) -> SimError {
    SimError::InvalidHand {
        hand: model.name.clone(),
        what: what.into(),
        reason,
    }
}
