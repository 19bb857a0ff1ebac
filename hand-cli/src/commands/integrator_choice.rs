//! `--integrator implicit|rk4|euler` of `simulate` and `fmu build`, and the
//! sub-steps an explicit scheme needs to stay below
//! [`hand_dynamics::stable_step`].

use clap::ValueEnum;
use hand_dynamics::{stable_step, DynamicsData, IntegratorKind};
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

/// What the stable-step bound says of an explicit step.
#[derive(Debug, Clone, PartialEq)]
pub enum StepCheck {
    /// The step is at or below the bound.
    Stable,
    /// The step `dt` must be split into `substeps` ≥ 2 equal sub-steps to
    /// get below the bound `bound` (s).
    Split {
        /// The stable-step bound h* (s).
        bound: f64,
        /// k = ⌈dt / h*⌉.
        substeps: usize,
    },
    /// No bound could be computed (the reason).
    Unknown(String),
}

/// The stable-step check of an explicit `kind` at step `dt`: the bound h*
/// of [`stable_step`] at the posture `q0` with the PD gains (k_p, k_d)
/// (0, 0 for a passive plant), and k = ⌈dt / h*⌉ sub-steps when dt > h*.
/// Errors naming `option` when more than 10⁷ sub-steps would be needed.
pub fn check_explicit_step(
    model: &Model,
    q0: &[f64],
    (kp, kd): (f64, f64),
    kind: IntegratorKind,
    dt: f64,
    option: &str,
) -> CliResult<StepCheck> {
    let mut data = DynamicsData::new(model);
    match stable_step(model, &mut data, q0, kp, kd, kind) {
        Ok(bound) if dt > bound => {
            let substeps = (dt / bound).ceil();
            if substeps > 1e7 {
                return Err(CliError::argument(
                    option,
                    format!(
                        "{dt} s is {substeps:e} times the stable step {bound:e} s of {}; \
                         use --integrator implicit",
                        kind.label()
                    ),
                ));
            }
            Ok(StepCheck::Split {
                bound,
                substeps: substeps as usize,
            })
        }
        Ok(_) => Ok(StepCheck::Stable),
        Err(e) => Ok(StepCheck::Unknown(e.to_string())),
    }
}
