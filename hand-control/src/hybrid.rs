//! Hybrid posture/force control (paper 000): joint PD on the posture plus
//! the fingertip force set-points through the Jacobian transpose.

use hand_dynamics::DynamicsData;
use hand_kinematics::{forward_kinematics, Model};
use nalgebra::Vector3;

use crate::controller::{Controller, State};
use crate::error::Result;
use crate::pid::Pid;
use crate::reference::Reference;
use crate::tip_forces::TipForceMap;

/// Hybrid posture/force law over all fingers:
///
/// τ = Σ_f J_f(q)ᵀ F_d,f + K_p (q_d − q) + K_d (q̇_d − q̇) (+ G(q)),
///
/// the posture q_d, q̇_d from a data glove (`Reference::q`, `qd`) and the
/// force set-points F_d,f from an EMG estimator (`Reference::tips[f].force`,
/// world axes, the force the fingertip applies). The posture part is a
/// [`Pid::pd`] (or [`Pid::pd_gravity`]); the force part is skipped for
/// fingers without a force. Against a rigid contact that stops the
/// fingertip at q_c, the steady state is J_fᵀ (F_d − F_c) = K_p (q_c − q_d)
/// projected: with q_d placed at the contact (or the posture gains acting
/// only in the contact's null space) the contact force F_c equals F_d.
#[derive(Debug, Clone)]
pub struct HybridPostureForce {
    posture: Pid,
    tip_forces: TipForceMap,
}

impl HybridPostureForce {
    /// Posture gains K_p (N·m/rad) and K_d (N·m·s/rad) per coordinate, with
    /// or without gravity compensation; errors name a bad gain.
    pub fn new(model: &Model, kp: &[f64], kd: &[f64], gravity_compensation: bool) -> Result<Self> {
        let posture = if gravity_compensation {
            Pid::pd_gravity(model, kp, kd)?
        } else {
            Pid::pd(model, kp, kd)?
        };
        Ok(Self {
            posture,
            tip_forces: TipForceMap::new(model),
        })
    }
}

impl HybridPostureForce {
    /// Replaces the posture gains K_p, K_d ([`Pid::set_pd_gains`]).
    pub fn set_posture_gains(&mut self, kp: &[f64], kd: &[f64]) -> Result<()> {
        self.posture.set_pd_gains(kp, kd)
    }
}

impl Controller for HybridPostureForce {
    fn torque(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        state: &State<'_>,
        reference: &Reference,
        tau: &mut [f64],
    ) -> Result<()> {
        // The posture PD checks the state, the reference and tau.
        self.posture.torque(model, data, state, reference, tau)?;
        if reference.tips.iter().any(|t| t.force != Vector3::zeros()) {
            forward_kinematics(model, &mut data.kinematics, state.q)?;
            self.tip_forces
                .add_reference_forces(model, &data.kinematics, &reference.tips, tau)?;
        }
        Ok(())
    }

    fn reset(&mut self) {
        self.posture.reset();
    }

    fn name(&self) -> &'static str {
        "hybrid"
    }
}
