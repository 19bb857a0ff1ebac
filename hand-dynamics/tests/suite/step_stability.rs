//! The largest stable step of a PD-controlled hand (`stable_step`): its
//! one-step map against central differences of the real integrator step
//! (gravity and damping included), the bound against the closed form of the
//! sampled PD on M without gravity and damping, and against simulation
//! (stable just below the bound, divergent just above);
//! and the rotor armature of the built-in seed models, which makes the
//! seed_hand under k_p = 1 N·m/rad, k_d = 0.01 N·m·s/rad usable with RK4 at
//! 1 ms.

use hand_dynamics::{
    crba, gravity, stable_step, DynamicsData, HeldLaw, IntegratorKind, PdStepStability, Simulator,
};
use hand_kinematics::{builtin, HandFile, JointDynamics, Model};
use nalgebra::Vector3;

const ARMATURE: f64 = 1e-5;

/// A mid-range posture of the seed_hand (every joint away from its limits).
fn mid_posture(model: &Model) -> Vec<f64> {
    model
        .coordinates()
        .iter()
        .map(|c| 0.5 * (c.limits.lower + c.limits.upper) + 0.05)
        .collect()
}

fn without_armature(model: &Model) -> Model {
    let mut bare = model.clone();
    for j in 0..bare.nj() {
        let d = bare.joints()[j].dynamics;
        bare.set_joint_dynamics(j, JointDynamics { armature: 0.0, ..d })
            .unwrap();
    }
    bare
}

fn smallest_mass_eigenvalue(model: &Model, q: &[f64]) -> f64 {
    let mut data = DynamicsData::new(model);
    let m = crba(model, &mut data, q).unwrap().clone();
    m.symmetric_eigen().eigenvalues.min()
}

#[test]
fn seed_models_carry_the_motor_armature() {
    for name in ["seed_finger", "seed_finger_coupled", "seed_hand"] {
        let model = builtin::by_name(name).unwrap();
        assert!(
            model
                .joints()
                .iter()
                .all(|j| j.dynamics.armature == ARMATURE),
            "{name}"
        );
    }
    // The armature is on M's diagonal: M − M_bare = diag(armature).
    let model = builtin::seed_finger().unwrap();
    let q = [0.1, 0.4, 0.3, 0.2];
    let mut data = DynamicsData::new(&model);
    let m = crba(&model, &mut data, &q).unwrap().clone();
    let bare = without_armature(&model);
    let mut bare_data = DynamicsData::new(&bare);
    let m_bare = crba(&bare, &mut bare_data, &q).unwrap().clone();
    let diff = m - m_bare;
    assert!((diff - nalgebra::DMatrix::identity(4, 4) * ARMATURE).amax() < 1e-18);
}

#[test]
fn negative_armature_in_a_hand_file_is_an_error() {
    let mut file: HandFile = builtin::hand_file("seed_finger").unwrap();
    file.fingers[0].joints[2].armature = Some(-1e-6);
    let msg = file.to_model().unwrap_err().to_string();
    assert!(
        msg.contains("finger `finger` row 3") && msg.contains("armature"),
        "{msg}"
    );
}

/// Without gravity and damping the bound has a closed form: RK4 (exact on
/// the double integrator) with the torque held is stable for
/// h < min(2 λ_min(M) / k_d, 2 k_d / k_p); semi-implicit Euler for
/// k_p μ h² + 2 k_d μ h < 4 with μ = 1 / λ_min(M).
#[test]
fn bound_matches_the_closed_form_without_gravity() {
    for (name, armature) in [
        ("seed_hand", true),
        ("seed_hand", false),
        ("seed_finger", true),
    ] {
        let mut model = builtin::by_name(name).unwrap();
        if !armature {
            model = without_armature(&model);
        }
        model.set_gravity(Vector3::zeros()).unwrap();
        let q = mid_posture(&model);
        let lambda_min = smallest_mass_eigenvalue(&model, &q);
        let mu = 1.0 / lambda_min;
        let mut data = DynamicsData::new(&model);
        for (kp, kd) in [(1.0, 0.01), (1.0, 5e-4), (10.0, 0.002), (0.05, 1e-3)] {
            let rk4 = stable_step(&model, &mut data, &q, kp, kd, IntegratorKind::Rk4).unwrap();
            let expected = (2.0 * lambda_min / kd).min(2.0 * kd / kp);
            assert!(
                (rk4 / expected - 1.0).abs() < 1e-4,
                "{name} armature {armature} k_p {kp} k_d {kd}: RK4 {rk4:e} vs {expected:e}"
            );
            let euler = stable_step(
                &model,
                &mut data,
                &q,
                kp,
                kd,
                IntegratorKind::SemiImplicitEuler,
            )
            .unwrap();
            let (a, b) = (kp * mu, kd * mu);
            let expected = (-2.0 * b + (4.0 * b * b + 16.0 * a).sqrt()) / (2.0 * a);
            assert!(
                (euler / expected - 1.0).abs() < 1e-4,
                "{name} armature {armature} k_p {kp} k_d {kd}: Euler {euler:e} vs {expected:e}"
            );
            println!(
                "{name} armature {armature}: k_p {kp} k_d {kd}: RK4 h* = {rk4:.3e} s, \
                 Euler h* = {euler:.3e} s (λ_min(M) = {lambda_min:.3e} kg·m²)"
            );
        }
    }
}

/// Runs the PD from q_ref + 0.01 for `steps` steps of `dt`; returns the
/// largest |q̇| over the last tenth of the run and the largest over the
/// first 10 steps (∞ when a step fails or q̇ is not finite). A divergent run
/// grows until the joint stops cap it, far above its first steps.
fn speeds(
    model: &Model,
    kind: IntegratorKind,
    dt: f64,
    kp: f64,
    kd: f64,
    steps: usize,
) -> (f64, f64) {
    let q_ref = mid_posture(model);
    let mut sim = Simulator::new(model.clone(), kind, dt).unwrap();
    let q0: Vec<f64> = q_ref.iter().map(|q| q + 0.01).collect();
    sim.set_state(&q0, &vec![0.0; model.nq()]).unwrap();
    let (mut head, mut tail) = (0.0f64, 0.0f64);
    for k in 0..steps {
        let tau: Vec<f64> = sim
            .q()
            .iter()
            .zip(sim.qd())
            .zip(&q_ref)
            .map(|((q, qd), r)| kp * (r - q) - kd * qd)
            .collect();
        if sim.step(&tau).is_err() {
            return (f64::INFINITY, f64::INFINITY);
        }
        let v = sim.qd().iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if !v.is_finite() {
            return (f64::INFINITY, f64::INFINITY);
        }
        if k < 10 {
            head = head.max(v);
        } else if k >= steps - steps / 10 {
            tail = tail.max(v);
        }
    }
    (tail, head)
}

/// Last-tenth over first-steps speed of [`speeds`].
fn growth(model: &Model, kind: IntegratorKind, dt: f64, kp: f64, kd: f64, steps: usize) -> f64 {
    let (tail, head) = speeds(model, kind, dt, kp, kd, steps);
    tail / head
}

/// The bound separates stable from divergent simulations of the full
/// nonlinear seed_hand (gravity, joint stops, Coriolis): 0.9 h* settles,
/// 1.1 h* grows.
#[test]
fn bound_predicts_stability_below_and_divergence_above() {
    let model = builtin::seed_hand().unwrap();
    let q = mid_posture(&model);
    let mut data = DynamicsData::new(&model);
    for (kind, kp, kd) in [
        (IntegratorKind::Rk4, 1.0, 0.01),
        (IntegratorKind::Rk4, 1.0, 5e-4),
        (IntegratorKind::SemiImplicitEuler, 1.0, 0.01),
    ] {
        let pd = PdStepStability::new(&model, &mut data, &q, kp, kd, kind).unwrap();
        let h = pd.stable_step().unwrap();
        assert!(pd.spectral_radius(0.9 * h).unwrap() < 1.0);
        assert!(pd.spectral_radius(1.1 * h).unwrap() > 1.0);
        let steps = 3000;
        let below = growth(&model, kind, 0.9 * h, kp, kd, steps);
        let above = growth(&model, kind, 1.1 * h, kp, kd, steps);
        println!(
            "{kind:?} k_p {kp} k_d {kd}: h* = {h:.4e} s; max |q̇| over the last \
             tenth of {steps} steps / over the first 10: {below:.2e} at 0.9 h*, {above:.2e} at 1.1 h*"
        );
        assert!(below < 0.5, "{kind:?} {kp} {kd}: 0.9 h*: growth {below:e}");
        assert!(above > 2.0, "{kind:?} {kp} {kd}: 1.1 h*: growth {above:e}");
    }
}

/// seed_hand under PD k_p = 1 N·m/rad, k_d = 0.01 N·m·s/rad
/// with gravity compensation, RK4 at dt = 1 ms, reaches the set-point; the
/// same hand without the armature diverges at that step.
#[test]
fn seed_hand_pd_with_rk4_at_one_millisecond_converges() {
    let (kp, kd, dt) = (1.0, 0.01, 1e-3);
    let model = builtin::seed_hand().unwrap();
    let q_ref = mid_posture(&model);
    let mut data = DynamicsData::new(&model);
    let h = stable_step(&model, &mut data, &q_ref, kp, kd, IntegratorKind::Rk4).unwrap();
    assert!(h > 1.5 * dt, "h* = {h:e}");

    let mut sim = Simulator::new(model.clone(), IntegratorKind::Rk4, dt).unwrap();
    let mut g_data = DynamicsData::new(&model);
    let traj = sim
        .run(1.0, |_t, q, qd, tau| {
            let g = gravity(&model, &mut g_data, q).unwrap();
            for i in 0..q.len() {
                tau[i] = kp * (q_ref[i] - q[i]) - kd * qd[i] + g[i];
            }
        })
        .unwrap();
    let peak = traj.qd.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    // Bounded: from neutral to the mid posture (≈ 0.8 rad) the fastest
    // joint peaks near ω Δq with ω = √(k_p / M_ii) ≈ 300 rad/s.
    assert!(peak.is_finite() && peak < 300.0, "peak |q̇| = {peak}");
    let error = sim
        .q()
        .iter()
        .zip(&q_ref)
        .fold(0.0f64, |m, (q, r)| m.max((q - r).abs()));
    let speed = sim.qd().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    println!("seed_hand RK4 1 ms: h* = {h:.3e} s, final |q − q_ref| {error:.2e}, |q̇| {speed:.2e}, peak |q̇| {peak:.2}");
    assert!(
        error < 1e-9 && speed < 1e-8,
        "error {error:e}, speed {speed:e}"
    );

    let bare = without_armature(&model);
    let mut bare_data = DynamicsData::new(&bare);
    let h_bare = stable_step(&bare, &mut bare_data, &q_ref, kp, kd, IntegratorKind::Rk4).unwrap();
    println!("without armature: h* = {h_bare:.3e} s");
    assert!(h_bare < 0.1 * dt, "h* = {h_bare:e}");
    let (tail, head) = speeds(&bare, IntegratorKind::Rk4, dt, kp, kd, 1000);
    println!(
        "without armature at 1 ms: max |q̇| {head:.2e} in the first 10 steps, {tail:.2e} at the end"
    );
    // Against the armed hand's peak of ≈ 80 rad/s and its rest at the end:
    // non-physical speeds at once, and no rest (the stops cap the growth).
    assert!(head > 1e3 && tail > 1e2, "max |q̇| {head:e}, then {tail:e}");
}

#[test]
fn degenerate_gains_and_bad_input() {
    let model = builtin::seed_finger().unwrap();
    let mut data = DynamicsData::new(&model);
    let q = mid_posture(&model);
    // A held P controller (k_d = 0) is unstable at every step.
    let msg = stable_step(&model, &mut data, &q, 1.0, 0.0, IntegratorKind::Rk4)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("unstable at every step") && msg.contains("held over each step"),
        "{msg}"
    );
    // k_p far below the gravity stiffness: the continuous loop is unstable
    // (about an upright posture, with gravity one way or the other).
    let toppling = [1.0, -1.0].iter().any(|sign| {
        let mut flipped = model.clone();
        flipped.set_gravity(model.gravity() * *sign).unwrap();
        let mut data = DynamicsData::new(&flipped);
        match stable_step(&flipped, &mut data, &q, 1e-6, 1e-3, IntegratorKind::Rk4) {
            Err(e) => e
                .to_string()
                .contains("continuous closed loop itself is unstable"),
            Ok(_) => false,
        }
    });
    assert!(toppling);
    // Without feedback the message speaks of the hand itself, not of a PD
    // with zero gains.
    let passive: Vec<String> = [1.0, -1.0]
        .iter()
        .filter_map(|sign| {
            let mut flipped = model.clone();
            flipped.set_gravity(model.gravity() * *sign).unwrap();
            let mut data = DynamicsData::new(&flipped);
            stable_step(&flipped, &mut data, &q, 0.0, 0.0, IntegratorKind::Rk4)
                .err()
                .map(|e| e.to_string())
        })
        .collect();
    assert!(!passive.is_empty());
    for msg in &passive {
        assert!(
            msg.starts_with("the hand without feedback")
                && msg.contains("the hand's own dynamics are unstable")
                && !msg.contains("k_p"),
            "{msg}"
        );
    }
    // No gains, no gravity, no damping: no stability limit.
    let mut free = model.clone();
    free.set_gravity(Vector3::zeros()).unwrap();
    let mut free_data = DynamicsData::new(&free);
    let h = stable_step(&free, &mut free_data, &q, 0.0, 0.0, IntegratorKind::Rk4).unwrap();
    assert_eq!(h, f64::INFINITY);
    for (kp, kd, what) in [
        (-1.0, 0.01, "k_p"),
        (1.0, f64::NAN, "k_d"),
        (f64::INFINITY, 0.01, "k_p"),
    ] {
        let msg = stable_step(&model, &mut data, &q, kp, kd, IntegratorKind::Rk4)
            .unwrap_err()
            .to_string();
        assert!(msg.contains(what), "{msg}");
    }
    let msg = stable_step(&model, &mut data, &q[..3], 1.0, 0.01, IntegratorKind::Rk4)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("q has length"), "{msg}");
    let pd = PdStepStability::new(&model, &mut data, &q, 1.0, 0.01, IntegratorKind::Rk4).unwrap();
    assert!(pd.spectral_radius(0.0).is_err());
    assert!(pd.spectral_radius(f64::NAN).is_err());
}

/// Φ(h) is the linearisation of `Integrator::step` under the held PD, checked
/// by central differences of the real integrator about an equilibrium
/// (τ = G(q₀) − k_p δq − k_d δq̇), on the seed finger with gravity and with
/// passive damping added, for both integrators.
#[test]
fn step_map_is_the_linearised_integrator_step() {
    let mut model = builtin::seed_finger().unwrap();
    for (j, b) in [0.002, 0.001, 0.0005, 0.0002].into_iter().enumerate() {
        let d = model.joints()[j].dynamics;
        model
            .set_joint_dynamics(j, JointDynamics { damping: b, ..d })
            .unwrap();
    }
    let n = model.nq();
    let q0 = [0.1, 0.6, 0.5, 0.4];
    let mut data = DynamicsData::new(&model);
    let g0 = gravity(&model, &mut data, &q0).unwrap().to_vec();
    let (kp, kd, h) = (1.0, 0.01, 1e-3);
    for kind in [IntegratorKind::Rk4, IntegratorKind::SemiImplicitEuler] {
        let phi = PdStepStability::new(&model, &mut data, &q0, kp, kd, kind)
            .unwrap()
            .step_map(h);
        let mut integrator = hand_dynamics::Integrator::new(&model, kind);
        let mut step = |dx: &[f64]| -> Vec<f64> {
            let mut q: Vec<f64> = (0..n).map(|i| q0[i] + dx[i]).collect();
            let mut qd: Vec<f64> = dx[n..].to_vec();
            let tau: Vec<f64> = (0..n)
                .map(|i| g0[i] - kp * dx[i] - kd * dx[n + i])
                .collect();
            integrator
                .step(&model, &mut data, &mut q, &mut qd, &tau, h)
                .unwrap();
            (0..n).map(|i| q[i] - q0[i]).chain(qd).collect()
        };
        let eps = 1e-6;
        let mut worst = 0.0f64;
        for c in 0..2 * n {
            let mut dx = vec![0.0; 2 * n];
            dx[c] = eps;
            let plus = step(&dx);
            dx[c] = -eps;
            let minus = step(&dx);
            for r in 0..2 * n {
                let fd = (plus[r] - minus[r]) / (2.0 * eps);
                worst = worst.max((fd - phi[(r, c)]).abs() / phi.amax());
            }
        }
        println!("{kind:?}: |Φ − Φ_fd| / |Φ| = {worst:e}");
        assert!(worst < 1e-6, "{kind:?}: {worst:e}");
    }
}

/// Computed torque held over a step, without gravity and damping: M⁻¹ K_p
/// = k_p 1 and M⁻¹ K_d = k_d 1 whatever M, so the closed form of the sampled
/// PD on a unit mass gives RK4 h* = min(2 / k_d, 2 k_d / k_p) on every hand
/// (0.05 s at k_p = 400 1/s², k_d = 40 1/s), far above the bound of PD with
/// the same loop designed on the passive hand's lightest mode.
#[test]
fn computed_torque_is_judged_on_its_error_dynamics() {
    for name in ["seed_finger", "seed_hand"] {
        let mut model = builtin::by_name(name).unwrap();
        model.set_gravity(Vector3::zeros()).unwrap();
        for j in 0..model.nj() {
            let d = model.joints()[j].dynamics;
            model
                .set_joint_dynamics(j, JointDynamics { damping: 0.0, ..d })
                .unwrap();
        }
        let n = model.nq();
        let q = mid_posture(&model);
        let mut data = DynamicsData::new(&model);
        for (kp, kd) in [(400.0, 40.0), (400.0, 10.0)] {
            let (kp_all, kd_all) = (vec![kp; n], vec![kd; n]);
            let law = HeldLaw::ComputedTorque {
                kp: &kp_all,
                kd: &kd_all,
            };
            let map =
                PdStepStability::for_law(&model, &mut data, &q, law, IntegratorKind::Rk4).unwrap();
            let expected: f64 = (2.0 / kd).min(2.0 * kd / kp);
            let bound = map.stable_step().unwrap();
            assert!(
                (bound - expected).abs() < 1e-4 * expected,
                "{name} k_d {kd}: {bound} vs {expected}"
            );
        }
    }
    // Without k_d no step is stable (a held P on a double integrator) while
    // the continuous loop is: `Unstable`, the reason naming the law.
    let model = builtin::seed_finger().unwrap();
    let (kp, kd) = (vec![1e6; 4], vec![0.0; 4]);
    let law = HeldLaw::ComputedTorque { kp: &kp, kd: &kd };
    let check = hand_dynamics::check_explicit_step(
        &model,
        &mid_posture(&model),
        law,
        IntegratorKind::Rk4,
        1e-3,
    )
    .unwrap();
    match check {
        hand_dynamics::StepCheck::Unstable(reason) => {
            assert!(
                reason.starts_with("computed torque with k_p = 1000000"),
                "{reason}"
            )
        }
        other => panic!("{other:?}"),
    }
}
