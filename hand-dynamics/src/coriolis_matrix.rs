//! The Coriolis matrix, Christoffel-consistent (Ṁ − 2C skew-symmetric).

use hand_kinematics::Model;

use crate::data::DynamicsData;
use crate::error::{check_vector, Result};
use crate::kinematic_terms::{joint_rates, update_position_terms};
use crate::spatial::Motion;

/// C(q, q̇) with C q̇ = RNEA(q, q̇, 0) − G(q) and Ṁ − 2C skew-symmetric, as
/// Pinocchio's `computeCoriolisMatrix`. With J_k the world spatial Jacobian of
/// body k (columns S_j of its ancestors), J̇_k columns Ṡ_j = v_j × S_j, and
/// B_k(v) = ½ (v ×* I_k − I_k v× + (I_k v) ×̄) where (f ×̄) m = m ×* f:
/// C = Σ_k J_kᵀ (I_k J̇_k + B_k(v_k) J_k) (Echeandia & Wensing 2021), reduced
/// through the couplings as Sᵀ C_θ S. The result is in `data.coriolis_matrix`.
pub fn coriolis_matrix<'a>(
    model: &Model,
    data: &'a mut DynamicsData,
    q: &[f64],
    qd: &[f64],
) -> Result<&'a nalgebra::DMatrix<f64>> {
    check_vector(model, "qd", qd)?;
    update_position_terms(model, data, q)?;
    joint_rates(model, qd, &mut data.joint_velocities);
    let joints = model.joints();
    for (j, joint) in joints.iter().enumerate() {
        let vp = joint.parent.map_or(Motion::zero(), |p| data.velocities[p]);
        data.velocities[j] = vp + data.subspaces[j] * data.joint_velocities[j];
    }
    let c = &mut data.joint_coriolis;
    c.as_mut_slice().fill(0.0);
    for k in 0..joints.len() {
        let inertia = data.inertias[k];
        let v = data.velocities[k];
        let momentum = inertia.apply(&v);
        // Column j of I_k J̇_k + B_k J_k, for each ancestor j of k (k included).
        let mut cursor_j = Some(k);
        while let Some(j) = cursor_j {
            let s = data.subspaces[j];
            let s_dot = data.velocities[j].cross(&s);
            let b_s = (v.cross_force(&inertia.apply(&s)) - inertia.apply(&v.cross(&s))
                + s.cross_force(&momentum))
                * 0.5;
            let column = inertia.apply(&s_dot) + b_s;
            let mut cursor_i = Some(k);
            while let Some(i) = cursor_i {
                c[(i, j)] += data.subspaces[i].dot(&column);
                cursor_i = joints[i].parent;
            }
            cursor_j = joints[j].parent;
        }
    }
    let reduced = &mut data.coriolis_matrix;
    reduced.as_mut_slice().fill(0.0);
    for (i, ji) in joints.iter().enumerate() {
        for (j, jj) in joints.iter().enumerate() {
            let value = data.joint_coriolis[(i, j)];
            if value != 0.0 {
                reduced[(ji.coupling.coordinate, jj.coupling.coordinate)] +=
                    ji.coupling.ratio * jj.coupling.ratio * value;
            }
        }
    }
    Ok(&data.coriolis_matrix)
}
