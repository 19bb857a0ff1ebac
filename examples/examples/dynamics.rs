//! The three algorithms of hand-dynamics on the seed hand (20 coordinates):
//! RNEA gives τ = M(q) q̈ + C(q, q̇) q̇ + G(q) without forming M, CRBA
//! forms M, and ABA runs the other way, q̈ = M⁻¹ (τ − C q̇ − G). The check:
//! M q̈ + C q̇ + G rebuilt from CRBA, the Coriolis matrix and gravity equals
//! RNEA's τ, and ABA of that τ gives back q̈.
//!
//! `cargo run --release -p dexhand-examples --example dynamics`

use hand_dynamics::{aba, coriolis_matrix, crba, gravity, rnea, DynamicsData};
use hand_kinematics::builtin;
use nalgebra::DVector;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = builtin::seed_hand()?;
    let mut data = DynamicsData::new(&model);
    let n = model.nq();

    // A curled posture, moving: every coordinate with its own q, q̇, q̈.
    let q = DVector::from_fn(n, |i, _| 0.2 + 0.03 * i as f64);
    let qd = DVector::from_fn(n, |i, _| (0.7 * i as f64).sin());
    let qdd = DVector::from_fn(n, |i, _| 2.0 * (1.3 * i as f64).cos());

    let tau = DVector::from_column_slice(rnea(
        &model,
        &mut data,
        q.as_slice(),
        qd.as_slice(),
        qdd.as_slice(),
    )?);
    let m = crba(&model, &mut data, q.as_slice())?.clone();
    let c = coriolis_matrix(&model, &mut data, q.as_slice(), qd.as_slice())?.clone();
    let g = DVector::from_column_slice(gravity(&model, &mut data, q.as_slice())?);

    let rebuilt = &m * &qdd + &c * &qd + &g;
    let equation_error = (&rebuilt - &tau).amax();
    let qdd_aba = DVector::from_column_slice(aba(
        &model,
        &mut data,
        q.as_slice(),
        qd.as_slice(),
        tau.as_slice(),
    )?);
    let inversion_error = (&qdd_aba - &qdd).amax();

    println!("{} ({n} coordinates)", model.name);
    println!(
        "‖τ‖∞ = {:.4e} N·m, M: {n}×{n}, diagonal {:.3e} … {:.3e} kg·m²",
        tau.amax(),
        m.diagonal().min(),
        m.diagonal().max()
    );
    println!(
        "max |M q̈ + C q̇ + G − RNEA| = {equation_error:.3e} N·m, \
         max |ABA(RNEA(q̈)) − q̈| = {inversion_error:.3e} rad/s²"
    );

    if equation_error > 1e-9 || inversion_error > 1e-9 {
        return Err(format!(
            "dynamics disagree: equation {equation_error:e} N·m, inversion {inversion_error:e} rad/s²"
        )
        .into());
    }
    Ok(())
}
