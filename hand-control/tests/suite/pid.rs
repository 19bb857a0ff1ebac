//! The PID's integrator, anti-windup, derivative filter and time handling
//! against their closed forms, and its input checks.

use hand_control::{Controller, Pid, PidConfig, Reference, State};
use hand_dynamics::DynamicsData;
use hand_kinematics::{builtin, Model};

fn finger() -> Model {
    builtin::seed_finger().unwrap()
}

/// τ of `pid` at (t, q, q̇) for the reference q_d = `target`, q̇_d = 0.
fn call(pid: &mut Pid, model: &Model, t: f64, q: &[f64], qd: &[f64], target: &[f64]) -> Vec<f64> {
    let mut reference = Reference::new(model);
    reference.q.copy_from_slice(target);
    let mut data = DynamicsData::new(model);
    let mut tau = vec![0.0; model.nq()];
    pid.torque(
        model,
        &mut data,
        &State::new(t, q, qd),
        &reference,
        &mut tau,
    )
    .unwrap();
    tau
}

#[test]
fn integral_accumulates_the_error_and_is_clamped() {
    let model = finger();
    let mut config = PidConfig::uniform(&model, 0.0, 2.0, 0.0);
    config.integral_limit = vec![0.015; 4];
    let mut pid = Pid::new(&model, config).unwrap();
    let (q, qd, target) = ([0.0; 4], [0.0; 4], [0.0, 0.01, -0.02, 0.0]);
    // Backward Euler: after k calls dt apart, I = k dt e (first call Δt = 0).
    for k in 0..=100 {
        let tau = call(&mut pid, &model, k as f64 * 1e-2, &q, &qd, &target);
        let expected = |e: f64| 2.0 * (k as f64 * 1e-2 * e).clamp(-0.015, 0.015);
        assert!(
            (tau[1] - expected(0.01)).abs() < 1e-12,
            "step {k}: {}",
            tau[1]
        );
        assert!(
            (tau[2] - expected(-0.02)).abs() < 1e-12,
            "step {k}: {}",
            tau[2]
        );
    }
    assert!((pid.integral()[1] - 0.01).abs() < 1e-12); // 1 s × 0.01 rad
    assert!((pid.integral()[2] + 0.015).abs() < 1e-15); // clamped
}

#[test]
fn saturated_output_stops_the_integral_from_winding_up() {
    let model = finger();
    let mut config = PidConfig::uniform(&model, 1.0, 10.0, 0.0);
    config.torque_limit = vec![0.05; 4];
    let mut pid = Pid::new(&model, config).unwrap();
    let (q, qd) = ([0.0; 4], [0.0; 4]);
    // K_p e = 0.1 > τ_max: saturated from the start, so I stays 0.
    for k in 0..50 {
        let tau = call(
            &mut pid,
            &model,
            k as f64 * 1e-2,
            &q,
            &qd,
            &[0.0, 0.1, 0.0, 0.0],
        );
        assert_eq!(tau[1], 0.05);
    }
    assert_eq!(pid.integral()[1], 0.0);
    // Once the error reverses, the output leaves the limit at once (no
    // wound-up integral to unwind): τ = K_p e + K_i Δt e.
    let tau = call(&mut pid, &model, 0.5, &q, &qd, &[0.0, -0.01, 0.0, 0.0]);
    assert!(
        (tau[1] - (-0.01 - 10.0 * 0.01 * 0.01)).abs() < 1e-12,
        "{}",
        tau[1]
    );
}

#[test]
fn derivative_filter_is_the_exact_first_order_lag() {
    let model = finger();
    let mut config = PidConfig::uniform(&model, 0.0, 0.0, 1.0);
    config.derivative_time_constant = 0.02;
    let mut pid = Pid::new(&model, config).unwrap();
    let q = [0.0; 4];
    // Rate 0 at t = 0, then a step to q̇ = −1 (ė = 1): ė_f = 1 − e^{−t/T_f}
    // for any step size.
    call(&mut pid, &model, 0.0, &q, &[0.0; 4], &q);
    let mut t = 0.0;
    for dt in [1e-3, 5e-3, 2e-4, 1e-2, 3e-3] {
        t += dt;
        let tau = call(&mut pid, &model, t, &q, &[-1.0; 4], &q);
        let expected = 1.0 - (-t / 0.02f64).exp();
        assert!(
            (tau[0] - expected).abs() < 1e-14,
            "t = {t}: {} vs {expected}",
            tau[0]
        );
    }
    // Held long enough, ė_f reaches ė.
    let tau = call(&mut pid, &model, t + 1.0, &q, &[-1.0; 4], &q);
    assert!((tau[0] - 1.0).abs() < 1e-15);
}

#[test]
fn a_call_at_the_same_time_changes_nothing_and_time_must_not_go_back() {
    let model = finger();
    let mut config = PidConfig::uniform(&model, 0.5, 3.0, 0.1);
    config.derivative_time_constant = 0.01;
    let mut pid = Pid::new(&model, config).unwrap();
    let (q, qd, target) = ([0.0, 0.2, 0.1, 0.0], [0.1; 4], [0.0, 0.3, 0.3, 0.1]);
    call(&mut pid, &model, 0.0, &q, &qd, &target);
    let first = call(&mut pid, &model, 0.01, &q, &qd, &target);
    let again = call(&mut pid, &model, 0.01, &q, &qd, &target);
    assert_eq!(first, again);
    let mut data = DynamicsData::new(&model);
    let mut tau = [0.0; 4];
    let reference = Reference::new(&model);
    let err = pid
        .torque(
            &model,
            &mut data,
            &State::new(0.005, &q, &qd),
            &reference,
            &mut tau,
        )
        .unwrap_err()
        .to_string();
    assert!(err.contains("earlier than the previous call"), "{err}");
    pid.reset();
    assert!(pid
        .torque(
            &model,
            &mut data,
            &State::new(0.005, &q, &qd),
            &reference,
            &mut tau
        )
        .is_ok());
    assert_eq!(pid.integral(), &[0.0; 4]);
}

#[test]
fn bad_gains_and_inputs_are_errors_naming_the_item() {
    let model = finger();
    let message = |config: PidConfig| Pid::new(&model, config).unwrap_err().to_string();
    let mut config = PidConfig::uniform(&model, 1.0, 0.0, 0.1);
    config.kp[2] = f64::NAN;
    assert!(message(config).contains("PID gain kp[2]"));
    let mut config = PidConfig::uniform(&model, 1.0, 0.0, 0.1);
    config.kd[0] = -1.0;
    assert!(message(config).contains("PID gain kd[0]"));
    let mut config = PidConfig::uniform(&model, 1.0, 0.0, 0.1);
    config.ki.pop();
    let m = message(config);
    assert!(
        m.contains("PID gain ki") && m.contains("length 3, expected 4"),
        "{m}"
    );
    let mut config = PidConfig::uniform(&model, 1.0, 0.0, 0.1);
    config.torque_limit[1] = 0.0;
    assert!(message(config).contains("PID torque_limit[1]"));
    let mut config = PidConfig::uniform(&model, 1.0, 0.0, 0.1);
    config.derivative_time_constant = f64::INFINITY;
    assert!(message(config).contains("derivative_time_constant"));

    let mut pid = Pid::pd(&model, &[1.0; 4], &[0.1; 4]).unwrap();
    let mut data = DynamicsData::new(&model);
    let mut reference = Reference::new(&model);
    let (q, qd) = ([0.0; 4], [0.0; 4]);
    let mut tau = [0.0; 4];
    let mut run = |pid: &mut Pid, q: &[f64], reference: &Reference, tau: &mut [f64]| {
        pid.torque(&model, &mut data, &State::new(0.0, q, &qd), reference, tau)
            .unwrap_err()
            .to_string()
    };
    assert!(
        run(&mut pid, &[0.0, f64::NAN, 0.0, 0.0], &reference, &mut tau)
            .contains("state q is not finite (entry 1 = NaN)")
    );
    assert!(run(&mut pid, &[0.0; 3], &reference, &mut tau).contains("state q"));
    assert!(run(&mut pid, &q, &reference, &mut [0.0; 5]).contains("torque buffer tau"));
    reference.qd[3] = f64::INFINITY;
    assert!(run(&mut pid, &q, &reference, &mut tau)
        .contains("reference qd is not finite (entry 3 = inf)"));
    let other = builtin::seed_hand().unwrap();
    let err = pid
        .torque(
            &other,
            &mut DynamicsData::new(&other),
            &State::new(0.0, &q, &qd),
            &reference,
            &mut tau,
        )
        .unwrap_err()
        .to_string();
    assert!(err.contains("built for 4"), "{err}");
}
