//! Composite rigid-body algorithm: the joint-space mass matrix.

use hand_kinematics::Model;

use crate::data::DynamicsData;
use crate::error::Result;
use crate::kinematic_terms::update_position_terms;

/// The mass matrix M(q) (nq × nq, symmetric, both triangles filled) by the
/// composite rigid-body algorithm in world coordinates: I^c_j = I_j + Σ I^c
/// of its children; F = I^c_j S_j; M_θ(i, j) = S_iᵀ F for j and every
/// ancestor i of j; rotor armature on the diagonal; then M = Sᵀ M_θ S through
/// the couplings, accumulated directly (M(c_i, c_j) += r_i r_j M_θ(i, j)).
/// The result is in `data.mass_matrix`.
pub fn crba<'a>(
    model: &Model,
    data: &'a mut DynamicsData,
    q: &[f64],
) -> Result<&'a nalgebra::DMatrix<f64>> {
    update_position_terms(model, data, q)?;
    data.composites.copy_from_slice(&data.inertias);
    let m = &mut data.mass_matrix;
    m.as_mut_slice().fill(0.0);
    let joints = model.joints();
    for j in (0..joints.len()).rev() {
        let joint = &joints[j];
        let composite = data.composites[j];
        if let Some(p) = joint.parent {
            data.composites[p] += composite;
        }
        let force = composite.apply(&data.subspaces[j]);
        let (cj, rj) = (joint.coupling.coordinate, joint.coupling.ratio);
        m[(cj, cj)] += rj * rj * (data.subspaces[j].dot(&force) + joint.dynamics.armature);
        let mut ancestor = joint.parent;
        while let Some(i) = ancestor {
            let (ci, ri) = (joints[i].coupling.coordinate, joints[i].coupling.ratio);
            let mij = ri * rj * data.subspaces[i].dot(&force);
            m[(ci, cj)] += mij;
            m[(cj, ci)] += mij;
            ancestor = joints[i].parent;
        }
    }
    Ok(&data.mass_matrix)
}
