//! The fixed-step integrators on a pendulum built with `ModelBuilder`
//! (closed form, order of convergence, energy behaviour) and the joint-limit
//! stop on the built-in fingers.

use hand_dynamics::{
    crba, forward_dynamics, kinetic_energy, nonlinear_effects, potential_energy, DynamicsData,
    Integrator, IntegratorKind, JointLimitStop, Simulator,
};
use hand_kinematics::Pose;
use hand_kinematics::{builtin, JointSpec, LinkInertia, Model, ModelBuilder};
use nalgebra::{Matrix3, Vector3};

const LENGTH: f64 = 0.25;
const MASS: f64 = 0.2;
const G: f64 = 9.81;

/// A point mass `MASS` at distance `LENGTH` below a horizontal hinge (x
/// axis): M = m l², G(θ) = m g l sin θ, ω₀ = √(g / l).
fn pendulum() -> Model {
    let mut b = ModelBuilder::new("pendulum");
    let mut spec = JointSpec::revolute("hinge", None, Pose::identity(), Vector3::x(), -10.0, 10.0);
    spec.inertia = LinkInertia {
        mass: MASS,
        com: Vector3::new(0.0, 0.0, -LENGTH),
        inertia: Matrix3::zeros(),
    };
    b.add_joint(spec).unwrap();
    b.build().unwrap()
}

/// θ(T) after integrating from (θ₀, 0) with `steps` steps of T / steps.
fn integrate(kind: IntegratorKind, theta0: f64, duration: f64, steps: usize) -> (f64, f64) {
    let model = pendulum();
    let mut data = DynamicsData::new(&model);
    let mut integrator = Integrator::new(&model, kind);
    let (mut q, mut v) = ([theta0], [0.0]);
    let dt = duration / steps as f64;
    for _ in 0..steps {
        integrator
            .step(&model, &mut data, &mut q, &mut v, &[0.0], dt)
            .unwrap();
    }
    (q[0], v[0])
}

#[test]
fn pendulum_model_is_the_textbook_one() {
    let model = pendulum();
    let mut data = DynamicsData::new(&model);
    let m = hand_dynamics::crba(&model, &mut data, &[0.3]).unwrap()[(0, 0)];
    assert!((m - MASS * LENGTH * LENGTH).abs() < 1e-15);
    let g = hand_dynamics::gravity(&model, &mut data, &[0.3]).unwrap()[0];
    assert!((g - MASS * G * LENGTH * 0.3f64.sin()).abs() < 1e-12);
}

#[test]
fn rk4_matches_the_small_angle_closed_form() {
    // θ(t) = θ₀ cos(ω₀ t); the nonlinearity shifts the frequency by
    // θ₀²/16 relative, i.e. ~1e-9 rad of θ after 2 s at θ₀ = 1 mrad.
    let theta0 = 1e-3;
    let omega = (G / LENGTH).sqrt();
    let model = pendulum();
    let mut data = DynamicsData::new(&model);
    let mut integrator = Integrator::new(&model, IntegratorKind::Rk4);
    let (mut q, mut v) = ([theta0], [0.0]);
    let dt = 1e-3;
    for k in 1..=2000 {
        integrator
            .step(&model, &mut data, &mut q, &mut v, &[0.0], dt)
            .unwrap();
        let t = k as f64 * dt;
        assert!(
            (q[0] - theta0 * (omega * t).cos()).abs() < 1e-8,
            "t = {t}: {} vs {}",
            q[0],
            theta0 * (omega * t).cos()
        );
        assert!((v[0] + theta0 * omega * (omega * t).sin()).abs() < 1e-7);
    }
}

/// Errors at T = 1 s from θ₀ = 1 rad (nonlinear) against RK4 at 20 000 steps.
fn errors(kind: IntegratorKind, steps: &[usize]) -> Vec<f64> {
    let (reference, _) = integrate(IntegratorKind::Rk4, 1.0, 1.0, 20_000);
    steps
        .iter()
        .map(|&n| (integrate(kind, 1.0, 1.0, n).0 - reference).abs())
        .collect()
}

#[test]
fn rk4_has_fourth_order_global_error() {
    let e = errors(IntegratorKind::Rk4, &[100, 200, 400, 800]);
    for w in e.windows(2) {
        let ratio = w[0] / w[1];
        assert!((14.0..18.0).contains(&ratio), "errors {e:?}: ratio {ratio}");
    }
}

#[test]
fn semi_implicit_euler_has_first_order_global_error() {
    let e = errors(IntegratorKind::SemiImplicitEuler, &[500, 1000, 2000, 4000]);
    for w in e.windows(2) {
        let ratio = w[0] / w[1];
        assert!((1.8..2.2).contains(&ratio), "errors {e:?}: ratio {ratio}");
    }
}

/// Semi-implicit Euler is symplectic: on the undamped pendulum its energy
/// error oscillates with an O(h) amplitude and does not grow, over 200
/// periods.
#[test]
fn semi_implicit_euler_energy_error_stays_bounded() {
    let model = pendulum();
    let mut data = DynamicsData::new(&model);
    let mut integrator = Integrator::new(&model, IntegratorKind::SemiImplicitEuler);
    let (mut q, mut v) = ([1.0], [0.0]);
    let energy = |data: &mut DynamicsData, q: &[f64], v: &[f64]| {
        kinetic_energy(&model, data, q, v).unwrap() + potential_energy(&model, data, q).unwrap()
    };
    let e0 = energy(&mut data, &q, &v);
    let scale = MASS * G * LENGTH;
    let dt = 5e-3;
    let period = 2.0 * std::f64::consts::PI * (LENGTH / G).sqrt() * 1.07; // θ₀ = 1 rad
    let steps = (200.0 * period / dt) as usize;
    let window = (10.0 * period / dt) as usize;
    let (mut first, mut last) = (0.0f64, 0.0f64);
    for k in 0..steps {
        integrator
            .step(&model, &mut data, &mut q, &mut v, &[0.0], dt)
            .unwrap();
        let error = (energy(&mut data, &q, &v) - e0).abs() / scale;
        if k < window {
            first = first.max(error);
        }
        if k >= steps - window {
            last = last.max(error);
        }
    }
    assert!(first < 0.05, "energy error {first} of m g l");
    assert!(first > 1e-4, "the error is O(h), not zero: {first}");
    assert!(last < 1.2 * first, "energy error grew: {first} → {last}");
}

/// A finger pushed by a large constant torque: every coordinate reaches its
/// upper limit, never passes it, and rests there with zero velocity.
#[test]
fn joint_limits_stop_a_finger_driven_by_a_large_torque() {
    for (name, kind) in [
        ("seed_finger", IntegratorKind::Rk4),
        ("seed_finger", IntegratorKind::SemiImplicitEuler),
        ("seed_finger_coupled", IntegratorKind::Rk4),
    ] {
        let model = builtin::by_name(name).unwrap();
        let upper = model.upper_limits();
        let lower = model.lower_limits();
        let start = model.neutral();
        let mut sim = Simulator::new(model.clone(), kind, 1e-3).unwrap();
        for sign in [1.0, -1.0] {
            sim.set_state(start.as_slice(), &vec![0.0; model.nq()])
                .unwrap();
            let traj = sim
                .run(1.0, |_, _, _, tau| {
                    tau.iter_mut().for_each(|t| *t = sign * 2.0)
                })
                .unwrap();
            for (k, q) in traj.q.iter().enumerate() {
                for i in 0..model.nq() {
                    assert!(
                        q[i] <= upper[i] && q[i] >= lower[i],
                        "{name} {kind:?}: q[{i}] = {} at sample {k}",
                        q[i]
                    );
                }
            }
            let bound = if sign > 0.0 { &upper } else { &lower };
            for i in 0..model.nq() {
                assert_eq!(sim.q()[i], bound[i], "{name} {kind:?} coordinate {i}");
                assert_eq!(sim.qd()[i], 0.0, "{name} {kind:?} coordinate {i}");
            }
        }
    }
}

#[test]
fn the_stop_impact_clamps_and_leaves_inward_velocities_of_uncoupled_coordinates() {
    // seed_finger's abduction j1 is its own block of M only when the chain
    // decouples; check the clamp and the held coordinates, and that a
    // coordinate moving inward keeps moving inward.
    let model = builtin::seed_finger().unwrap();
    let mut data = DynamicsData::new(&model);
    let mut integrator = Integrator::new(&model, IntegratorKind::Rk4);
    let up = model.upper_limits();
    let lo = model.lower_limits();
    let mut q = [up[0] + 0.1, up[1], lo[2] - 0.2, 0.5];
    let mut v = [1.0, -1.0, -2.0, 3.0];
    integrator
        .apply_stops(&model, &mut data, &mut q, &mut v)
        .unwrap();
    assert_eq!(q, [up[0], up[1], lo[2], 0.5]);
    assert!(
        v[0] <= 0.0 && v[2] >= 0.0,
        "no outward velocity on a stop: {v:?}"
    );
    // Without an outward velocity the impact changes nothing.
    let mut w = [-1.0, -1.0, 2.0, 3.0];
    integrator
        .apply_stops(&model, &mut data, &mut q, &mut w)
        .unwrap();
    assert_eq!(w, [-1.0, -1.0, 2.0, 3.0]);
}

/// The impact solves the complementarity problem of an inelastic stop, and
/// never adds kinetic energy, on random states of hands with coupled M:
/// for each coordinate i on a stop (side sᵢ) the velocity after is not
/// outward (sᵢ vᵢ ≤ 0), the impulse λ = M (v − q̇) is inward (sᵢ λᵢ ≤ 0) and
/// zero unless vᵢ = 0; off the stops λᵢ = 0; ½ vᵀ M v ≤ ½ q̇ᵀ M q̇.
#[test]
fn the_stop_impact_is_an_inelastic_projection_that_never_adds_energy() {
    let allegro = dexhand_tests::shared_path("models/allegro_hand/allegro_hand_right.urdf")
        .map(|p| Model::from_urdf_file(&p).unwrap())
        .unwrap_or_else(|e| panic!("{e}"));
    for model in [builtin::seed_hand().unwrap(), allegro] {
        let n = model.nq();
        let mut data = DynamicsData::new(&model);
        let mut integrator = Integrator::new(&model, IntegratorKind::ImplicitVelocity);
        let (lo, up) = (model.lower_limits(), model.upper_limits());
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut uniform = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut coupled_cases = 0;
        for case in 0..200 {
            // Every coordinate on a stop or inside, random velocities.
            let mut q: Vec<f64> = (0..n)
                .map(|i| match (uniform() * 3.0) as u32 {
                    0 => lo[i] - 0.01,
                    1 => up[i] + 0.01,
                    _ => lo[i] + uniform() * (up[i] - lo[i]),
                })
                .collect();
            let before: Vec<f64> = (0..n).map(|_| 4.0 * uniform() - 2.0).collect();
            let mut v = before.clone();
            integrator
                .apply_stops(&model, &mut data, &mut q, &mut v)
                .unwrap();
            let m = hand_dynamics::crba(&model, &mut data, &q).unwrap().clone();
            let (vb, va) = (
                nalgebra::DVector::from_column_slice(&before),
                nalgebra::DVector::from_column_slice(&v),
            );
            let lambda = &m * (&va - &vb);
            let scale = lambda.amax().max(1e-12);
            for i in 0..n {
                let s = if q[i] >= up[i] {
                    1.0
                } else if q[i] <= lo[i] {
                    -1.0
                } else {
                    0.0
                };
                assert!(
                    q[i] >= lo[i] && q[i] <= up[i],
                    "case {case}: q[{i}] outside"
                );
                if s == 0.0 {
                    assert!(
                        lambda[i].abs() < 1e-9 * scale,
                        "case {case}: impulse off a stop at {i}"
                    );
                } else {
                    assert!(s * v[i] <= 1e-12, "case {case}: outward v[{i}] = {}", v[i]);
                    assert!(
                        s * lambda[i] <= 1e-9 * scale,
                        "case {case}: pulling impulse at {i}"
                    );
                    assert!(
                        v[i] == 0.0 || lambda[i].abs() < 1e-9 * scale,
                        "case {case}: impulse on a moving coordinate {i}"
                    );
                }
            }
            let (e0, e1) = (vb.dot(&(&m * &vb)), va.dot(&(&m * &va)));
            assert!(e1 <= e0 * (1.0 + 1e-12), "case {case}: energy {e0} -> {e1}");
            // Cases where the projection moved a coordinate that was not zeroed.
            if (0..n).any(|i| v[i] != 0.0 && v[i] != before[i]) {
                coupled_cases += 1;
            }
        }
        assert!(
            coupled_cases > 20,
            "{}: {coupled_cases} coupled cases",
            model.name
        );
    }
}

#[test]
fn bad_integrator_input_is_named() {
    let model = builtin::seed_finger().unwrap();
    let mut data = DynamicsData::new(&model);
    let mut integrator = Integrator::new(&model, IntegratorKind::Rk4);
    let (mut q, mut v) = (vec![0.0, 0.2, 0.2, 0.2], vec![0.0; 4]);
    let mut err = |tau: &[f64], dt: f64, q: &mut Vec<f64>| {
        integrator
            .step(&model, &mut data, q, &mut v, tau, dt)
            .unwrap_err()
            .to_string()
    };
    assert!(err(&[0.0; 4], 0.0, &mut q).contains("dt"));
    assert!(err(&[0.0; 4], -1e-3, &mut q).contains("dt"));
    assert!(err(&[0.0; 4], f64::NAN, &mut q).contains("dt"));
    assert!(err(&[0.0, f64::NAN, 0.0, 0.0], 1e-3, &mut q).contains("tau"));
    assert!(err(&[0.0; 3], 1e-3, &mut q).contains("tau"));
    assert!(err(&[0.0; 4], 1e-3, &mut vec![0.0; 5]).contains("q"));
    // The state is untouched by a failed step.
    assert_eq!(q, vec![0.0, 0.2, 0.2, 0.2]);
    let other = builtin::seed_hand().unwrap();
    let mut other_data = DynamicsData::new(&other);
    let mut q20 = vec![0.0; other.nq()];
    let mut v20 = vec![0.0; other.nq()];
    let e = integrator
        .step(
            &other,
            &mut other_data,
            &mut q20,
            &mut v20,
            &vec![0.0; other.nq()],
            1e-3,
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("model coordinates"), "{e}");
    let mut stops = JointLimitStop::new(&model);
    let mut out = vec![0.0; 3];
    let e = stops
        .acceleration(&model, &mut data, &q, &[0.0; 4], &[0.0; 4], &mut out)
        .unwrap_err()
        .to_string();
    assert!(e.contains("joint-stop accelerations out"), "{e}");
}

/// The held-set accelerations satisfy the stop conditions, checked with
/// M and C q̇ + G from CRBA and RNEA: M q̈ + C q̇ + G − τ = λ is zero on the
/// free coordinates, points inward on the held ones (q̈ᵢ = 0 there), and no
/// free coordinate on a stop accelerates outward.
#[test]
fn held_coordinates_satisfy_the_stop_conditions() {
    // The hands have one block of M per finger, solved separately; the
    // biomimetic hand's couplings join joints within a finger.
    for name in [
        "seed_finger",
        "seed_finger_coupled",
        "seed_hand",
        "biomimetic_hand",
        "modular_hand",
    ] {
        let model = builtin::by_name(name).unwrap();
        let n = model.nq();
        let (lo, up) = (model.lower_limits(), model.upper_limits());
        let mut data = DynamicsData::new(&model);
        let mut stops = JointLimitStop::new(&model);
        // Alternate coordinates on their upper and lower stops, at rest,
        // under torques of both signs.
        let q: Vec<f64> = (0..n)
            .map(|i| if i % 2 == 0 { up[i] } else { lo[i] })
            .collect();
        let tau: Vec<f64> = (0..n).map(|i| 0.3 * ((i * 7 % 5) as f64 - 2.0)).collect();
        let qd = vec![0.0; n];
        let mut qdd = vec![0.0; n];
        stops
            .acceleration(&model, &mut data, &q, &qd, &tau, &mut qdd)
            .unwrap();
        let m = crba(&model, &mut data, &q).unwrap().clone();
        let h = nonlinear_effects(&model, &mut data, &q, &qd)
            .unwrap()
            .to_vec();
        let mut held = 0;
        for i in 0..n {
            let lambda: f64 = (0..n).map(|j| m[(i, j)] * qdd[j]).sum::<f64>() + h[i] - tau[i];
            let side = if i % 2 == 0 { 1.0 } else { -1.0 };
            if lo[i] == up[i] {
                continue;
            }
            if qdd[i] == 0.0 && lambda.abs() > 1e-9 {
                held += 1;
                assert!(side * lambda < 0.0, "{name}: stop {i} pulls (λ = {lambda})");
            } else {
                assert!(lambda.abs() < 1e-9, "{name}: free {i} has λ = {lambda}");
                assert!(side * qdd[i] <= 1e-12, "{name}: free {i} leaves its stop");
            }
        }
        assert!(held > 0 && held < n, "{name}: {held} of {n} held");
        // Inside the range the stops change nothing.
        let mid: Vec<f64> = (0..n).map(|i| 0.5 * (lo[i] + up[i])).collect();
        stops
            .acceleration(&model, &mut data, &mid, &qd, &tau, &mut qdd)
            .unwrap();
        let free = forward_dynamics(&model, &mut data, &mid, &qd, &tau).unwrap();
        assert_eq!(qdd, free);
    }
}
