//! The error type of `hand-experiments`.

use std::path::PathBuf;

use hand_check::InputError;
use hand_control::ControlError;
use hand_dynamics::DynamicsError;
use hand_kinematics::KinematicsError;
use hand_nn::NnError;
use thiserror::Error;

/// Everything an experiment can fail with. `input` names the field of the
/// experiment's configuration the error is about (`duration`, `recording`,
/// …) or, for a failure inside the run, the stage (`simulation`,
/// `tip walls`). Every variant keeps the upstream error as its `source()`,
/// so [`input_error`](crate::InputErrorSource::input_error) finds a
/// bad argument whichever crate refused it.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ExperimentError {
    /// A configuration field that cannot be used (`source` names it: an
    /// [`InputError::InvalidParameter`] about `input`).
    #[error("{source}")]
    Input {
        /// The configuration field.
        input: &'static str,
        /// Why it is refused.
        #[source]
        source: InputError,
    },
    /// A file the configuration names could not be read or parsed.
    #[error("cannot read {what} `{}`: {source}", path.display())]
    Read {
        /// The configuration field that names the file.
        input: &'static str,
        /// What the file is for (`EMG recording`).
        what: &'static str,
        /// Its path.
        path: PathBuf,
        /// The reading library's error.
        #[source]
        source: NnError,
    },
    /// An EMG or network step refused its data (`path`: the file the data
    /// came from, if any).
    #[error("{input}: {}{source}", path.as_ref().map_or(String::new(), |p| format!("`{}`: ", p.display())))]
    Nn {
        /// The configuration field or stage.
        input: &'static str,
        /// The file the refused data came from.
        path: Option<PathBuf>,
        /// hand-nn's error.
        #[source]
        source: NnError,
    },
    /// A controller, glove or wall error.
    #[error("{input}: {source}")]
    Control {
        /// The configuration field or stage.
        input: &'static str,
        /// hand-control's error.
        #[source]
        source: ControlError,
    },
    /// A model that cannot be changed as the experiment needs.
    #[error("{source}")]
    Kinematics {
        /// The configuration field or stage.
        input: &'static str,
        /// hand-kinematics' error.
        #[source]
        source: KinematicsError,
    },
    /// A grasp simulation that cannot be built or run.
    #[error("{source}")]
    Sim {
        /// The configuration field or stage.
        input: &'static str,
        /// hand-sim's error (boxed: it is large beside the others).
        #[source]
        source: Box<hand_sim::SimError>,
    },
    /// A simulator error.
    #[error("{input}: {source}")]
    Dynamics {
        /// The configuration field or stage.
        input: &'static str,
        /// hand-dynamics' error.
        #[source]
        source: DynamicsError,
    },
}

impl ExperimentError {
    /// The configuration field or stage the error is about.
    pub fn input(&self) -> &'static str {
        match self {
            Self::Input { input, .. }
            | Self::Read { input, .. }
            | Self::Nn { input, .. }
            | Self::Control { input, .. }
            | Self::Kinematics { input, .. }
            | Self::Sim { input, .. }
            | Self::Dynamics { input, .. } => input,
        }
    }

    /// "`input` is invalid: `reason`".
    pub(crate) fn input_error(input: &'static str, reason: impl Into<String>) -> Self {
        Self::Input {
            input,
            source: hand_check::invalid(input, reason),
        }
    }

    /// Maps a hand-control error to one about `input`.
    pub(crate) fn control(input: &'static str) -> impl Fn(ControlError) -> Self {
        move |source| Self::Control { input, source }
    }

    /// Maps a hand-dynamics error to one about `input`.
    pub(crate) fn dynamics(input: &'static str) -> impl Fn(DynamicsError) -> Self {
        move |source| Self::Dynamics { input, source }
    }

    /// Maps a hand-nn error to one about `input` (data from no file).
    pub(crate) fn nn(input: &'static str) -> impl Fn(NnError) -> Self {
        move |source| Self::Nn {
            input,
            path: None,
            source,
        }
    }

    /// Maps a hand-nn error to one about `input`, on data read from `path`.
    pub(crate) fn nn_in(input: &'static str, path: &std::path::Path) -> impl Fn(NnError) -> Self {
        let path = path.to_path_buf();
        move |source| Self::Nn {
            input,
            path: Some(path.clone()),
            source,
        }
    }
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, ExperimentError>;
