//! The null space of a fingertip position task: joint torques that exert
//! no static force at the fingertip.

use nalgebra::{Matrix3, Vector3};

use crate::tip_forces::add_transpose_force_unchecked;

/// Regularisation λ² (m²) of (J Jᵀ + λ² 1)⁻¹ in the null-space projector
/// 1 − Jᵀ (J Jᵀ + λ² 1)⁻¹ J, whose eigenvalues λ² / (σ² + λ²) over the
/// singular values σ of J lie in [0, 1] at every posture, singular ones
/// included. 10⁻¹⁴ m² (λ = 0.1 µm) leaves a static fingertip force of
/// relative size λ² / σ² ≤ 10⁻⁸ for σ ≥ 1 mm/rad and lies far above the
/// rounding of J Jᵀ (≈ 10⁻¹⁹ m² for a 5 cm finger).
pub const NULL_SPACE_REGULARISATION: f64 = 1e-14;

/// τ ← (1 − Jᵀ (J Jᵀ + λ² 1)⁻¹ J) τ over the linear rows J of `jacobian`.
pub(crate) fn project_out_task(jacobian: &nalgebra::Matrix6xX<f64>, tau: &mut [f64]) {
    let mut jjt = Matrix3::identity() * NULL_SPACE_REGULARISATION;
    let mut j_tau = Vector3::zeros();
    for (column, &t) in jacobian.column_iter().zip(tau.iter()) {
        let c = Vector3::new(column[0], column[1], column[2]);
        jjt += c * c.transpose();
        j_tau += c * t;
    }
    // J Jᵀ + λ² 1 is symmetric positive definite.
    let Some(cholesky) = jjt.cholesky() else {
        return;
    };
    let y = -cholesky.solve(&j_tau);
    add_transpose_force_unchecked(jacobian, &y, tau);
}
