//! Analytic derivatives of the recursive Newton–Euler inverse dynamics.

use hand_kinematics::Model;
use nalgebra::{DMatrix, Vector3};

use crate::data::DynamicsData;
use crate::error::Result;
use crate::rnea::rnea;
use crate::spatial::Motion;

/// ∂τ/∂q and ∂τ/∂q̇ of [`rnea()`] (τ = M q̈ + C q̇ + G + armature·θ̈, in the
/// independent coordinates; ∂τ/∂q̈ is M of [`crate::crba()`]) at (q, q̇, q̈),
/// recursively in world coordinates (after Carpentier & Mansard 2018). With
/// the RNEA's world v_j, a_j and subtree forces F_j, and per subtree the
/// composite inertia I^c_j = Σ I_i, its rate İ^c_j = Σ (v_i ×* I_i − I_i v_i×)
/// and momentum H^c_j = Σ I_i v_i (i ⪰ j): per joint k, with ψ = S_k,
/// w = ψ × v_λ, α = ψ × a_λ − w × v_λ; per joint j, M_j = I^c_j S_j and
/// ρ_j = İ^c_j S_j − S_j ×* H^c_j. Then for j ⪰ k (j in the subtree of k)
/// ∂τ_j/∂θ_k = −(M_j·α_k + ρ_j·w_k), ∂τ_j/∂θ̇_k = ρ_j·ψ_k − 2 M_j·w_k; for j
/// a strict ancestor of k ∂τ_j/∂θ_k = S_j·(ψ ×* F_k − I^c_k α − İ^c_k w − w ×* H^c_k),
/// ∂τ_j/∂θ̇_k = S_j·(İ^c_k ψ + ψ ×* H^c_k − 2 I^c_k w); other pairs are 0.
/// Reduced through the couplings θ = r q + θ₀: ∂τ_{c_j}/∂q_{c_k} += r_j r_k ∂τ_j/∂θ_k.
/// Also leaves τ in `data.tau`; the results are `data.dtau_dq`, `data.dtau_dqd`.
/// Errors name a q, q̇ or q̈ of the wrong length or not finite.
pub fn rnea_derivatives<'a>(
    model: &Model,
    data: &'a mut DynamicsData,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<(&'a DMatrix<f64>, &'a DMatrix<f64>)> {
    data.check_model(model)?;
    rnea(model, data, q, qd, qdd)?;
    subtree_composites(model, data);
    derivative_pass(model, data);
    Ok((&data.dtau_dq, &data.dtau_dqd))
}

/// Per joint j the world composite inertia I^c_j = Σ_{i ⪰ j} I_i, its rate
/// İ^c_j = Σ_{i ⪰ j} (v_i ×* I_i − I_i v_i×) and the subtree momentum
/// H^c_j = Σ_{i ⪰ j} I_i v_i, from the world inertias and velocities of an
/// RNEA (they depend on q and q̇ only).
pub(crate) fn subtree_composites(model: &Model, data: &mut DynamicsData) {
    let joints = model.joints();
    for j in 0..joints.len() {
        let inertia = data.inertias[j];
        let v = data.velocities[j];
        data.world_composites[j] = inertia;
        data.composite_rates[j] = inertia.rate(&v);
        data.composite_momenta[j] = inertia.apply(&v);
    }
    for j in (0..joints.len()).rev() {
        if let Some(p) = joints[j].parent {
            let (inertia, rate, momentum) = (
                data.world_composites[j],
                data.composite_rates[j],
                data.composite_momenta[j],
            );
            data.world_composites[p] += inertia;
            data.composite_rates[p] += rate;
            data.composite_momenta[p] += momentum;
        }
    }
}

/// The mass matrix from the world composites of [`subtree_composites`]
/// (the CRBA in world coordinates): M_θ(i, j) = S_i·(I^c_j S_j) for i ⪯ j,
/// plus the armature on the diagonal, reduced through the couplings,
/// M(c_i, c_j) += r_i r_j M_θ(i, j) (both triangles), into `data.mass_matrix`.
pub(crate) fn mass_matrix_from_composites(model: &Model, data: &mut DynamicsData) {
    let joints = model.joints();
    let m = &mut data.mass_matrix;
    m.as_mut_slice().fill(0.0);
    for (j, joint) in joints.iter().enumerate() {
        let momentum = data.world_composites[j].apply(&data.subspaces[j]);
        let (cj, rj) = (joint.coupling.coordinate, joint.coupling.ratio);
        m[(cj, cj)] += rj * rj * (data.subspaces[j].dot(&momentum) + joint.dynamics.armature);
        let mut cursor = joint.parent;
        while let Some(i) = cursor {
            let (ci, ri) = (joints[i].coupling.coordinate, joints[i].coupling.ratio);
            let mij = ri * rj * data.subspaces[i].dot(&momentum);
            m[(ci, cj)] += mij;
            m[(cj, ci)] += mij;
            cursor = joints[i].parent;
        }
    }
}

/// The derivative pass on the world quantities of a finished RNEA and of
/// [`subtree_composites`]; results into `data.dtau_dq`, `data.dtau_dqd`.
pub(crate) fn derivative_pass(model: &Model, data: &mut DynamicsData) {
    let joints = model.joints();
    let base_acceleration = Motion {
        angular: Vector3::zeros(),
        linear: -model.gravity(),
    };
    data.dtau_dq.as_mut_slice().fill(0.0);
    data.dtau_dqd.as_mut_slice().fill(0.0);
    for (k, joint) in joints.iter().enumerate() {
        let psi = data.subspaces[k];
        let (vp, ap) = match joint.parent {
            Some(p) => (data.velocities[p], data.accelerations[p]),
            None => (Motion::zero(), base_acceleration),
        };
        let w = psi.cross(&vp);
        let alpha = psi.cross(&ap) - w.cross(&vp);
        data.derivative_w[k] = w;
        data.derivative_alpha[k] = alpha;
        let (inertia, rate, momentum) = (
            &data.world_composites[k],
            &data.composite_rates[k],
            &data.composite_momenta[k],
        );
        // Row k against any column i ⪯ k: M_k and ρ_k.
        let m_k = inertia.apply(&psi);
        let rho_k = rate.apply(&psi) - psi.cross_force(momentum);
        // Column k against the strict ancestors: ∂F_k/∂θ_k and ∂F_k/∂θ̇_k.
        let twice_w = w * 2.0;
        let force_q = psi.cross_force(&data.forces[k])
            - inertia.apply(&alpha)
            - rate.apply(&w)
            - w.cross_force(momentum);
        let force_v = rate.apply(&psi) + psi.cross_force(momentum) - inertia.apply(&twice_w);
        let (ck, rk) = (joint.coupling.coordinate, joint.coupling.ratio);
        data.dtau_dq[(ck, ck)] -= rk * rk * (alpha.dot(&m_k) + w.dot(&rho_k));
        data.dtau_dqd[(ck, ck)] += rk * rk * (psi.dot(&rho_k) - twice_w.dot(&m_k));
        let mut cursor = joint.parent;
        while let Some(i) = cursor {
            let (ci, ri) = (joints[i].coupling.coordinate, joints[i].coupling.ratio);
            let r = ri * rk;
            let s_i = &data.subspaces[i];
            let (w_i, alpha_i) = (&data.derivative_w[i], &data.derivative_alpha[i]);
            data.dtau_dq[(ci, ck)] += r * s_i.dot(&force_q);
            data.dtau_dqd[(ci, ck)] += r * s_i.dot(&force_v);
            data.dtau_dq[(ck, ci)] -= r * (alpha_i.dot(&m_k) + w_i.dot(&rho_k));
            data.dtau_dqd[(ck, ci)] += r * (s_i.dot(&rho_k) - (*w_i * 2.0).dot(&m_k));
            cursor = joints[i].parent;
        }
    }
}
