//! The joint torques an FMU instance applies: the `hand-control` law its
//! settings name, fed from the FMU inputs, and the external fingertip
//! forces.

use hand_control::{
    add_transpose_force, ComputedTorque, Controller, HybridPostureForce, Reference, State,
    TipForceMap,
};
use hand_dynamics::DynamicsData;
use hand_kinematics::{forward_kinematics, Model};
use nalgebra::Vector3;

use crate::engine::FmuState;
use crate::error::Result;
use crate::settings::Controller as ControllerKind;

/// The law behind each [`ControllerKind`].
#[derive(Debug, Clone)]
enum Law {
    /// The inputs are the torques.
    Torque,
    /// [`HybridPostureForce`] without gravity compensation:
    /// τ = k_p (q_ref − q) − k_d q̇ + Σ_f J_fᵀ F_d,f.
    Hybrid(HybridPostureForce),
    /// [`ComputedTorque`] with the fingertip set-points.
    ComputedTorque(ComputedTorque),
}

/// The controller of an instance, its [`Reference`] (filled from the
/// inputs at every evaluation), the map of the external fingertip forces
/// and the per-coordinate gains it was last given. [`Actuation::compute`]
/// allocates nothing.
#[derive(Debug, Clone)]
pub(crate) struct Actuation {
    law: Law,
    reference: Reference,
    external: TipForceMap,
    kp: Vec<f64>,
    kd: Vec<f64>,
    /// The implicit damping step last given to computed torque.
    implicit_step: f64,
}

impl Actuation {
    /// The law of `kind` on `model` with the per-coordinate gains k_p, k_d.
    pub(crate) fn new(model: &Model, kind: ControllerKind, kp: &[f64], kd: &[f64]) -> Result<Self> {
        let law = match kind {
            ControllerKind::None => Law::Torque,
            ControllerKind::Pd => Law::Hybrid(HybridPostureForce::new(model, kp, kd, false)?),
            ControllerKind::ComputedTorque => {
                Law::ComputedTorque(ComputedTorque::new(model, kp, kd)?)
            }
        };
        Ok(Self {
            law,
            reference: Reference::new(model),
            external: TipForceMap::new(model),
            kp: kp.to_vec(),
            kd: kd.to_vec(),
            implicit_step: 0.0,
        })
    }

    /// The actuator torque τ of the law (the inputs without a controller)
    /// and τ_ext = Σ_f J_f(q)ᵀ F_ext,f of the external fingertip forces at
    /// the state `s`, for a step `implicit_step` of an integrator implicit in
    /// the joint damping (0 for an explicit one; computed torque then adds
    /// h D q̈_des, see `hand_control::ComputedTorque`).
    pub(crate) fn compute(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        s: &FmuState,
        implicit_step: f64,
        tau: &mut [f64],
        tau_ext: &mut [f64],
    ) -> Result<()> {
        if let Law::ComputedTorque(law) = &mut self.law {
            if self.implicit_step != implicit_step {
                law.set_implicit_damping_step(implicit_step)?;
                self.implicit_step = implicit_step;
            }
        }
        if self.kp != s.kp || self.kd != s.kd {
            self.kp.copy_from_slice(&s.kp);
            self.kd.copy_from_slice(&s.kd);
            match &mut self.law {
                Law::Torque => {}
                Law::Hybrid(law) => law.set_posture_gains(&self.kp, &self.kd)?,
                Law::ComputedTorque(law) => law.set_gains(&self.kp, &self.kd)?,
            }
        }
        let state = State::new(s.time, &s.q, &s.qd);
        let r = &mut self.reference;
        let law: &mut dyn Controller = match &mut self.law {
            Law::Torque => {
                tau.copy_from_slice(&s.inputs);
                tau_ext.fill(0.0);
                return self.add_external(model, data, s, tau_ext);
            }
            Law::Hybrid(law) => law,
            Law::ComputedTorque(law) => law,
        };
        r.q.copy_from_slice(&s.inputs);
        r.qd.copy_from_slice(&s.qd_ref);
        r.qdd.copy_from_slice(&s.qdd_ref);
        for (tip, force) in r.tips.iter_mut().zip(s.f_ref.chunks_exact(3)) {
            tip.force = Vector3::new(force[0], force[1], force[2]);
        }
        law.torque(model, data, &state, r, tau)?;
        tau_ext.fill(0.0);
        self.add_external(model, data, s, tau_ext)
    }

    /// The per-coordinate gains (K_p, K_d) of a joint-space PD law,
    /// τ = … + K_p (q_ref − q) − K_d q̇, as of the last [`Actuation::compute`]:
    /// the PD controller's; `None` for the others (computed torque's
    /// feedback goes through M(q), not a diagonal gain).
    pub(crate) fn linear_feedback(&self) -> Option<(&[f64], &[f64])> {
        match self.law {
            Law::Hybrid(_) => Some((&self.kp, &self.kd)),
            Law::Torque | Law::ComputedTorque(_) => None,
        }
    }

    /// Forgets the law's internal time and state (a restored FMU state or
    /// a reset may move the clock back).
    pub(crate) fn reset(&mut self) {
        match &mut self.law {
            Law::Torque => {}
            Law::Hybrid(law) => law.reset(),
            Law::ComputedTorque(law) => law.reset(),
        }
    }

    /// τ_ext += Σ_f J_fᵀ F_ext,f, skipping fingers without a force.
    fn add_external(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        s: &FmuState,
        tau_ext: &mut [f64],
    ) -> Result<()> {
        if s.f_ext.iter().all(|f| *f == 0.0) {
            return Ok(());
        }
        forward_kinematics(model, &mut data.kinematics, &s.q)?;
        for (finger, force) in s.f_ext.chunks_exact(3).enumerate() {
            if force.iter().all(|f| *f == 0.0) {
                continue;
            }
            let jacobian = self.external.jacobian(model, &data.kinematics, finger)?;
            add_transpose_force(
                jacobian,
                &Vector3::new(force[0], force[1], force[2]),
                tau_ext,
            )?;
        }
        Ok(())
    }
}
