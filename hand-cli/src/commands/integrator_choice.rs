//! `--integrator implicit|rk4|euler` of `simulate` and `fmu build`, and the
//! sub-steps an explicit scheme needs to stay below
//! [`hand_dynamics::stable_step`].

use clap::ValueEnum;
use hand_dynamics::IntegratorKind;
use hand_kinematics::Model;

use crate::error::{CliError, CliResult};

/// The integrator chosen on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IntegratorChoice {
    /// Implicit in the velocity for damping and PD feedback (first order,
    /// stable for stiff light hands).
    Implicit,
    /// Classical fourth-order Runge–Kutta.
    Rk4,
    /// Semi-implicit (symplectic) Euler.
    Euler,
}

impl From<IntegratorChoice> for IntegratorKind {
    fn from(choice: IntegratorChoice) -> Self {
        match choice {
            IntegratorChoice::Implicit => IntegratorKind::ImplicitVelocity,
            IntegratorChoice::Rk4 => IntegratorKind::Rk4,
            IntegratorChoice::Euler => IntegratorKind::SemiImplicitEuler,
        }
    }
}

pub use hand_dynamics::StepCheck;

/// [`hand_dynamics::check_explicit_step`] with its error (more than
/// [`hand_dynamics::MAX_SUBSTEPS`] sub-steps needed) naming `option` and
/// saying to use `--integrator implicit`.
pub fn check_explicit_step(
    model: &Model,
    q0: &[f64],
    law: hand_dynamics::HeldLaw<'_>,
    kind: IntegratorKind,
    dt: f64,
    option: &str,
) -> CliResult<StepCheck> {
    hand_dynamics::check_explicit_step(model, q0, law, kind, dt)
        .map_err(|e| CliError::argument(option, format!("{e} (--integrator implicit)")))
}
