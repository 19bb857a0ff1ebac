//! Fingertip (Cartesian) impedance with gravity compensation and a
//! null-space posture term for redundant fingers.

use hand_dynamics::{gravity, DynamicsData};
use hand_kinematics::{forward_kinematics, Model};
use nalgebra::Vector3;

use crate::controller::{check_call, Controller, State};
use crate::error::{check_len, check_non_negative_entries, invalid, Result};
use crate::null_space::project_out_task;
use crate::pid::Pid;
use crate::reference::Reference;
use crate::tip_forces::{add_transpose_force_unchecked, TipForceMap};

/// Gains of a [`CartesianImpedance`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct CartesianImpedanceConfig {
    /// Diagonal translational stiffness K_x per finger (N/m), finite ≥ 0.
    pub stiffness: Vec<Vector3<f64>>,
    /// Diagonal translational damping D_x per finger (N·s/m), finite ≥ 0.
    pub damping: Vec<Vector3<f64>>,
    /// Null-space posture stiffness K_n per coordinate (N·m/rad), finite ≥ 0.
    pub null_stiffness: Vec<f64>,
    /// Null-space posture damping D_n per coordinate (N·m·s/rad), finite ≥ 0.
    pub null_damping: Vec<f64>,
}

impl CartesianImpedanceConfig {
    /// The same isotropic stiffness k (N/m) and damping d (N·s/m) on every
    /// fingertip, no null-space posture term.
    pub fn uniform(model: &Model, k: f64, d: f64) -> Self {
        let fingers = model.fingers().len();
        Self {
            stiffness: vec![Vector3::repeat(k); fingers],
            damping: vec![Vector3::repeat(d); fingers],
            null_stiffness: vec![0.0; model.nq()],
            null_damping: vec![0.0; model.nq()],
        }
    }
}

/// Fingertip impedance on every finger f:
///
/// F_f = K_x,f (x_d,f − x_f) + D_x,f (ẋ_d,f − ẋ_f) + F_d,f,
/// τ = G(q) + Σ_f J_fᵀ F_f + τ_n,
///
/// with x_f the fingertip position, ẋ_f = J_f q̇ (J_f the linear rows of the
/// fingertip Jacobian) and the posture torque τ₀ = K_n (q_d − q) +
/// D_n (q̇_d − q̇) projected, finger by finger, into the null space of the
/// fingertip task: τ_n = Π_f (1 − J_fᵀ (J_f J_fᵀ + λ² 1)⁻¹ J_f) τ₀, so
/// that J_f⁺ᵀ τ_n = 0 (the posture term exerts no static fingertip force;
/// λ² = [`crate::NULL_SPACE_REGULARISATION`]).
///
/// Without the posture term the closed loop is passive: the stored energy
/// ½ q̇ᵀ M q̇ + Σ_f ½ e_fᵀ K_x,f e_f (fixed x_d) changes at the rate
/// q̇ᵀ τ_ext − Σ_f ẋ_fᵀ D_x,f ẋ_f ≤ q̇ᵀ τ_ext. Cost: forward kinematics,
/// G(q), and per finger one Jacobian and O(nq) products (no matrix of the
/// projector is formed).
#[derive(Debug, Clone)]
pub struct CartesianImpedance {
    config: CartesianImpedanceConfig,
    nq: usize,
    tip_forces: TipForceMap,
    /// τ₀ = K_n (q_d − q) + D_n (q̇_d − q̇), the PD law, when K_n or D_n ≠ 0.
    posture_law: Option<Pid>,
    posture: Vec<f64>,
}

impl CartesianImpedance {
    /// Errors name a gain of the wrong length (one per finger, one per
    /// coordinate), NaN, infinite or negative.
    pub fn new(model: &Model, config: CartesianImpedanceConfig) -> Result<Self> {
        let (n, fingers) = (model.nq(), model.fingers());
        check_len(
            "impedance stiffness (per finger)",
            fingers.len(),
            config.stiffness.len(),
        )?;
        check_len(
            "impedance damping (per finger)",
            fingers.len(),
            config.damping.len(),
        )?;
        for (what, gains) in [
            ("stiffness", &config.stiffness),
            ("damping", &config.damping),
        ] {
            for (finger, gain) in fingers.iter().zip(gains) {
                check_non_negative_entries(
                    &format!("impedance {what} of finger `{}`", finger.name),
                    3,
                    gain.as_slice(),
                )?;
            }
        }
        check_non_negative_entries("impedance null_stiffness", n, &config.null_stiffness)?;
        check_non_negative_entries("impedance null_damping", n, &config.null_damping)?;
        if fingers.is_empty() {
            return Err(invalid(
                format!("model `{}` of the impedance controller", model.name),
                "it has no fingers",
            )
            .into());
        }
        let active = config.null_stiffness.iter().any(|&k| k != 0.0)
            || config.null_damping.iter().any(|&d| d != 0.0);
        let posture_law = if active {
            Some(Pid::pd(
                model,
                &config.null_stiffness,
                &config.null_damping,
            )?)
        } else {
            None
        };
        Ok(Self {
            config,
            nq: n,
            tip_forces: TipForceMap::new(model),
            posture_law,
            posture: vec![0.0; n],
        })
    }
}

impl Controller for CartesianImpedance {
    fn torque(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        state: &State<'_>,
        reference: &Reference,
        tau: &mut [f64],
    ) -> Result<()> {
        check_call("impedance", self.nq, model, state, reference, tau)?;
        tau.copy_from_slice(gravity(model, data, state.q)?);
        forward_kinematics(model, &mut data.kinematics, state.q)?;
        let posture = match &mut self.posture_law {
            Some(law) => {
                law.torque(model, data, state, reference, &mut self.posture)?;
                true
            }
            None => false,
        };
        for (f, tip) in reference.tips.iter().enumerate() {
            let frame = model.fingers()[f].tip_frame;
            let x = data.kinematics.frame_poses[frame].translation.vector;
            let jacobian = self.tip_forces.jacobian(model, &data.kinematics, f)?;
            let mut xd = Vector3::zeros();
            for (column, &v) in jacobian.column_iter().zip(state.qd) {
                xd += Vector3::new(column[0], column[1], column[2]) * v;
            }
            let force = self.config.stiffness[f].component_mul(&(tip.position - x))
                + self.config.damping[f].component_mul(&(tip.velocity - xd))
                + tip.force;
            add_transpose_force_unchecked(jacobian, &force, tau);
            if posture {
                project_out_task(jacobian, &mut self.posture);
            }
        }
        if posture {
            for (t, p) in tau.iter_mut().zip(&self.posture) {
                *t += p;
            }
        }
        Ok(())
    }

    fn reset(&mut self) {
        if let Some(law) = &mut self.posture_law {
            law.reset();
        }
    }

    fn name(&self) -> &'static str {
        "impedance"
    }
}
