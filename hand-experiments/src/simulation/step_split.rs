//! How the step of an explicit scheme was chosen ([`StepSplit`],
//! [`split_step`]).

use hand_dynamics::{check_explicit_step, HeldLaw, IntegratorKind, Simulator, StepCheck};
use hand_kinematics::Model;
use serde::Serialize;

use crate::error::{ExperimentError, Result};

/// The stable-step check of the run's scheme at the initial posture.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum StepSplit {
    /// The implicit scheme: no check, no sub-steps.
    Implicit,
    /// dt is at or below the stable step h*.
    Stable,
    /// dt > h*: k = ⌈dt / h*⌉ sub-steps of dt / k.
    Split {
        /// The stable step h* (s).
        bound: f64,
        /// k.
        substeps: usize,
    },
    /// No stable step: the held torque destabilises the loop at any step
    /// (the reason); the run goes ahead at dt.
    Unstable {
        /// Why.
        reason: String,
    },
    /// No bound could be computed (the reason); the run goes ahead at dt.
    Unknown {
        /// Why.
        reason: String,
    },
}

/// For an explicit `kind`: the stable step h* of `stable_step` at the
/// initial posture of `sim` under the held PD law (K_p, K_d) (passive when
/// both are zero); when dt > h*, `sim` takes k = ⌈dt / h*⌉ sub-steps.
/// More than [`hand_dynamics::MAX_SUBSTEPS`] is an error of stage
/// `explicit step`.
pub(crate) fn split_step(
    model: &Model,
    sim: &mut Simulator,
    kind: IntegratorKind,
    dt: f64,
    (kp, kd): (&[f64], &[f64]),
) -> Result<StepSplit> {
    let q0 = sim.q().to_vec();
    let law = if kp.iter().chain(kd).all(|g| *g == 0.0) {
        HeldLaw::Passive
    } else {
        HeldLaw::Pd { kp, kd }
    };
    Ok(
        match check_explicit_step(model, &q0, law, kind, dt)
            .map_err(ExperimentError::dynamics("explicit step"))?
        {
            StepCheck::Split { bound, substeps } => {
                sim.set_substeps(substeps)
                    .map_err(ExperimentError::dynamics("dt"))?;
                StepSplit::Split { bound, substeps }
            }
            StepCheck::Stable => StepSplit::Stable,
            StepCheck::Unstable(reason) => StepSplit::Unstable { reason },
            StepCheck::Unknown(reason) => StepSplit::Unknown { reason },
        },
    )
}
