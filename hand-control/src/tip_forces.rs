//! Fingertip forces as joint torques: τ = Σ_f J_f(q)ᵀ F_f over the linear
//! rows of the fingertip Jacobians.

use hand_kinematics::{frame_jacobian, Data, Model};
use nalgebra::{Matrix6xX, Vector3};

use crate::error::{check_len, Result};
use crate::reference::TipReference;

/// The joint torques of forces at the fingertips, τ = J_fᵀ F (F in world
/// axes at the fingertip frame origin, J_f the linear rows of the 6 × nq
/// fingertip Jacobian), with the Jacobian buffer preallocated.
///
/// A force F that finger f applies to its surroundings needs τ = J_fᵀ F from
/// the actuators; an external force F acting on the fingertip adds
/// τ_ext = J_fᵀ F to the joint torques. Both use this map.
#[derive(Debug, Clone)]
pub struct TipForceMap {
    jacobian: Matrix6xX<f64>,
}

impl TipForceMap {
    /// The buffer for `model`.
    pub fn new(model: &Model) -> Self {
        Self {
            jacobian: Matrix6xX::zeros(model.nq()),
        }
    }

    /// The fingertip Jacobian of finger `finger` (index into
    /// `Model::fingers`) at the posture of the last
    /// `hand_kinematics::forward_kinematics` call on `kinematics`.
    pub fn jacobian(
        &mut self,
        model: &Model,
        kinematics: &Data,
        finger: usize,
    ) -> Result<&Matrix6xX<f64>> {
        let Some(f) = model.fingers().get(finger) else {
            return Err(crate::error::invalid(
                format!("finger index {finger}"),
                format!("the model has {} fingers", model.fingers().len()),
            )
            .into());
        };
        frame_jacobian(model, kinematics, f.tip_frame, &mut self.jacobian)?;
        Ok(&self.jacobian)
    }

    /// Adds Σ_f J_fᵀ F_d,f of the reference forces to `tau`, skipping
    /// fingers whose force is zero; `kinematics` must hold the frame poses
    /// of the current posture. `tips` has one entry per finger.
    pub fn add_reference_forces(
        &mut self,
        model: &Model,
        kinematics: &Data,
        tips: &[TipReference],
        tau: &mut [f64],
    ) -> Result<()> {
        for (finger, tip) in tips.iter().enumerate() {
            if tip.force == Vector3::zeros() {
                continue;
            }
            let jacobian = self.jacobian(model, kinematics, finger)?;
            add_transpose_force_unchecked(jacobian, &tip.force, tau);
        }
        Ok(())
    }
}

/// τ += J_linᵀ F: (J_linᵀ F)ᵢ = J₀ᵢ F_x + J₁ᵢ F_y + J₂ᵢ F_z over the first
/// three (linear) rows of each column of `jacobian`. `tau` must have one
/// entry per column, else an [`InputError::LengthMismatch`](crate::InputError::LengthMismatch).
#[inline]
pub fn add_transpose_force(
    jacobian: &Matrix6xX<f64>,
    force: &Vector3<f64>,
    tau: &mut [f64],
) -> Result<()> {
    check_len("tau", jacobian.ncols(), tau.len())?;
    add_transpose_force_unchecked(jacobian, force, tau);
    Ok(())
}

/// [`add_transpose_force`] where the caller holds `tau.len() ==
/// jacobian.ncols()` (a Jacobian and a torque of one model).
#[inline]
pub(crate) fn add_transpose_force_unchecked(
    jacobian: &Matrix6xX<f64>,
    force: &Vector3<f64>,
    tau: &mut [f64],
) {
    debug_assert_eq!(tau.len(), jacobian.ncols());
    for (t, column) in tau.iter_mut().zip(jacobian.column_iter()) {
        *t += column[0] * force.x + column[1] * force.y + column[2] * force.z;
    }
}
