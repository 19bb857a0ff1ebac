//! `--integrator implicit|rk4|euler` of `simulate` and `fmu build`.

use clap::ValueEnum;
use hand_dynamics::IntegratorKind;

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
