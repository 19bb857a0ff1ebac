//! Articulated-body algorithm: forward dynamics in O(n).

use hand_kinematics::Model;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::data::DynamicsData;
use crate::error::{check_vector, DynamicsError, Result};
use crate::kinematic_terms::{joint_rates, update_position_terms};
use crate::spatial::{Force, Motion, SpatialInertia};

#[inline]
fn motion_vector(m: &Motion) -> Vector6<f64> {
    Vector6::new(
        m.angular.x,
        m.angular.y,
        m.angular.z,
        m.linear.x,
        m.linear.y,
        m.linear.z,
    )
}

#[inline]
fn force_vector(f: &Force) -> Vector6<f64> {
    Vector6::new(
        f.angular.x,
        f.angular.y,
        f.angular.z,
        f.linear.x,
        f.linear.y,
        f.linear.z,
    )
}

#[inline]
fn motion_from(v: &Vector6<f64>) -> Motion {
    Motion {
        angular: Vector3::new(v[0], v[1], v[2]),
        linear: Vector3::new(v[3], v[4], v[5]),
    }
}

/// The 6 × 6 matrix [[I_O, h×], [−h×, m 1]] of a spatial inertia.
fn inertia_matrix(i: &SpatialInertia) -> Matrix6<f64> {
    let hx = i.first_moment.cross_matrix();
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&i.rotational);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&hx);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-hx));
    m.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(Matrix3::identity() * i.mass));
    m
}

/// Forward dynamics q̈ = M⁻¹ (τ − C q̇ − G) by the articulated-body algorithm
/// in world coordinates (Featherstone §7.3), for models without couplings:
/// pass 1, v_j = v_λ + S_j q̇_j, c_j = v_j × S_j q̇_j, I^A_j = I_j,
/// p^A_j = v_j ×* I_j v_j; pass 2 (leaves to root), U = I^A S, D = Sᵀ U + armature,
/// u = τ − Sᵀ p^A, I^A_λ += I^A − U Uᵀ/D, p^A_λ += p^A + I^a c + U u/D;
/// pass 3, a' = a_λ + c, q̈ = (u − Uᵀ a')/D, a = a' + S q̈ with a_0 = (0, −g).
/// The torques are the actuation only (no passive damping; see
/// [`crate::forward_dynamics()`]). Models with couplings get
/// [`DynamicsError::Unsupported`]: use [`crate::forward_dynamics()`].
/// The result is in `data.qdd`.
pub fn aba<'a>(
    model: &Model,
    data: &'a mut DynamicsData,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'a [f64]> {
    if model.has_couplings() {
        return Err(DynamicsError::Unsupported(format!(
            "aba: model `{}` has coupled joints; use forward_dynamics (reduced M⁻¹)",
            model.name
        )));
    }
    check_vector(model, "qd", qd)?;
    check_vector(model, "tau", tau)?;
    update_position_terms(model, data, q)?;
    joint_rates(model, qd, &mut data.joint_velocities);
    let joints = model.joints();
    for (j, joint) in joints.iter().enumerate() {
        let s = data.subspaces[j];
        let sv = s * data.joint_velocities[j];
        let vp = joint.parent.map_or(Motion::zero(), |p| data.velocities[p]);
        let v = vp + sv;
        data.velocities[j] = v;
        data.aba_c[j] = v.cross(&sv);
        let inertia = &data.inertias[j];
        data.articulated[j] = inertia_matrix(inertia);
        data.bias[j] = force_vector(&v.cross_force(&inertia.apply(&v)));
    }
    for j in (0..joints.len()).rev() {
        let joint = &joints[j];
        let s = motion_vector(&data.subspaces[j]);
        let u_vec = data.articulated[j] * s;
        let d = s.dot(&u_vec) + joint.dynamics.armature;
        if !(d.is_finite() && d > 0.0) {
            return Err(DynamicsError::Singular(format!(
                "articulated inertia about joint `{}` (D = {d})",
                joint.name
            )));
        }
        let u = tau[joint.coupling.coordinate] - s.dot(&data.bias[j]);
        data.aba_u[j] = u_vec;
        data.aba_d[j] = d;
        data.aba_small_u[j] = u;
        if let Some(p) = joint.parent {
            let ia = data.articulated[j] - u_vec * u_vec.transpose() / d;
            let pa = data.bias[j] + ia * motion_vector(&data.aba_c[j]) + u_vec * (u / d);
            data.articulated[p] += ia;
            data.bias[p] += pa;
        }
    }
    let base = Vector6::new(
        0.0,
        0.0,
        0.0,
        -model.gravity().x,
        -model.gravity().y,
        -model.gravity().z,
    );
    for (j, joint) in joints.iter().enumerate() {
        let ap = joint
            .parent
            .map_or(base, |p| motion_vector(&data.accelerations[p]));
        let a_prime = ap + motion_vector(&data.aba_c[j]);
        let qdd = (data.aba_small_u[j] - data.aba_u[j].dot(&a_prime)) / data.aba_d[j];
        data.joint_accelerations[j] = qdd;
        data.qdd[joint.coupling.coordinate] = qdd;
        data.accelerations[j] = motion_from(&(a_prime + motion_vector(&data.subspaces[j]) * qdd));
    }
    Ok(data.qdd.as_slice())
}
