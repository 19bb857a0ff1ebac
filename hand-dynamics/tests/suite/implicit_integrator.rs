//! `IntegratorKind::ImplicitVelocity` against a tiny-step RK4 reference on
//! the seed hand and on the stiff light hand of `hand-kinematics/models/stiff_light_hand.urdf`
//! (distal links of 3 g, ~1e-7 kg·m², damping 0.1 N·m·s/rad on every joint):
//! stability where RK4 diverges, first-order convergence, energy
//! dissipation, and a stiff PD passed to the integrator as linear feedback.

use std::path::Path;

use hand_dynamics::{
    gravity, kinetic_energy, potential_energy, stable_step, DynamicsData, Integrator,
    IntegratorKind,
};
use hand_kinematics::{builtin, Model};

fn stiff_hand() -> Model {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../hand-kinematics/models/stiff_light_hand.urdf"
    );
    Model::from_urdf_file(Path::new(path)).unwrap()
}

/// Mid-range start of the stiff hand: abduction 0.1, flexion 0.6 and 0.4.
fn stiff_start(model: &Model) -> Vec<f64> {
    (0..model.nq()).map(|i| [0.1, 0.6, 0.4][i % 3]).collect()
}

/// Seed hand start: every coordinate at 40 % of its range.
fn seed_start(model: &Model) -> Vec<f64> {
    model
        .coordinates()
        .iter()
        .map(|c| c.limits.lower + 0.4 * (c.limits.upper - c.limits.lower))
        .collect()
}

/// A PD law τ = K_p (q_ref − q) − K_d q̇ (+ G(q)) evaluated once per step and
/// held over it.
#[derive(Clone, Copy)]
struct Pd<'a> {
    kp: f64,
    kd: f64,
    target: &'a [f64],
    gravity_compensation: bool,
}

/// q every millisecond (t = 1 ms … duration) from (q0, 0) with steps of
/// `h` (a divisor of 1 ms), concatenated.
fn samples(
    model: &Model,
    kind: IntegratorKind,
    h: f64,
    duration: f64,
    q0: &[f64],
    pd: Option<Pd>,
) -> Vec<f64> {
    let mut out = Vec::new();
    let mut q = q0.to_vec();
    let mut qd = vec![0.0; model.nq()];
    let mut integrator = Integrator::new(model, kind);
    let mut data = DynamicsData::new(model);
    let mut gdata = DynamicsData::new(model);
    if let Some(pd) = pd {
        let n = model.nq();
        integrator
            .set_linear_feedback(&vec![pd.kp; n], &vec![pd.kd; n])
            .unwrap();
    }
    let per_sample = (1e-3 / h).round() as usize;
    for _ in 0..(duration / 1e-3).round() as usize {
        for _ in 0..per_sample {
            step(
                model,
                &mut integrator,
                &mut data,
                &mut gdata,
                &mut q,
                &mut qd,
                h,
                pd,
            )
            .unwrap();
        }
        out.extend_from_slice(&q);
    }
    out
}

/// One step of `integrator` under the PD (if any), evaluated at the start.
#[allow(clippy::too_many_arguments)]
fn step(
    model: &Model,
    integrator: &mut Integrator,
    data: &mut DynamicsData,
    gdata: &mut DynamicsData,
    q: &mut [f64],
    qd: &mut [f64],
    h: f64,
    pd: Option<Pd>,
) -> Result<(), String> {
    let n = model.nq();
    let mut tau = vec![0.0; n];
    if let Some(pd) = pd {
        let g = gravity(model, gdata, q).map_err(|e| e.to_string())?;
        for i in 0..n {
            tau[i] = pd.kp * (pd.target[i] - q[i]) - pd.kd * qd[i];
            if pd.gravity_compensation {
                tau[i] += g[i];
            }
        }
    }
    integrator
        .step(model, data, q, qd, &tau, h)
        .map_err(|e| e.to_string())
}

/// (q, q̇) after `duration` from (q0, 0) with steps of `h`; the PD, if any,
/// is passed to the integrator as its linear feedback. `Err` as soon as a
/// step fails (a non-finite state is rejected by the next step).
fn simulate(
    model: &Model,
    kind: IntegratorKind,
    h: f64,
    duration: f64,
    q0: &[f64],
    pd: Option<Pd>,
) -> Result<(Vec<f64>, Vec<f64>), String> {
    let n = model.nq();
    let mut data = DynamicsData::new(model);
    let mut gdata = DynamicsData::new(model);
    let mut integrator = Integrator::new(model, kind);
    if let Some(pd) = pd {
        integrator
            .set_linear_feedback(&vec![pd.kp; n], &vec![pd.kd; n])
            .unwrap();
    }
    let (mut q, mut qd) = (q0.to_vec(), vec![0.0; n]);
    for _ in 0..(duration / h).round() as usize {
        step(
            model,
            &mut integrator,
            &mut data,
            &mut gdata,
            &mut q,
            &mut qd,
            h,
            pd,
        )?;
    }
    Ok((q, qd))
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Errors of the implicit step at h = 1 ms, 0.5 ms, 0.25 ms against RK4 at
/// `fine`: max over the coordinates and over the samples every 1 ms up to
/// `duration` of |q − q_ref| (rad). Also checks that RK4 at 2·fine agrees
/// with the reference to 1 % of the smallest implicit error.
fn implicit_errors(
    model: &Model,
    q0: &[f64],
    duration: f64,
    fine: f64,
    pd: Option<Pd>,
) -> Vec<f64> {
    let reference = samples(model, IntegratorKind::Rk4, fine, duration, q0, pd);
    let coarser = samples(model, IntegratorKind::Rk4, 2.0 * fine, duration, q0, pd);
    let reference_error = max_abs_diff(&reference, &coarser);
    let errors: Vec<f64> = [1e-3, 5e-4, 2.5e-4]
        .iter()
        .map(|&h| {
            let q = samples(model, IntegratorKind::ImplicitVelocity, h, duration, q0, pd);
            max_abs_diff(&q, &reference)
        })
        .collect();
    eprintln!(
        "{}: T = {duration} s, reference RK4 h = {fine:e} (vs 2h: {reference_error:.2e}), \
         implicit errors at h = 1, 0.5, 0.25 ms: {errors:?}",
        model.name
    );
    assert!(
        reference_error < 1e-2 * errors[2],
        "reference {reference_error:e}"
    );
    errors
}

fn assert_first_order(errors: &[f64]) {
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (1.6..2.5).contains(&ratio),
            "errors {errors:?}: ratio {ratio}"
        );
    }
}

#[test]
fn rk4_diverges_at_one_millisecond_on_the_stiff_hand_and_the_implicit_step_does_not() {
    let model = stiff_hand();
    let q0 = stiff_start(&model);
    // The damping rate of the distal joints is ~1e6 1/s: the explicit bound
    // is microseconds (a passive loop, k_p = k_d = 0).
    let mut data = DynamicsData::new(&model);
    let bound = stable_step(&model, &mut data, &q0, 0.0, 0.0, IntegratorKind::Rk4).unwrap();
    assert!(bound < 1e-5, "RK4 bound {bound:e}");
    // RK4 at 1 ms: the state blows up (non-finite, rejected by the next step)
    // or grows by orders of magnitude within 20 steps.
    let mut integrator = Integrator::new(&model, IntegratorKind::Rk4);
    let (mut q, mut qd) = (q0.clone(), vec![0.0; model.nq()]);
    let mut diverged = false;
    for _ in 0..20 {
        let step = integrator.step(
            &model,
            &mut data,
            &mut q,
            &mut qd,
            &vec![0.0; model.nq()],
            1e-3,
        );
        if step.is_err() || qd.iter().any(|v| !v.is_finite() || v.abs() > 1e6) {
            diverged = true;
            break;
        }
    }
    assert!(diverged, "RK4 at 1 ms stayed bounded: qd = {qd:?}");
    // The implicit step at 1 ms for 0.5 s: finite, and the slowly sagging
    // fingers move less than 0.1 rad (the damping holds them: |q̇| ≈ G / b).
    let (q, qd) = simulate(
        &model,
        IntegratorKind::ImplicitVelocity,
        1e-3,
        0.5,
        &q0,
        None,
    )
    .unwrap();
    assert!(q.iter().chain(&qd).all(|v| v.is_finite()));
    assert!(max_abs_diff(&q, &q0) < 0.1, "q {q:?}");
    assert!(qd.iter().all(|v| v.abs() < 0.1), "qd {qd:?}");
}

#[test]
fn implicit_error_on_the_stiff_hand_is_first_order() {
    let model = stiff_hand();
    let q0 = stiff_start(&model);
    // Free under gravity.
    let errors = implicit_errors(&model, &q0, 0.2, 5e-7, None);
    assert_first_order(&errors);
    // PD-held at a posture away from the start.
    let target: Vec<f64> = q0.iter().map(|q| q + 0.2).collect();
    let pd = Pd {
        kp: 0.5,
        kd: 0.01,
        target: &target,
        gravity_compensation: false,
    };
    let errors = implicit_errors(&model, &q0, 0.2, 5e-7, Some(pd));
    assert_first_order(&errors);
}

#[test]
fn implicit_error_on_the_seed_hand_is_first_order() {
    let model = builtin::seed_hand().unwrap();
    let q0 = seed_start(&model);
    // Free under gravity, over a span that keeps the fingers off their stops
    // (a stop impact is not smooth).
    let errors = implicit_errors(&model, &q0, 0.05, 1e-5, None);
    assert_first_order(&errors);
    let target: Vec<f64> = model
        .coordinates()
        .iter()
        .map(|c| c.limits.lower + 0.6 * (c.limits.upper - c.limits.lower))
        .collect();
    let pd = Pd {
        kp: 1.0,
        kd: 0.01,
        target: &target,
        gravity_compensation: true,
    };
    let errors = implicit_errors(&model, &q0, 0.2, 2e-6, Some(pd));
    assert_first_order(&errors);
}

/// E = T + V of the passive stiff hand (gravity, damping, no torque) after
/// every step of h from q0 with q̇0 = 2 rad/s on every coordinate.
fn passive_energies(h: f64, duration: f64) -> Vec<f64> {
    let model = stiff_hand();
    let n = model.nq();
    let mut data = DynamicsData::new(&model);
    let mut integrator = Integrator::new(&model, IntegratorKind::ImplicitVelocity);
    let (mut q, mut qd) = (stiff_start(&model), vec![2.0; n]);
    let energy = |q: &[f64], qd: &[f64], data: &mut DynamicsData| {
        kinetic_energy(&model, data, q, qd).unwrap() + potential_energy(&model, data, q).unwrap()
    };
    let mut out = vec![energy(&q, &qd, &mut data)];
    for _ in 0..(duration / h).round() as usize {
        integrator
            .step(&model, &mut data, &mut q, &mut qd, &vec![0.0; n], h)
            .unwrap();
        out.push(energy(&q, &qd, &mut data));
    }
    out
}

#[test]
fn passive_energy_never_increases() {
    // Backward Euler on the damping dissipates b q̇² h per step and more; the
    // explicit gravity term adds O(h²) per step, far below that on this
    // overdamped hand: E must fall at every step (slack: rounding of E).
    let mut finals = Vec::new();
    for h in [1e-3, 5e-4] {
        let e = passive_energies(h, 0.2);
        let rise = e
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::NEG_INFINITY, f64::max);
        eprintln!(
            "h = {h:e}: E0 = {:.6e} J, E(0.2 s) = {:.6e} J, largest one-step change {rise:.3e} J",
            e[0],
            e[e.len() - 1]
        );
        assert!(
            rise <= 1e-12 * e[0].abs(),
            "h = {h}: energy rose by {rise:e} J"
        );
        assert!(e[e.len() - 1] < e[0]);
        finals.push(e[e.len() - 1]);
    }
    // The dissipated energy is consistent between steps (first-order error).
    assert!(
        (finals[0] - finals[1]).abs() < 1e-3 * (finals[0] - passive_energies(1e-3, 0.0)[0]).abs()
    );
}

#[test]
fn stiff_pd_passed_as_feedback_converges_where_explicit_steps_fail() {
    let model = builtin::seed_hand().unwrap();
    let n = model.nq();
    let q0 = seed_start(&model);
    let target: Vec<f64> = model
        .coordinates()
        .iter()
        .map(|c| c.limits.lower + 0.6 * (c.limits.upper - c.limits.lower))
        .collect();
    let (kp, kd) = (50.0, 0.5);
    let pd = Pd {
        kp,
        kd,
        target: &target,
        gravity_compensation: true,
    };
    let mut data = DynamicsData::new(&model);
    for kind in [IntegratorKind::Rk4, IntegratorKind::SemiImplicitEuler] {
        let bound = stable_step(&model, &mut data, &target, kp, kd, kind).unwrap();
        assert!(bound < 1e-4, "{kind:?} bound {bound:e}");
        // The unstable loop either blows up or is thrown onto the joint
        // stops (whose inelastic impacts bound it): it never regulates.
        let result = simulate(&model, kind, 1e-3, 0.05, &q0, Some(pd));
        let failed = match &result {
            Err(_) => true,
            Ok((q, qd)) => {
                qd.iter().any(|v| !v.is_finite() || v.abs() > 1e3) || max_abs_diff(q, &target) > 0.1
            }
        };
        assert!(failed, "{kind:?} at 1 ms regulated: {result:?}");
    }
    // The implicit step's linearised map with the gains as feedback is
    // stable at 1 ms (and beyond).
    let implicit = stable_step(
        &model,
        &mut data,
        &target,
        kp,
        kd,
        IntegratorKind::ImplicitVelocity,
    )
    .unwrap();
    assert!(implicit > 1e-2, "implicit bound {implicit:e}");
    // With the gains passed as linear feedback it settles on the target
    // (gravity compensated: exact regulation) within the PD time scale.
    let (q, qd) = simulate(
        &model,
        IntegratorKind::ImplicitVelocity,
        1e-3,
        0.5,
        &q0,
        Some(pd),
    )
    .unwrap();
    let error = max_abs_diff(&q, &target);
    eprintln!("stiff PD k_p = {kp}, k_d = {kd} at 1 ms: |q − q_ref| = {error:.2e} rad after 0.5 s");
    assert!(error < 1e-6, "q {q:?}");
    assert!(qd.iter().all(|v| v.abs() < 1e-5));
    // Without the feedback the same held torque is as explicit as RK4's:
    // h k_d / λ(M) ≫ 2 diverges.
    let mut integrator = Integrator::new(&model, IntegratorKind::ImplicitVelocity);
    let (mut q, mut qd) = (q0.clone(), vec![0.0; n]);
    let mut gdata = DynamicsData::new(&model);
    let mut blew_up = false;
    for _ in 0..50 {
        if step(
            &model,
            &mut integrator,
            &mut data,
            &mut gdata,
            &mut q,
            &mut qd,
            1e-3,
            Some(pd),
        )
        .is_err()
            || qd.iter().any(|v| v.abs() > 1e3)
        {
            blew_up = true;
            break;
        }
    }
    assert!(blew_up, "held stiff PD without feedback stayed bounded");
}

#[test]
fn step_map_of_the_implicit_step_is_its_linearisation() {
    // About a PD equilibrium q* (q_ref = q* + G(q*) / k_p, so the step maps
    // (q*, 0) to itself), one implicit step with the gains as feedback, by
    // central differences, equals PdStepStability::step_map (gravity
    // stiffness explicit, damping and gains implicit). The semi-implicit
    // Euler map differs from it by ~2e3 on this hand.
    let model = stiff_hand();
    let n = model.nq();
    let (kp, kd, h) = (0.5, 0.01, 1e-3);
    let q_star = stiff_start(&model);
    let mut data = DynamicsData::new(&model);
    let g = gravity(&model, &mut data, &q_star).unwrap().to_vec();
    let target: Vec<f64> = (0..n).map(|i| q_star[i] + g[i] / kp).collect();
    let pd = Pd {
        kp,
        kd,
        target: &target,
        gravity_compensation: false,
    };
    let map = hand_dynamics::PdStepStability::new(
        &model,
        &mut data,
        &q_star,
        kp,
        kd,
        IntegratorKind::ImplicitVelocity,
    )
    .unwrap()
    .step_map(h);
    let mut integrator = Integrator::new(&model, IntegratorKind::ImplicitVelocity);
    integrator
        .set_linear_feedback(&vec![kp; n], &vec![kd; n])
        .unwrap();
    let mut gdata = DynamicsData::new(&model);
    let eps = 1e-6;
    let mut worst: f64 = 0.0;
    for j in 0..2 * n {
        let mut after = [vec![0.0; 2 * n], vec![0.0; 2 * n]];
        for (side, sign) in [1.0, -1.0].into_iter().enumerate() {
            let (mut q, mut qd) = (q_star.clone(), vec![0.0; n]);
            if j < n {
                q[j] += sign * eps;
            } else {
                qd[j - n] += sign * eps;
            }
            step(
                &model,
                &mut integrator,
                &mut data,
                &mut gdata,
                &mut q,
                &mut qd,
                h,
                Some(pd),
            )
            .unwrap();
            after[side][..n].copy_from_slice(&q);
            after[side][n..].copy_from_slice(&qd);
        }
        for i in 0..2 * n {
            let column = (after[0][i] - after[1][i]) / (2.0 * eps);
            // T Φ T⁻¹ with T = diag(1, h): both blocks of order one.
            let row_scale = if i < n { 1.0 } else { h };
            let column_scale = if j < n { 1.0 } else { 1.0 / h };
            worst = worst.max((column - map[(i, j)]).abs() * row_scale * column_scale);
        }
    }
    assert!(worst < 1e-6, "largest difference {worst:e}");
}
