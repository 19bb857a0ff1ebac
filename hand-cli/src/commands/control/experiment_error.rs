//! The errors of `hand_experiments` as the CLI reports them: each named by
//! the argument its configuration field comes from.

use hand_experiments::{ExperimentError, InputError};

use crate::error::CliError;

/// `e` as a [`CliError`], its configuration field renamed by `argument`
/// (a field without an argument, a stage of the run, keeps its name).
pub fn experiment_error(
    e: ExperimentError,
    argument: fn(&'static str) -> &'static str,
) -> CliError {
    let name = argument(e.input());
    match e {
        ExperimentError::Input { source, .. } => CliError::argument(
            name,
            match source {
                InputError::InvalidParameter { reason, .. } => reason,
                other => other.to_string(),
            },
        ),
        ExperimentError::Read {
            what, path, source, ..
        } => CliError::Read {
            what: format!("{what} ({name})"),
            path: path.display().to_string(),
            source: source.into(),
        },
        ExperimentError::Nn { path, source, .. } => CliError::argument(
            name,
            match path {
                Some(p) => format!("`{}`: {source}", p.display()),
                None => source.to_string(),
            },
        ),
        ExperimentError::Control { source, .. } => CliError::control(name, source),
        ExperimentError::Dynamics { source, .. } => CliError::dynamics(name, source),
        ExperimentError::Kinematics { source, .. } => CliError::Kinematics(source),
        other => CliError::argument(name, other.to_string()),
    }
}
