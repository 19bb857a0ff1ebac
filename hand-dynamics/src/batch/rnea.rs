//! RNEA for a block of states: the passes of `crate::rnea` in lanes.

use hand_kinematics::Model;

use super::buffers::Buffers;
use super::lane_spatial::{LaneMotion, V3};
use super::lanes::Lanes;
use super::position_terms::update_position_terms;

/// τ = RNEA(q, q̇, q̈) of the block (q, q̇, q̈ in `buffers.q`, `qd`, `x`)
/// into `buffers.out[..nq]`: forward v_j = v_λ + S_j θ̇_j,
/// a_j = a_λ + S_j θ̈_j + v_j × S_j θ̇_j with a_0 = (0, −g),
/// f_j = I_j a_j + v_j ×* I_j v_j; backward τ_j = S_jᵀ f_j + armature_j θ̈_j,
/// f_λ += f_j, τ_q = Sᵀ τ_θ through the couplings.
#[inline(always)]
pub(crate) fn rnea_block<const N: usize>(model: &Model, b: &mut Buffers<N>) {
    let (q, qd, qdd) = (
        std::mem::take(&mut b.q),
        std::mem::take(&mut b.qd),
        std::mem::take(&mut b.x),
    );
    update_position_terms(model, b, &q, &qd);
    let base_acceleration = LaneMotion {
        angular: V3::zero(),
        linear: V3::splat(&-model.gravity()),
    };
    for (j, joint) in model.joints().iter().enumerate() {
        let coupling = &joint.coupling;
        let theta_ddot = qdd[coupling.coordinate] * coupling.ratio;
        b.joint_accelerations[j] = theta_ddot;
        let s = &b.subspaces[j];
        let sv = s.scale(b.joint_velocities[j]);
        let (v, ap) = match joint.parent {
            Some(p) => (b.velocities[p] + sv, &b.accelerations[p]),
            None => (sv, &base_acceleration),
        };
        let a = *ap + s.scale(theta_ddot) + v.cross(&sv);
        let inertia = &b.inertias[j];
        b.forces[j] = inertia.apply(&a) + v.cross_force(&inertia.apply(&v));
        b.velocities[j] = v;
        b.accelerations[j] = a;
    }
    let nq = model.nq();
    b.out[..nq].fill(Lanes::zero());
    for (j, joint) in model.joints().iter().enumerate().rev() {
        let f = b.forces[j];
        let torque = b.subspaces[j].dot(&f) + b.joint_accelerations[j] * joint.dynamics.armature;
        let coupling = &joint.coupling;
        b.out[coupling.coordinate] += torque * coupling.ratio;
        if let Some(p) = joint.parent {
            b.forces[p] += f;
        }
    }
    (b.q, b.qd, b.x) = (q, qd, qdd);
}
