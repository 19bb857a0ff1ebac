//! The hand in rapier without contact against dexhand's own forward
//! dynamics (an independent reference: hand-dynamics' ABA integrated by RK4
//! at a 10 µs step, with its own joint-space model of the same hand).
//! rapier's multibody integrates semi-implicitly (first order), so the
//! error at a fixed time must halve with the step.

use hand_dynamics::{IntegratorKind, Simulator};
use hand_kinematics::Model;
use hand_sim::SimWorld;
use nalgebra::Isometry3;

/// Open-loop torques τᵢ(t) = A sin(2π f t + i), the same in both
/// simulators.
fn torque(i: usize, t: f64, amplitude: f64) -> f64 {
    amplitude * (2.0 * std::f64::consts::PI * 5.0 * t + i as f64).sin()
}

/// A start posture in the middle of the limits.
fn middle(model: &Model) -> Vec<f64> {
    model
        .coordinates()
        .iter()
        .map(|c| {
            let (lo, hi) = (c.limits.lower.max(-1.0), c.limits.upper.min(1.0));
            0.5 * (lo + hi)
        })
        .collect()
}

fn reference(model: &Model, q0: &[f64], duration: f64, amplitude: f64) -> Vec<f64> {
    let mut sim = Simulator::new(model.clone(), IntegratorKind::Rk4, 1e-5).unwrap();
    sim.set_state(q0, &vec![0.0; model.nq()]).unwrap();
    sim.run(duration, |t, _q, _qd, tau| {
        for (i, slot) in tau.iter_mut().enumerate() {
            *slot = torque(i, t, amplitude);
        }
    })
    .unwrap();
    sim.q().to_vec()
}

fn rapier(model: &Model, q0: &[f64], duration: f64, amplitude: f64, dt: f64) -> Vec<f64> {
    let mut world = SimWorld::new(model.gravity(), dt).unwrap();
    let hand = world.add_hand(model, &Isometry3::identity(), q0).unwrap();
    let nq = model.nq();
    let (mut q, mut qd, mut tau) = (vec![0.0; nq], vec![0.0; nq], vec![0.0; nq]);
    let steps = (duration / dt).round() as usize;
    for k in 0..steps {
        // Zero-order hold of τ at the step's start, as the FMU holds inputs.
        let t = k as f64 * dt;
        for (i, slot) in tau.iter_mut().enumerate() {
            *slot = torque(i, t + 0.5 * dt, amplitude);
        }
        world.set_hand_torques(hand, &tau).unwrap();
        world.step().unwrap();
    }
    world.hand_state(hand, &mut q, &mut qd).unwrap();
    q
}

fn max_error(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn check_first_order(model: &Model, amplitude: f64) {
    let duration = 0.016;
    let q0 = middle(model);
    let q_ref = reference(model, &q0, duration, amplitude);
    let moved = max_error(&q_ref, &q0);
    let errors: Vec<f64> = [1e-3, 5e-4, 2.5e-4]
        .iter()
        .map(|&dt| max_error(&rapier(model, &q0, duration, amplitude, dt), &q_ref))
        .collect();
    eprintln!(
        "{}: moved {moved:.3e} rad, max |q − q_ref| at h = 1, 0.5, 0.25 ms: {:.3e} {:.3e} {:.3e} (ratios {:.2}, {:.2})",
        model.name,
        errors[0],
        errors[1],
        errors[2],
        errors[0] / errors[1],
        errors[1] / errors[2]
    );
    assert!(moved > 0.02, "the test motion is not trivial ({moved} rad)");
    assert!(
        errors[0] < 0.05 * moved,
        "{}: error {:.3e} at 1 ms",
        model.name,
        errors[0]
    );
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!(
            (1.6..2.6).contains(&ratio),
            "{}: error ratio {ratio} per halved step is not first order",
            model.name
        );
    }
}

#[test]
fn seed_hand_moves_as_dexhand_forward_dynamics_to_first_order() {
    let model = hand_kinematics::builtin::seed_hand().unwrap();
    check_first_order(&model, 0.005);
}

#[test]
fn a_coupled_finger_moves_as_dexhand_forward_dynamics_to_first_order() {
    let model = hand_kinematics::builtin::seed_finger_coupled().unwrap();
    assert!(model.has_couplings());
    check_first_order(&model, 0.005);
}
