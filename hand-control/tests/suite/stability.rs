//! Stability of the control laws as property tests on simulated
//! trajectories: the built-in hands, Allegro, LEAP and random D-H hands,
//! random gains, postures and disturbances. Each law is checked against a
//! closed form it must obey (a Lyapunov function, the linear error
//! dynamics, passivity), with the plant integrated by `hand_dynamics`'
//! RK4 (an independent implementation of M q̈ + C q̇ + G = τ).

use crate::common::{load, posture_inside, random_hand, without_passive_torques, MODELS};
use hand_control::{
    CartesianImpedance, CartesianImpedanceConfig, ComputedTorque, Controller, Pid, Reference,
    State, TipForceMap,
};
use hand_dynamics::{crba, DynamicsData, IntegratorKind, Simulator};
use hand_kinematics::{forward_kinematics, Model};
use nalgebra::{DVector, Vector3};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Diagonal gains K_p,i = ω² M_ii, K_d,i = 2 ζ ω M_ii at q: every
/// coordinate near natural frequency ω and damping ratio ζ.
fn scaled_gains(model: &Model, q: &[f64], omega: f64, zeta: f64) -> (Vec<f64>, Vec<f64>) {
    let mut data = DynamicsData::new(model);
    let m = crba(model, &mut data, q).unwrap();
    let kp = (0..model.nq()).map(|i| omega * omega * m[(i, i)]).collect();
    let kd = (0..model.nq())
        .map(|i| 2.0 * zeta * omega * m[(i, i)])
        .collect();
    (kp, kd)
}

/// ½ q̇ᵀ M(q) q̇.
fn kinetic(model: &Model, data: &mut DynamicsData, q: &[f64], qd: &[f64]) -> f64 {
    let m = crba(model, data, q).unwrap();
    let v = DVector::from_column_slice(qd);
    0.5 * v.dot(&(m * &v))
}

fn model_for(index: usize, seed: u64) -> Model {
    if index < MODELS.len() {
        load(MODELS[index])
    } else {
        random_hand(seed)
    }
}

/// PD + gravity on a fixed q_d: V = ½ q̇ᵀ M q̇ + ½ eᵀ K_p e never increases
/// along the simulated run beyond the integrator's error, and q → q_d.
fn check_pd_gravity_lyapunov(model: &Model, seed: u64) {
    let model = without_passive_torques(model);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let target = posture_inside(&model, &mut rng, 0.3);
    let start = posture_inside(&model, &mut rng, 0.3);
    let omega = rng.random_range(10.0..30.0);
    let zeta = rng.random_range(0.7..1.5);
    let (kp, kd) = scaled_gains(&model, &target, omega, zeta);
    let mut control = Pid::pd_gravity(&model, &kp, &kd).unwrap();
    let reference = Reference::hold(&model, &target).unwrap();
    let mut data = DynamicsData::new(&model);
    let dt = 0.02 / omega;
    let mut sim = Simulator::new(model.clone(), IntegratorKind::Rk4, dt).unwrap();
    sim.set_state(&start, &vec![0.0; model.nq()]).unwrap();
    let duration = 25.0 / (zeta.min(1.0) * omega);
    let run = sim
        .try_run(duration, |t, q, qd, tau| {
            control.torque(&model, &mut data, &State::new(t, q, qd), &reference, tau)
        })
        .unwrap();
    let lyapunov: Vec<f64> = run
        .q
        .iter()
        .zip(&run.qd)
        .map(|(q, qd)| {
            let spring: f64 = (0..model.nq())
                .map(|i| 0.5 * kp[i] * (target[i] - q[i]).powi(2))
                .sum();
            kinetic(&model, &mut data, q, qd) + spring
        })
        .collect();
    // The torque is held over each step (zero-order hold): against the
    // continuous law it lags by (t − t_k) τ̇, whose power q̇ᵀ K_p q̇ (t − t_k)
    // adds at most ½ h² q̇ᵀ K_p q̇ ≤ (ω h)² V per step; RK4's own error is
    // O(h⁵). A wrong law (no gravity compensation, a sign error in K_d)
    // raises V by O(h) per step.
    let v0 = lyapunov[0];
    let bound = (omega * dt).powi(2);
    for (k, w) in lyapunov.windows(2).enumerate() {
        assert!(
            w[1] - w[0] <= bound * w[0] + 1e-12 * v0,
            "{}: V rose from {:e} to {:e} at step {k} (ω {omega}, ζ {zeta}, bound {:e})",
            model.name,
            w[0],
            w[1],
            bound * w[0]
        );
    }
    let last = *lyapunov.last().unwrap();
    assert!(
        last < 1e-3 * v0,
        "{}: V(T) = {last:e}, V0 = {v0:e}",
        model.name
    );
    let max_error = |q: &[f64]| {
        q.iter()
            .zip(&target)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
    };
    let (first, final_error) = (max_error(&start), max_error(run.q.last().unwrap()));
    assert!(
        final_error < 0.03 * first,
        "{}: |q − q_d| went from {first:e} to {final_error:e}",
        model.name
    );
}

/// e(t) of ë + k_d ė + k_p e = 0 with k_p = ω², k_d = 2ζω from (e₀, ė₀).
fn linear_error(e0: f64, ed0: f64, omega: f64, zeta: f64, t: f64) -> f64 {
    let a = zeta * omega;
    if (zeta - 1.0).abs() < 1e-12 {
        (-omega * t).exp() * (e0 + (ed0 + omega * e0) * t)
    } else if zeta < 1.0 {
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        (-a * t).exp() * (e0 * (wd * t).cos() + (ed0 + a * e0) / wd * (wd * t).sin())
    } else {
        let s = omega * (zeta * zeta - 1.0).sqrt();
        let (r1, r2) = (-a + s, -a - s);
        let c1 = (ed0 - r2 * e0) / (r1 - r2);
        let c2 = e0 - c1;
        c1 * (r1 * t).exp() + c2 * (r2 * t).exp()
    }
}

/// The largest deviation of the simulated computed-torque error from the
/// closed-form solution of ë + K_d ė + K_p e = 0 on a sinusoidal reference,
/// relative to |e₀|, at step `dt`.
fn computed_torque_deviation(model: &Model, seed: u64, dt: f64) -> f64 {
    let model = without_passive_torques(model);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let centre = posture_inside(&model, &mut rng, 0.35);
    let n = model.nq();
    let range: Vec<f64> = model
        .coordinates()
        .iter()
        .map(|c| (c.limits.upper - c.limits.lower).min(2.0))
        .collect();
    let amplitude: Vec<f64> = range
        .iter()
        .map(|r| r * rng.random_range(-0.1..0.1))
        .collect();
    let frequency = rng.random_range(1.0..4.0);
    let e0: Vec<f64> = range
        .iter()
        .map(|r| r * rng.random_range(-0.05..0.05))
        .collect();
    let (omega, zeta) = (rng.random_range(15.0..40.0), rng.random_range(0.5..1.5));
    let mut control = ComputedTorque::new(
        &model,
        &vec![omega * omega; n],
        &vec![2.0 * zeta * omega; n],
    )
    .unwrap();
    let desired = |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| {
        let w = 2.0 * std::f64::consts::PI * frequency;
        for i in 0..n {
            q[i] = centre[i] + amplitude[i] * (w * t).sin();
            qd[i] = amplitude[i] * w * (w * t).cos();
            qdd[i] = -amplitude[i] * w * w * (w * t).sin();
        }
    };
    let mut reference = Reference::new(&model);
    desired(0.0, &mut reference.q, &mut reference.qd, &mut reference.qdd);
    let start: Vec<f64> = (0..n).map(|i| reference.q[i] - e0[i]).collect();
    let mut sim = Simulator::new(model.clone(), IntegratorKind::Rk4, dt).unwrap();
    sim.set_state(&start, &reference.qd).unwrap();
    let mut data = DynamicsData::new(&model);
    let run = sim
        .try_run(0.3, |t, q, qd, tau| {
            let r = &mut reference;
            desired(t, &mut r.q, &mut r.qd, &mut r.qdd);
            control.torque(&model, &mut data, &State::new(t, q, qd), r, tau)
        })
        .unwrap();
    let scale = e0.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    let mut worst = 0.0f64;
    let (mut q_ref, mut qd_ref, mut qdd_ref) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for (k, &t) in run.time.iter().enumerate() {
        desired(t, &mut q_ref, &mut qd_ref, &mut qdd_ref);
        for i in 0..n {
            let simulated = q_ref[i] - run.q[k][i];
            let expected = linear_error(e0[i], 0.0, omega, zeta, t);
            worst = worst.max((simulated - expected).abs() / scale);
        }
    }
    worst
}

/// Fingertip impedance under random external fingertip forces: the stored
/// energy E = ½ q̇ᵀ M q̇ + Σ_f ½ e_fᵀ K_f e_f never exceeds E₀ plus the work
/// the external forces did, W = Σ_k τ_ext,k · (q_{k+1} − q_k), joint-stop
/// contacts included (the stops' inelastic impacts only dissipate).
fn check_impedance_passivity(model: &Model, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let start = posture_inside(model, &mut rng, 0.3);
    let fingers = model.fingers().len();
    let mut config = CartesianImpedanceConfig::uniform(model, 0.0, 0.0);
    for f in 0..fingers {
        config.stiffness[f] = Vector3::from_fn(|_, _| rng.random_range(20.0..200.0));
        config.damping[f] = Vector3::from_fn(|_, _| rng.random_range(0.2..2.0));
    }
    let mut control = CartesianImpedance::new(model, config.clone()).unwrap();
    let mut reference = Reference::hold(model, &start).unwrap();
    for tip in &mut reference.tips {
        tip.position += Vector3::from_fn(|_, _| rng.random_range(-0.005..0.005));
    }
    let forces: Vec<Vec<Vector3<f64>>> = (0..20)
        .map(|_| {
            (0..fingers)
                .map(|_| Vector3::from_fn(|_, _| rng.random_range(-0.3..0.3)))
                .collect()
        })
        .collect();
    let mut data = DynamicsData::new(model);
    let mut plant = DynamicsData::new(model);
    let mut map = TipForceMap::new(model);
    let dt = 1e-4;
    let mut sim = Simulator::new(model.clone(), IntegratorKind::Rk4, dt).unwrap();
    sim.set_state(&start, &vec![0.0; model.nq()]).unwrap();
    let mut external_torques = Vec::new();
    let run = sim
        .try_run(0.5, |t, q, qd, tau| {
            control.torque(model, &mut data, &State::new(t, q, qd), &reference, tau)?;
            let interval = ((t / 0.025) as usize).min(forces.len() - 1);
            forward_kinematics(model, &mut plant.kinematics, q)?;
            let mut tau_ext = vec![0.0; model.nq()];
            for (f, force) in forces[interval].iter().enumerate() {
                let j = map.jacobian(model, &plant.kinematics, f)?;
                hand_control::add_transpose_force(j, force, &mut tau_ext).unwrap();
            }
            for (t, e) in tau.iter_mut().zip(&tau_ext) {
                *t += e;
            }
            external_torques.push(tau_ext);
            Ok::<(), hand_control::ControlError>(())
        })
        .unwrap();
    let mut energy = Vec::with_capacity(run.len());
    for (q, qd) in run.q.iter().zip(&run.qd) {
        forward_kinematics(model, &mut plant.kinematics, q).unwrap();
        let mut stored = kinetic(model, &mut data, q, qd);
        for (f, finger) in model.fingers().iter().enumerate() {
            let x = plant.kinematics.frame_poses[finger.tip_frame]
                .translation
                .vector;
            let e = reference.tips[f].position - x;
            stored += 0.5 * e.dot(&config.stiffness[f].component_mul(&e));
        }
        energy.push(stored);
    }
    let mut work = 0.0;
    let scale = energy[0] + 1e-6;
    for k in 1..run.len() {
        let dq = run.q[k].iter().zip(&run.q[k - 1]).map(|(b, a)| b - a);
        work += external_torques[k - 1]
            .iter()
            .zip(dq)
            .map(|(t, d)| t * d)
            .sum::<f64>();
        let excess = energy[k] - energy[0] - work;
        assert!(
            excess < 1e-3 * (scale + work.abs()),
            "{}: at t = {:.4} s the stored energy exceeds E0 + W by {excess:e} J \
             (E0 {:e}, W {work:e})",
            model.name,
            run.time[k],
            energy[0]
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn pd_gravity_energy_never_increases_and_q_converges(
        index in 0..MODELS.len() + 2,
        seed in any::<u64>(),
    ) {
        check_pd_gravity_lyapunov(&model_for(index, seed), seed);
    }

    #[test]
    fn computed_torque_error_obeys_the_linear_error_dynamics(
        index in 0..MODELS.len() + 2,
        seed in any::<u64>(),
    ) {
        let model = model_for(index, seed);
        let coarse = computed_torque_deviation(&model, seed, 4e-4);
        let fine = computed_torque_deviation(&model, seed, 1e-4);
        // The torque is held over each step: first order in dt, the error
        // ≈ ω h relative to |e₀| (ω ≤ 40 rad/s: 1.6e-2 at 0.4 ms).
        prop_assert!(coarse < 3e-2, "{}: deviation {coarse:e} |e0| at 0.4 ms", model.name);
        prop_assert!(fine < 0.35 * coarse + 1e-9, "{}: {fine:e} at 0.1 ms vs {coarse:e} at 0.4 ms",
            model.name);
    }

    #[test]
    fn fingertip_impedance_is_passive(index in 0..MODELS.len() + 2, seed in any::<u64>()) {
        check_impedance_passivity(&model_for(index, seed), seed);
    }
}
