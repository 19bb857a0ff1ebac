//! The dynamics that `dexhand eval` writes per state: M, C, G, the nonlinear
//! effects, RNEA, forward dynamics and the energies, from `hand-dynamics`.

use hand_dynamics::{
    coriolis_matrix, crba, forward_dynamics, gravity, kinetic_energy, nonlinear_effects,
    potential_energy, rnea, DynamicsData, Result,
};
use hand_kinematics::Model;
use nalgebra::DMatrix;

use crate::output::{DynamicsRecord, StateInput};

/// An n × n matrix as n rows.
pub fn square_rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter()
        .map(|row| row.iter().copied().collect())
        .collect()
}

/// The dynamics of `state` (q̇, q̈ = 0 when absent): M(q), C(q, q̇), G(q),
/// C q̇ + G, τ = RNEA(q, q̇, q̈), q̈ = FD(q, q̇, τ) when τ is given, T and V.
/// Errors name the bad vector (length, NaN) or a singular mass matrix.
pub fn evaluate_dynamics(
    model: &Model,
    data: &mut DynamicsData,
    state: &StateInput,
) -> Result<DynamicsRecord> {
    let zeros = vec![0.0; model.nq()];
    let q = state.q.as_slice();
    let qd = state.qd.as_deref().unwrap_or(&zeros);
    let qdd = state.qdd.as_deref().unwrap_or(&zeros);
    let mass_matrix = square_rows(crba(model, data, q)?);
    let coriolis_matrix = square_rows(coriolis_matrix(model, data, q, qd)?);
    let gravity = gravity(model, data, q)?.to_vec();
    let nonlinear_effects = nonlinear_effects(model, data, q, qd)?.to_vec();
    let tau_rnea = rnea(model, data, q, qd, qdd)?.to_vec();
    let qdd_forward_dynamics = match &state.tau {
        Some(tau) => Some(forward_dynamics(model, data, q, qd, tau)?.to_vec()),
        None => None,
    };
    Ok(DynamicsRecord {
        mass_matrix,
        coriolis_matrix,
        gravity,
        nonlinear_effects,
        tau_rnea,
        qdd_forward_dynamics,
        kinetic_energy: kinetic_energy(model, data, q, qd)?,
        potential_energy: potential_energy(model, data, q)?,
    })
}
