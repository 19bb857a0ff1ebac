//! Generalised gravity and nonlinear effects.

use hand_kinematics::Model;
use nalgebra::Vector3;

use crate::data::DynamicsData;
use crate::error::Result;
use crate::kinematic_terms::update_position_terms;
use crate::rnea::rnea_core;
use crate::spatial::Motion;

/// Generalised gravity G(q) = ∂V/∂q = RNEA(q, 0, 0): every body carries the
/// force I_j (0, −g); G_θ(j) = S_jᵀ Σ_{k ∈ subtree(j)} I_k (0, −g), reduced
/// through the couplings. The result is in `data.gravity`.
pub fn gravity<'a>(model: &Model, data: &'a mut DynamicsData, q: &[f64]) -> Result<&'a [f64]> {
    update_position_terms(model, data, q)?;
    let lift = Motion {
        angular: Vector3::zeros(),
        linear: -model.gravity(),
    };
    for (f, inertia) in data.forces.iter_mut().zip(&data.inertias) {
        *f = inertia.apply(&lift);
    }
    data.gravity.as_mut_slice().fill(0.0);
    for (j, joint) in model.joints().iter().enumerate().rev() {
        let f = data.forces[j];
        data.gravity[joint.coupling.coordinate] += joint.coupling.ratio * data.subspaces[j].dot(&f);
        if let Some(p) = joint.parent {
            data.forces[p] += f;
        }
    }
    Ok(data.gravity.as_slice())
}

/// Nonlinear effects C(q, q̇) q̇ + G(q) = RNEA(q, q̇, 0), left in `data.tau`.
pub fn nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut DynamicsData,
    q: &[f64],
    qd: &[f64],
) -> Result<&'a [f64]> {
    rnea_core(model, data, q, qd, None, &[])
}
