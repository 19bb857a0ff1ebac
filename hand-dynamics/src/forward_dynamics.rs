//! Forward dynamics for any model (couplings included), passive joint
//! torques, and the Cholesky factorisation of M.

use hand_kinematics::{cholesky_in_place, cholesky_solve_in_place, Model};
use nalgebra::DMatrix;

use crate::aba::aba;
use crate::crba::crba;
use crate::data::DynamicsData;
use crate::error::{check_vector, DynamicsError, Result};
use crate::gravity::nonlinear_effects;

/// Factorises `data.mass_matrix` = L Lᵀ in place into
/// `data.mass_matrix_factor` (lower triangle; call [`crba()`] first). Errors
/// when M is not positive definite (a massless chain, say).
pub fn cholesky_factor(model: &Model, data: &mut DynamicsData) -> Result<()> {
    factor_spd(
        model,
        "mass matrix",
        &data.mass_matrix,
        &mut data.mass_matrix_factor,
    )
}

/// A = L Lᵀ for any symmetric positive definite nq × nq matrix `a` of
/// `model` ([`hand_kinematics::cholesky_in_place`]), into the lower triangle
/// of `l` (the upper one zeroed). Errors name `what`, the pivot and its
/// coordinate when A is not positive definite.
pub(crate) fn factor_spd(
    model: &Model,
    what: &str,
    a: &DMatrix<f64>,
    l: &mut DMatrix<f64>,
) -> Result<()> {
    l.copy_from(a);
    cholesky_in_place(l.as_mut_slice(), a.nrows(), 0.0).map_err(|pivot| {
        DynamicsError::Singular(format!(
            "{what} of `{}` (pivot {}, coordinate `{}` = {:e})",
            model.name,
            pivot.index,
            model.coordinates()[pivot.index].name,
            pivot.value
        ))
    })
}

/// Solves M x = b in place with the factor of [`cholesky_factor`]:
/// L y = b, then Lᵀ x = y. No inverse is formed. Errors when b does not
/// have the factor's size nq.
pub fn solve_with_factor(data: &DynamicsData, b: &mut [f64]) -> Result<()> {
    let n = data.mass_matrix_factor.nrows();
    hand_check::check_len("right-hand side b of solve_with_factor", n, b.len())?;
    solve_factored(&data.mass_matrix_factor, b);
    Ok(())
}

/// Solves L Lᵀ x = b in place for a factor `l` of [`factor_spd`].
pub(crate) fn solve_factored(l: &DMatrix<f64>, b: &mut [f64]) {
    cholesky_solve_in_place(l.as_slice(), l.nrows(), b);
}

/// Passive joint torques from URDF `<dynamics>`: τ_p = −Sᵀ (b θ̇ + τ_f sgn θ̇)
/// with θ̇ = S q̇, accumulated into `out` (length nq). Errors name a q̇ or
/// `out` of the wrong length or a q̇ that is not finite.
pub fn add_passive_torques(model: &Model, qd: &[f64], out: &mut [f64]) -> Result<()> {
    check_vector(model, "qd", qd)?;
    hand_check::check_len("passive torques out", model.nq(), out.len())?;
    accumulate_passive_torques(model, qd, out);
    Ok(())
}

/// [`add_passive_torques`] for callers that checked the lengths.
pub(crate) fn accumulate_passive_torques(model: &Model, qd: &[f64], out: &mut [f64]) {
    for joint in model.joints() {
        let rate = joint.coupling.ratio * qd[joint.coupling.coordinate];
        let friction = if rate > 0.0 {
            joint.dynamics.friction
        } else if rate < 0.0 {
            -joint.dynamics.friction
        } else {
            0.0
        };
        out[joint.coupling.coordinate] -=
            joint.coupling.ratio * (joint.dynamics.damping * rate + friction);
    }
}

/// q̈ for actuation τ plus the passive joint torques, for any model: by
/// [`aba()`] when the model has no couplings, otherwise from the reduced
/// mass matrix M_r = Sᵀ M S, q̈ = M_r⁻¹ (τ + τ_p − C q̇ − G) by Cholesky.
/// The result is in `data.qdd`.
pub fn forward_dynamics<'a>(
    model: &Model,
    data: &'a mut DynamicsData,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'a [f64]> {
    check_vector(model, "tau", tau)?;
    check_vector(model, "qd", qd)?;
    // τ + τ_p, in a buffer taken out of `data` while the algorithms borrow it.
    let mut total = std::mem::take(&mut data.torque_buffer);
    total.as_mut_slice().copy_from_slice(tau);
    accumulate_passive_torques(model, qd, total.as_mut_slice());
    let result = if model.has_couplings() {
        reduced_forward_dynamics(model, data, q, qd, total.as_mut_slice())
    } else {
        aba(model, data, q, qd, total.as_slice()).map(|_| ())
    };
    data.torque_buffer = total;
    result?;
    Ok(data.qdd.as_slice())
}

/// q̈ = M_r⁻¹ (τ − C q̇ − G) by CRBA + Cholesky; `tau` is overwritten.
fn reduced_forward_dynamics(
    model: &Model,
    data: &mut DynamicsData,
    q: &[f64],
    qd: &[f64],
    tau: &mut [f64],
) -> Result<()> {
    nonlinear_effects(model, data, q, qd)?;
    for (t, b) in tau.iter_mut().zip(data.tau.iter()) {
        *t -= b;
    }
    crba(model, data, q)?;
    cholesky_factor(model, data)?;
    solve_factored(&data.mass_matrix_factor, tau);
    data.qdd.as_mut_slice().copy_from_slice(tau);
    Ok(())
}
