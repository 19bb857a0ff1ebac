//! Analytic derivatives of the forward dynamics.

use hand_kinematics::Model;
use nalgebra::DMatrix;

use crate::crba::crba;
use crate::data::DynamicsData;
use crate::error::Result;
use crate::forward_dynamics::{cholesky_factor, forward_dynamics, solve_factored};
use crate::rnea_derivatives::rnea_derivatives;

/// ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂τ of [`forward_dynamics()`], q̈ = M⁻¹ (τ + τ_p − C q̇ − G)
/// with the passive torques τ_p = −Sᵀ (b θ̇ + τ_f sgn θ̇) and armature in M (on a
/// model without couplings or passive torques, the derivatives of [`crate::aba()`]).
/// Differentiating M q̈ = τ + τ_p − C q̇ − G at the q̈ it returns:
/// ∂q̈/∂q = −M⁻¹ ∂τ/∂q, ∂q̈/∂q̇ = −M⁻¹ (∂τ/∂q̇ + Sᵀ B S), ∂q̈/∂τ = M⁻¹, with
/// ∂τ/∂q, ∂τ/∂q̇ those of [`crate::rnea_derivatives`] at (q, q̇, q̈), B = diag(b)
/// the joint damping, and the friction's derivative 0 (it is constant for
/// θ̇ ≠ 0). M⁻¹ comes from the Cholesky factor of [`crba()`]'s M. The results are
/// `data.dqdd_dq`, `data.dqdd_dqd`, `data.dqdd_dtau`; `data.qdd` holds q̈ and
/// `data.dtau_dq`, `data.dtau_dqd` the RNEA derivatives. Errors name a q, q̇
/// or τ of the wrong length or not finite, or a singular M.
pub fn forward_dynamics_derivatives<'a>(
    model: &Model,
    data: &'a mut DynamicsData,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<(&'a DMatrix<f64>, &'a DMatrix<f64>, &'a DMatrix<f64>)> {
    data.check_model(model)?;
    forward_dynamics(model, data, q, qd, tau)?;
    // q̈ taken out of `data` while the RNEA derivatives borrow it.
    let qdd = std::mem::take(&mut data.qdd);
    let result = rnea_derivatives(model, data, q, qd, qdd.as_slice()).map(|_| ());
    data.qdd = qdd;
    result?;
    if !model.has_couplings() {
        // With couplings, forward_dynamics has factorised M already.
        crba(model, data, q)?;
        cholesky_factor(model, data)?;
    }
    let minv = &mut data.dqdd_dtau;
    minv.fill_with_identity();
    for mut column in minv.column_iter_mut() {
        solve_factored(&data.mass_matrix_factor, column.as_mut_slice());
    }
    negated_product(&data.dqdd_dtau, &data.dtau_dq, &mut data.dqdd_dq);
    negated_product(&data.dqdd_dtau, &data.dtau_dqd, &mut data.dqdd_dqd);
    for joint in model.joints() {
        let (c, r, b) = (
            joint.coupling.coordinate,
            joint.coupling.ratio,
            joint.dynamics.damping,
        );
        if b != 0.0 {
            // −M⁻¹ Sᵀ B S: column c of M⁻¹ times r² b.
            let scale = -r * r * b;
            for i in 0..model.nq() {
                data.dqdd_dqd[(i, c)] += scale * data.dqdd_dtau[(i, c)];
            }
        }
    }
    Ok((&data.dqdd_dq, &data.dqdd_dqd, &data.dqdd_dtau))
}

/// out = −A B, column by column (out_c = −Σ_k A_k B_kc), skipping the zero
/// entries of B: the derivatives of a hand couple only the joints of one
/// branch. Allocates nothing (nalgebra's `gemm` packs through a buffer).
fn negated_product(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    out.as_mut_slice().fill(0.0);
    for (b_column, mut out_column) in b.column_iter().zip(out.column_iter_mut()) {
        for (k, &b_kc) in b_column.iter().enumerate() {
            if b_kc != 0.0 {
                out_column.axpy(-b_kc, &a.column(k), 1.0);
            }
        }
    }
}
