//! Computed torque under the integrator implicit in the joint damping: with
//! the term h D q̈_des the step gives Δq̇ = h q̈_des and the error obeys the
//! designed dynamics on a hand of 3 g distal links with URDF damping 0.1–0.2
//! (b h / M ≫ 1); without it the commanded acceleration is scaled by about
//! M / (M + h D) and a 1 s set-point is missed.

use hand_control::{ComputedTorque, Controller, Reference, State};
use hand_dynamics::{DynamicsData, IntegratorKind, Simulator};
use hand_kinematics::Model;

fn shadow_like() -> Model {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/fixtures/hands/shadow_like.urdf"
    );
    Model::from_urdf_file(path.as_ref()).unwrap()
}

/// Worst |q(1 s) − q_ref| over the coordinates, q_ref at 40 % of each range,
/// gravity on, 1 ms implicit steps.
fn worst_error(model: &Model, implicit_term: bool) -> f64 {
    let target: Vec<f64> = model
        .coordinates()
        .iter()
        .map(|c| c.limits.lower + 0.4 * (c.limits.upper - c.limits.lower))
        .collect();
    let reference = Reference::hold(model, &target).unwrap();
    let mut law = ComputedTorque::critically_damped(model, 20.0).unwrap();
    let h = 1e-3;
    if implicit_term {
        law.set_implicit_damping_step(h).unwrap();
    }
    let mut data = DynamicsData::new(model);
    let mut sim = Simulator::new(model.clone(), IntegratorKind::ImplicitVelocity, h).unwrap();
    sim.try_run(1.0, |t, q, qd, tau| {
        law.torque(model, &mut data, &State::new(t, q, qd), &reference, tau)
    })
    .unwrap();
    sim.q()
        .iter()
        .zip(&target)
        .map(|(q, r)| (q - r).abs())
        .fold(0.0, f64::max)
}

#[test]
fn the_implicit_damping_term_keeps_the_error_dynamics() {
    let model = shadow_like();
    let with = worst_error(&model, true);
    let without = worst_error(&model, false);
    // Critically damped at 20 rad/s from ≤ 1 rad: (1 + 20) e^{−20} ≈ 4e-8.
    assert!(with < 1e-6, "with the term: {with}");
    assert!(without > 1e-2, "without it: {without}");
    let mut law = ComputedTorque::critically_damped(&model, 20.0).unwrap();
    assert!(law.set_implicit_damping_step(-1.0).is_err());
}
