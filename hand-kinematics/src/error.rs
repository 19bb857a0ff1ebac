//! The error type of `hand-kinematics`.

use thiserror::Error;

/// Everything that can go wrong when building a hand model or running a
/// kinematic algorithm on user input. Every variant names the offending item.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum KinematicsError {
    /// A vector or matrix argument has the wrong size.
    #[error("{what} has length {got}, expected {expected}")]
    DimensionMismatch {
        what: String,
        expected: usize,
        got: usize,
    },
    /// An input contains NaN or an infinity.
    #[error("{what} is not finite (entry {index} = {value})")]
    NonFinite {
        what: String,
        index: usize,
        value: f64,
    },
    /// A numeric parameter is outside its admissible range.
    #[error("{what} is invalid: {reason}")]
    InvalidParameter { what: String, reason: String },
    /// A joint name that the model does not have.
    #[error("unknown joint `{0}`")]
    UnknownJoint(String),
    /// A frame name that the model does not have.
    #[error("unknown frame `{0}`")]
    UnknownFrame(String),
    /// A frame index past the end of the model's frames.
    #[error("frame index {index} out of range (the model has {count} frames)")]
    FrameIndexOutOfRange { index: usize, count: usize },
    /// Two items share a name that must be unique.
    #[error("duplicate {kind} name `{name}`")]
    DuplicateName { kind: &'static str, name: String },
    /// A URDF joint names a parent link that does not exist.
    #[error("joint `{joint}` names unknown parent link `{link}`")]
    UnknownParentLink { joint: String, link: String },
    /// A URDF joint names a child link that does not exist.
    #[error("joint `{joint}` names unknown child link `{link}`")]
    UnknownChildLink { joint: String, link: String },
    /// The links of a URDF do not form a tree.
    #[error("the kinematic graph is not a tree: {0}")]
    NotATree(String),
    /// A link is reached again while walking from the root.
    #[error("kinematic cycle through link `{0}`")]
    Cycle(String),
    /// A coupling (mimic) names a leader joint that does not exist.
    #[error("joint `{joint}` mimics missing joint `{leader}`")]
    MimicOfMissingJoint { joint: String, leader: String },
    /// A coupling chain refers back to itself.
    #[error("joint `{0}` is part of a circular mimic chain")]
    CircularMimic(String),
    /// A D-H table or hand file names a unit we do not know.
    #[error("{item}: unknown {quantity} unit `{unit}` (expected one of {expected})")]
    BadUnit {
        item: String,
        quantity: &'static str,
        unit: String,
        expected: &'static str,
    },
    /// A file could not be parsed.
    #[error("cannot parse {source_name}: {message}")]
    Parse {
        source_name: String,
        message: String,
    },
    /// A file could not be read.
    #[error("cannot read {path}: {message}")]
    Io { path: String, message: String },
    /// A model name that is neither built in nor a readable file.
    #[error(
        "unknown model `{name}`: not a built-in model ({builtins}) nor a .urdf/.toml/.json file"
    )]
    UnknownModel { name: String, builtins: String },
    /// A collision or kinematics query about something the model lacks.
    #[error("{0}")]
    Unsupported(String),
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, KinematicsError>;

/// Checks that every entry of `values` is finite.
pub fn check_finite(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(KinematicsError::NonFinite {
            what: what.to_string(),
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// Checks that `got == expected` for an argument called `what`.
pub fn check_len(what: &str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(KinematicsError::DimensionMismatch {
            what: what.to_string(),
            expected,
            got,
        })
    }
}
