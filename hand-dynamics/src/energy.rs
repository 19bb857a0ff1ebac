//! Kinetic and potential energy, mechanical power, and grasp energy.

use hand_check::InputError;
use hand_kinematics::Model;

use crate::data::DynamicsData;
use crate::error::{check_vector, DynamicsError, Result};
use crate::kinematic_terms::{joint_rates, update_position_terms};
use crate::spatial::Motion;

/// Kinetic energy T = ½ Σ_k v_kᵀ I_k v_k = ½ q̇ᵀ M q̇ (rotor armature
/// included: + ½ Σ armature_j θ̇_j²).
pub fn kinetic_energy(
    model: &Model,
    data: &mut DynamicsData,
    q: &[f64],
    qd: &[f64],
) -> Result<f64> {
    check_vector(model, "qd", qd)?;
    update_position_terms(model, data, q)?;
    joint_rates(model, qd, &mut data.joint_velocities);
    let mut energy = 0.0;
    for (j, joint) in model.joints().iter().enumerate() {
        let vp = joint.parent.map_or(Motion::zero(), |p| data.velocities[p]);
        let v = vp + data.subspaces[j] * data.joint_velocities[j];
        data.velocities[j] = v;
        let rate = data.joint_velocities[j];
        energy +=
            0.5 * (v.dot(&data.inertias[j].apply(&v)) + joint.dynamics.armature * rate * rate);
    }
    Ok(energy)
}

/// Potential energy of gravity V = −Σ_k m_k gᵀ c_k (zero at the base origin).
pub fn potential_energy(model: &Model, data: &mut DynamicsData, q: &[f64]) -> Result<f64> {
    update_position_terms(model, data, q)?;
    let g = model.gravity();
    Ok(-data
        .inertias
        .iter()
        .map(|i| g.dot(&i.first_moment))
        .sum::<f64>())
}

/// Mechanical power P = q̇ᵀ τ delivered by the joint torques.
pub fn mechanical_power(model: &Model, qd: &[f64], tau: &[f64]) -> Result<f64> {
    check_vector(model, "qd", qd)?;
    check_vector(model, "tau", tau)?;
    Ok(qd.iter().zip(tau).map(|(a, b)| a * b).sum())
}

/// Grasp energy E = Σ_i ∫₀ᵀ τ_i q̇_i dt of a sampled trajectory, by the
/// trapezoidal rule over the sample `times` (strictly increasing), with
/// `qd[k]` and `tau[k]` the velocities and torques at `times[k]`.
pub fn trajectory_energy(
    model: &Model,
    times: &[f64],
    qd: &[Vec<f64>],
    tau: &[Vec<f64>],
) -> Result<f64> {
    if qd.len() != times.len() || tau.len() != times.len() {
        return Err(DynamicsError::Input(InputError::LengthMismatch {
            what: "trajectory samples (qd, tau)".into(),
            expected: times.len(),
            got: qd.len().min(tau.len()),
            unit: None,
        }));
    }
    hand_check::check_finite("times", times)?;
    let mut energy = 0.0;
    let mut previous: Option<(f64, f64)> = None;
    for (k, &t) in times.iter().enumerate() {
        let power = mechanical_power(model, &qd[k], &tau[k])?;
        if let Some((t0, p0)) = previous {
            if t <= t0 {
                return Err(DynamicsError::Input(InputError::InvalidParameter {
                    what: format!("times[{k}]"),
                    reason: format!("{t} does not follow {t0}"),
                }));
            }
            energy += 0.5 * (p0 + power) * (t - t0);
        }
        previous = Some((t, power));
    }
    Ok(energy)
}
