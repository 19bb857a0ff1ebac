//! Recursive Newton–Euler inverse dynamics.

use hand_kinematics::Model;
use nalgebra::Vector3;

use crate::data::DynamicsData;
use crate::error::{check_vector, Result};
use crate::kinematic_terms::{joint_rates, update_position_terms};
use crate::spatial::{Force, Motion};

/// An external wrench on the body that carries `frame`: a force and a torque
/// in world axes, the force applied at the frame origin (a contact force at a
/// fingertip, a payload). It enters the dynamics as τ = RNEA − Jᵀ [f; n].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExternalWrench {
    /// Frame whose body receives the wrench.
    pub frame: usize,
    /// Force (N), world axes, applied at the frame origin.
    pub force: Vector3<f64>,
    /// Torque (N·m), world axes.
    pub torque: Vector3<f64>,
}

/// Inverse dynamics τ = M(q) q̈ + C(q, q̇) q̇ + G(q) (+ armature·q̈) by the
/// recursive Newton–Euler algorithm in world coordinates (Featherstone §5.3):
/// forward, v_j = v_λ + S_j θ̇_j, a_j = a_λ + S_j θ̈_j + v_j × S_j θ̇_j with
/// a_0 = (0, −g); f_j = I_j a_j + v_j ×* I_j v_j − f_ext; backward,
/// τ_j = S_jᵀ f_j, f_λ += f_j; finally τ_q = Sᵀ τ_θ through the couplings.
/// The result is in `data.tau` and returned as a slice.
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut DynamicsData,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<&'a [f64]> {
    rnea_with_wrenches(model, data, q, qd, qdd, &[])
}

/// [`rnea()`] with external wrenches on the bodies (see [`ExternalWrench`]).
pub fn rnea_with_wrenches<'a>(
    model: &Model,
    data: &'a mut DynamicsData,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    wrenches: &[ExternalWrench],
) -> Result<&'a [f64]> {
    check_vector(model, "qdd", qdd)?;
    rnea_core(model, data, q, qd, Some(qdd), wrenches)
}

/// RNEA with q̈ = 0 when `qdd` is `None`.
pub(crate) fn rnea_core<'a>(
    model: &Model,
    data: &'a mut DynamicsData,
    q: &[f64],
    qd: &[f64],
    qdd: Option<&[f64]>,
    wrenches: &[ExternalWrench],
) -> Result<&'a [f64]> {
    check_vector(model, "qd", qd)?;
    for w in wrenches {
        model.check_frame(w.frame)?;
        hand_check::check_finite("external wrench force", w.force.as_slice())?;
        hand_check::check_finite("external wrench torque", w.torque.as_slice())?;
    }
    update_position_terms(model, data, q)?;
    joint_rates(model, qd, &mut data.joint_velocities);
    newton_euler_passes(model, data, qdd, wrenches);
    Ok(data.tau.as_slice())
}

/// The forward and backward passes of [`rnea()`] on the position terms and
/// joint rates θ̇ already in `data`, with θ̈ = r q̈ (0 when `qdd` is `None`);
/// τ into `data.tau`.
pub(crate) fn newton_euler_passes(
    model: &Model,
    data: &mut DynamicsData,
    qdd: Option<&[f64]>,
    wrenches: &[ExternalWrench],
) {
    match qdd {
        Some(qdd) => joint_rates(model, qdd, &mut data.joint_accelerations),
        None => data.joint_accelerations.fill(0.0),
    }
    let base_acceleration = Motion {
        angular: Vector3::zeros(),
        linear: -model.gravity(),
    };
    for (j, joint) in model.joints().iter().enumerate() {
        let s = data.subspaces[j];
        let sv = s * data.joint_velocities[j];
        let (vp, ap) = match joint.parent {
            Some(p) => (data.velocities[p], data.accelerations[p]),
            None => (Motion::zero(), base_acceleration),
        };
        let v = vp + sv;
        let a = ap + s * data.joint_accelerations[j] + v.cross(&sv);
        let inertia = &data.inertias[j];
        data.forces[j] = inertia.apply(&a) + v.cross_force(&inertia.apply(&v));
        data.velocities[j] = v;
        data.accelerations[j] = a;
    }
    for w in wrenches {
        let frame = &model.frames()[w.frame];
        if let Some(body) = frame.parent {
            // The dynamics update body poses only: place the frame here.
            let p = data.kinematics.body_poses[body]
                * nalgebra::Point3::from(frame.placement.translation.vector);
            let p = p.coords;
            data.forces[body] = data.forces[body] - Force::at_point(&p, &w.force, &w.torque);
        }
    }
    data.tau.as_mut_slice().fill(0.0);
    for (j, joint) in model.joints().iter().enumerate().rev() {
        let f = data.forces[j];
        let torque =
            data.subspaces[j].dot(&f) + joint.dynamics.armature * data.joint_accelerations[j];
        data.joint_torques[j] = torque;
        data.tau[joint.coupling.coordinate] += joint.coupling.ratio * torque;
        if let Some(p) = joint.parent {
            data.forces[p] += f;
        }
    }
}
