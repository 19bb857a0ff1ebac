//! Composite rigid-body algorithm: the joint-space mass matrix.

use hand_kinematics::Model;

use crate::data::DynamicsData;
use crate::error::{check_vector, Result};
use crate::local_transform::{LocalSubspace, LocalTransform};
use crate::spatial::SpatialInertia;

/// The mass matrix M(q) (nq × nq, symmetric, both triangles filled) by the
/// composite rigid-body algorithm in body coordinates (Featherstone §6.2;
/// Pinocchio's `crba`), which needs no world poses:
/// ^λT_j = placement_j · motion_j(θ_j) per joint with a parent (the M
/// entries of a joint on the base do not depend on its own θ); from the leaves to the
/// base, with I^c_j the composite inertia of the subtree of j in frame j
/// (started at the body inertia, linear form about the body origin),
/// F = I^c_j S_j, M_θ(j, j) = S_jᵀ F + armature_j, then for every ancestor i
/// of j, F ← ^λX*_child F (one frame up) and M_θ(i, j) = S_iᵀ F; finally
/// I^c_λ += ^λX*_j I^c_j ^jX_λ. For a joint about a coordinate axis σ e_k
/// (S = (σ e_k, 0)), F is a column of I^c and S_iᵀ F one component.
/// M = Sᵀ M_θ S through the couplings is accumulated directly
/// (M(c_i, c_j) += r_i r_j M_θ(i, j)). The result is in `data.mass_matrix`;
/// the body poses in `data.kinematics` are left as they were.
pub fn crba<'a>(
    model: &Model,
    data: &'a mut DynamicsData,
    q: &[f64],
) -> Result<&'a nalgebra::DMatrix<f64>> {
    check_vector(model, "q", q)?;
    data.check_model(model)?;
    let joints = model.joints();
    for (j, joint) in joints.iter().enumerate() {
        let subspace = LocalSubspace::of(joint);
        // A base-most joint's own transform is never used (forces and
        // inertias only move from a child to its parent): not even its sine.
        if joint.parent.is_some() {
            let theta = joint.coupling.position(q[joint.coupling.coordinate]);
            data.local_transforms[j] = LocalTransform::of(joint, theta, &subspace);
        }
        data.local_subspaces[j] = subspace;
        let body = &joint.inertia;
        data.composites[j] = SpatialInertia::from_com(body.mass, &body.com, &body.inertia);
    }
    let m = &mut data.mass_matrix;
    m.as_mut_slice().fill(0.0);
    for j in (0..joints.len()).rev() {
        let joint = &joints[j];
        let composite = data.composites[j];
        let (mut force, diagonal) = data.local_subspaces[j].momentum(&composite);
        let (cj, rj) = (joint.coupling.coordinate, joint.coupling.ratio);
        m[(cj, cj)] += rj * rj * (diagonal + joint.dynamics.armature);
        let mut child = j;
        while let Some(i) = joints[child].parent {
            let transform = &data.local_transforms[child];
            let subspace = &data.local_subspaces[i];
            let pairing = if joints[i].parent.is_none() {
                // The base-most joint: no further step, one component.
                transform.project_to_parent(subspace, &force)
            } else {
                force = transform.force_to_parent(&force);
                subspace.dot(&force)
            };
            let (ci, ri) = (joints[i].coupling.coordinate, joints[i].coupling.ratio);
            let mij = ri * rj * pairing;
            m[(ci, cj)] += mij;
            m[(cj, ci)] += mij;
            child = i;
        }
        if let Some(p) = joint.parent {
            data.composites[p] += data.local_transforms[j].inertia_to_parent(&composite);
        }
    }
    Ok(&data.mass_matrix)
}
