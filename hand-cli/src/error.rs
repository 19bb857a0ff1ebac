//! The error type of the `dexhand` command.
//!
//! Every variant names the offending item (file, argument, state index), so
//! that `main` can print `error: <message>` and exit non-zero without a panic.

use hand_control::ControlError;
use hand_dynamics::DynamicsError;
use hand_kinematics::KinematicsError;
use hand_view::ViewError;
use thiserror::Error;

/// Everything a `dexhand` subcommand can fail with.
#[derive(Debug, Error)]
pub enum CliError {
    /// A model or algorithm error from `hand-kinematics` (already names its item).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// A simulation that cannot be built or run (`hand-sim`; names its item).
    #[error(transparent)]
    Sim(#[from] hand_sim::SimError),
    /// A view that cannot be built (`hand-view`; names its item).
    #[error(transparent)]
    View(#[from] ViewError),
    /// A kinematics error about one entry of a list (a state, a posture).
    #[error("{item}: {source}")]
    Item {
        /// The entry, such as `state 3`.
        item: String,
        /// What went wrong with it.
        source: KinematicsError,
    },
    /// A dynamics error about one item (a state, a simulation).
    #[error("{item}: {source}")]
    Dynamics {
        /// The item, such as `state 3` or `simulation`.
        item: String,
        /// What went wrong with it.
        source: DynamicsError,
    },
    /// A controller error about one item (a gain, a simulation).
    #[error("{item}: {source}")]
    Control {
        /// The item, such as `--kp` or `simulation`.
        item: String,
        /// What went wrong with it.
        source: ControlError,
    },
    /// A command-line argument that cannot be used.
    #[error("argument {argument}: {reason}")]
    Argument {
        /// The argument, such as `--q`.
        argument: String,
        /// Why it is rejected.
        reason: String,
    },
    /// A file could not be read.
    #[error("cannot read {what} `{path}`: {source}")]
    Read {
        /// What the file is for (`states file`).
        what: String,
        /// Its path.
        path: String,
        /// The operating system's or the reading library's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A file could not be written.
    #[error("cannot write {what} `{path}`: {source}")]
    Write {
        /// What the file is for (`workspace plot`).
        what: String,
        /// Its path.
        path: String,
        /// The operating system's or encoder's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A file was read but its content is malformed.
    #[error("cannot parse {what} `{path}`: {source}")]
    Parse {
        /// What the file is for.
        what: String,
        /// Its path.
        path: String,
        /// The parser's error (with line and column).
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// Standard output went away (a closed pipe) or failed.
    #[error("cannot write to standard output: {0}")]
    Stdout(#[from] std::io::Error),
}

impl CliError {
    /// An invalid command-line argument.
    pub fn argument(argument: &str, reason: impl Into<String>) -> Self {
        Self::Argument {
            argument: argument.to_string(),
            reason: reason.into(),
        }
    }

    /// A kinematics error about list entry `item`.
    pub fn item(item: impl Into<String>, source: KinematicsError) -> Self {
        Self::Item {
            item: item.into(),
            source,
        }
    }
}

impl From<hand_plot::PlotError> for CliError {
    /// A PNG that cannot be drawn is a file that cannot be written.
    fn from(e: hand_plot::PlotError) -> Self {
        Self::Write {
            what: e.what.to_string(),
            path: e.path.display().to_string(),
            source: e.source,
        }
    }
}

impl CliError {
    /// A dynamics error about `item`.
    pub fn dynamics(item: impl Into<String>, source: DynamicsError) -> Self {
        Self::Dynamics {
            item: item.into(),
            source,
        }
    }

    /// A controller error about `item`.
    pub fn control(item: impl Into<String>, source: ControlError) -> Self {
        Self::Control {
            item: item.into(),
            source,
        }
    }
}

/// Shorthand for results of the command.
pub type CliResult<T> = std::result::Result<T, CliError>;
