//! The error type of `hand-kinematics` (a bad argument is a
//! [`hand_check::InputError`]).

use hand_check::InputError;
use thiserror::Error;

/// Everything that can go wrong when building a hand model or running a
/// kinematic algorithm on user input. Every variant names the offending item.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// A bad argument: a length mismatch, a value that is not finite or an
    /// invalid parameter (its `source()`).
    #[error("{0}")]
    Input(#[from] InputError),
    /// A joint name that the model does not have.
    #[error("unknown joint `{0}`")]
    UnknownJoint(String),
    /// A frame name that the model does not have.
    #[error("unknown frame `{0}`")]
    UnknownFrame(String),
    /// A frame index past the end of the model's frames.
    #[error("frame index {index} out of range (the model has {count} frames)")]
    FrameIndexOutOfRange {
        /// The index asked for.
        index: usize,
        /// The number of frames of the model.
        count: usize,
    },
    /// Two items share a name that must be unique.
    #[error("duplicate {kind} name `{name}`")]
    DuplicateName {
        /// What is named (`joint`, `frame`, …).
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// A URDF joint names a parent link that does not exist.
    #[error("joint `{joint}` names unknown parent link `{link}`")]
    UnknownParentLink {
        /// The joint.
        joint: String,
        /// The link it names.
        link: String,
    },
    /// A URDF joint names a child link that does not exist.
    #[error("joint `{joint}` names unknown child link `{link}`")]
    UnknownChildLink {
        /// The joint.
        joint: String,
        /// The link it names.
        link: String,
    },
    /// The links of a URDF do not form a tree.
    #[error("the kinematic graph is not a tree: {0}")]
    NotATree(String),
    /// A link is reached again while walking from the root.
    #[error("kinematic cycle through link `{0}`")]
    Cycle(String),
    /// A coupling (mimic) names a leader joint that does not exist.
    #[error("joint `{joint}` mimics missing joint `{leader}`")]
    MimicOfMissingJoint {
        /// The coupled joint.
        joint: String,
        /// The leader it names.
        leader: String,
    },
    /// A coupling chain refers back to itself.
    #[error("joint `{0}` is part of a circular mimic chain")]
    CircularMimic(String),
    /// A D-H table or hand file names a unit we do not know.
    #[error("{item}: unknown {quantity} unit `{unit}` (expected one of {expected})")]
    BadUnit {
        /// The entry carrying the unit.
        item: String,
        /// The quantity (`length`, `angle`).
        quantity: &'static str,
        /// The unit written.
        unit: String,
        /// The units accepted.
        expected: &'static str,
    },
    /// Text that our own readers (OBJ and STL meshes, hand-file
    /// quantities, trajectories) reject.
    #[error("cannot parse {source_name}: {message}")]
    Parse {
        /// The file or entry parsed.
        source_name: String,
        /// What is wrong with it (with the line where there is one).
        message: String,
    },
    /// Text that a third-party parser rejects: TOML or JSON of a hand file,
    /// URDF XML, JSON of a trajectory.
    #[error("cannot parse {source_name}: {source}")]
    Syntax {
        /// The file or text parsed.
        source_name: String,
        /// The parser's error (with line and column where it gives them).
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A file could not be read or written.
    #[error("cannot access {what} `{path}`: {source}")]
    Io {
        /// What the file is (a URDF file, the mesh of a link, …).
        what: String,
        /// Its path (or name, for a mesh that is not found).
        path: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A model name that is neither built in nor a readable file.
    #[error(
        "unknown model `{name}`: not a built-in model ({builtins}) nor a .urdf/.toml/.json file"
    )]
    UnknownModel {
        /// The name asked for.
        name: String,
        /// The built-in models, comma-separated.
        builtins: String,
    },
    /// A collision or kinematics query about something the model lacks.
    #[error("{0}")]
    Unsupported(String),
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, KinematicsError>;

pub(crate) use hand_check::{check_finite, check_len};
