//! The adaptive RBF controller of paper 002 on simulated fingers: built-in
//! fingers and hands and random D-H hands, random fingertip payloads of
//! 0–150 g and ±30 % mass error between the controller's (nominal) model and
//! the plant, tracking a minimum-jerk move. The plant is integrated by
//! `hand_dynamics`' RK4 on the modified model; the controller sees only the
//! nominal model (for kinematics and its initial scales).

#![allow(clippy::needless_range_loop)] // per-finger index loops

use crate::common::{posture_inside, random_hand};
use dexhand_tests::allocation_count;
use hand_control::model_variants::{with_scaled_masses, with_tip_payload};
use hand_control::trajectory::MinimumJerk;
use hand_control::{Controller, RbfAdaptive, RbfAdaptiveConfig, Reference, RobustTerm, State};
use hand_dynamics::{DynamicsData, IntegratorKind, Simulator};
use hand_kinematics::{builtin, forward_kinematics, Data, Model};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A joint-space minimum-jerk move q_d(t) from `start` to `goal` over
/// `duration`, then held, with the fingertip references x_d = FK(q_d),
/// ẋ_d and ẍ_d by central differences of FK (h = 10⁻⁴ s: truncation
/// ≈ h² x⁗/6 and rounding ≈ 10⁻¹⁶ |x| / h² both ≪ 10⁻⁶ m/s²). Written
/// into `reference` in place.
struct Move {
    trajectory: MinimumJerk,
    duration: f64,
    kin: Data,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

impl Move {
    fn new(model: &Model, start: &[f64], goal: &[f64], duration: f64) -> Self {
        let n = model.nq();
        Self {
            trajectory: MinimumJerk::rest_to_rest(start, goal, 0.0, duration).unwrap(),
            duration,
            kin: Data::new(model),
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        }
    }

    fn tips_at(&mut self, model: &Model, t: f64, out: &mut [nalgebra::Vector3<f64>]) {
        let t = t.clamp(0.0, self.duration);
        self.trajectory
            .sample(t, &mut self.q, &mut self.qd, &mut self.qdd)
            .unwrap();
        forward_kinematics(model, &mut self.kin, &self.q).unwrap();
        for (o, f) in out.iter_mut().zip(model.fingers()) {
            *o = self.kin.frame_poses[f.tip_frame].translation.vector;
        }
    }

    fn write(&mut self, model: &Model, t: f64, reference: &mut Reference) {
        let h = 1e-4;
        let nf = model.fingers().len();
        let mut p = [[nalgebra::Vector3::zeros(); 8]; 3];
        for (s, dt) in [(0usize, -h), (1, 0.0), (2, h)] {
            self.tips_at(model, t + dt, &mut p[s][..nf]);
        }
        self.trajectory
            .sample(
                t.clamp(0.0, self.duration),
                &mut self.q,
                &mut self.qd,
                &mut self.qdd,
            )
            .unwrap();
        // Outside the move the path is at rest: the one-sided samples are
        // clamped, so use the joint rates (zero) instead of differences.
        let moving = t > h && t < self.duration - h;
        reference.q.copy_from_slice(&self.q);
        reference.qd.copy_from_slice(&self.qd);
        reference.qdd.copy_from_slice(&self.qdd);
        for f in 0..nf {
            let tip = &mut reference.tips[f];
            tip.position = p[1][f];
            if moving {
                tip.velocity = (p[2][f] - p[0][f]) / (2.0 * h);
                tip.acceleration = (p[2][f] - 2.0 * p[1][f] + p[0][f]) / (h * h);
            } else {
                tip.velocity = nalgebra::Vector3::zeros();
                tip.acceleration = nalgebra::Vector3::zeros();
            }
        }
    }
}

/// What one tracking run measured.
#[derive(Debug, Clone, Copy)]
struct Run {
    /// max over time and fingers of ‖r‖ after the first 20 ms.
    max_r: f64,
    /// ‖e‖ (max over fingers) averaged over the last 10 % of the run.
    final_error: f64,
    /// max over time of every network's ‖Ŵ‖_F / R.
    max_weight_ratio: f64,
    /// Σ_k ‖τ_{k+1} − τ_k‖₁ over the last half of the run.
    torque_variation: f64,
}

#[allow(clippy::too_many_arguments)]
fn track(
    plant: &Model,
    nominal: &Model,
    control: &mut RbfAdaptive,
    start: &[f64],
    goal: &[f64],
    dt: f64,
    move_time: f64,
    duration: f64,
) -> Run {
    let n = nominal.nq();
    let mut data = DynamicsData::new(nominal);
    let mut reference = Reference::new(nominal);
    let mut path = Move::new(nominal, start, goal, move_time);
    let mut sim = Simulator::new(plant.clone(), IntegratorKind::Rk4, dt).unwrap();
    sim.set_state(start, &vec![0.0; n]).unwrap();
    let steps = (duration / dt).round() as usize;
    let mut tau = vec![0.0; n];
    let mut last_tau = vec![0.0; n];
    let mut run = Run {
        max_r: 0.0,
        final_error: 0.0,
        max_weight_ratio: 0.0,
        torque_variation: 0.0,
    };
    let tail = steps - steps / 10;
    for k in 0..=steps {
        let t = k as f64 * dt;
        path.write(nominal, t, &mut reference);
        let (q, qd) = (sim.q().to_vec(), sim.qd().to_vec());
        if control
            .torque(
                nominal,
                &mut data,
                &State::new(t, &q, &qd),
                &reference,
                &mut tau,
            )
            .is_err()
        {
            run.final_error = f64::INFINITY;
            return run;
        }
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        for i in 0..control.finger_count() {
            if t > 0.02 {
                run.max_r = run.max_r.max(norm(control.filtered_error(i)));
            }
            for (w, r) in control.weight_norms(i).iter().zip(control.weight_radii(i)) {
                run.max_weight_ratio = run.max_weight_ratio.max(w / r);
            }
        }
        if k >= tail {
            let e = (0..control.finger_count())
                .map(|i| norm(control.tracking_error(i)))
                .fold(0.0, f64::max);
            run.final_error += e / (steps - tail + 1) as f64;
        }
        if k > steps / 2 {
            run.torque_variation += tau
                .iter()
                .zip(&last_tau)
                .map(|(a, b)| (a - b).abs())
                .sum::<f64>();
        }
        last_tau.copy_from_slice(&tau);
        if k < steps && sim.step(&tau).is_err() {
            // The plant diverged (only ever seen with frozen weights).
            run.final_error = f64::INFINITY;
            return run;
        }
    }
    run
}

/// The plant: `nominal` with masses scaled by `scale` and a point mass
/// `payload` (kg) at every controlled fingertip.
fn plant(nominal: &Model, scale: f64, payload: f64, fingers: &[String]) -> Model {
    let mut model = with_scaled_masses(nominal, scale).unwrap();
    for f in fingers {
        model = with_tip_payload(&model, f, payload).unwrap();
    }
    model
}

/// The property-test plants: the coupled and the plain seed finger, the
/// biomimetic hand's one-motor index (joint task) and 2-DOF thumb, the
/// seed hand's index and thumb (redundant 4-coordinate tip tasks), and
/// random D-H hands (every finger, 2–4 coordinates).
fn case(index: usize, seed: u64) -> (Model, Vec<String>) {
    let named = |m: Model, f: &[&str]| (m, f.iter().map(|s| s.to_string()).collect());
    match index {
        0 => named(builtin::seed_finger_coupled().unwrap(), &["finger"]),
        1 => named(builtin::seed_finger().unwrap(), &["finger"]),
        2 => named(
            with_rotor_armature(builtin::biomimetic_hand().unwrap()),
            &["index", "thumb"],
        ),
        3 => named(builtin::seed_hand().unwrap(), &["index", "thumb"]),
        _ => {
            let model = random_hand(seed);
            let fingers = model.fingers().iter().map(|f| f.name.clone()).collect();
            (model, fingers)
        }
    }
}

/// The biomimetic hand has no rotor data; its motors get the seed models'
/// reflected rotor inertia 10⁻⁵ kg·m² on every driven (leader) joint, as a
/// geared DC motor has (hand-kinematics/models/README.md).
fn with_rotor_armature(mut model: Model) -> Model {
    for c in 0..model.nq() {
        let joint = model.coordinates()[c].joint;
        let mut dynamics = model.joints()[joint].dynamics;
        dynamics.armature = 1e-5;
        model.set_joint_dynamics(joint, dynamics).unwrap();
    }
    model
}

/// Start and goal postures of the controlled fingers (others at neutral):
/// inside the limits with a 25 % margin, at most 0.4 rad apart per
/// coordinate.
fn postures(model: &Model, fingers: &[String], rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>) {
    let start_all = posture_inside(model, rng, 0.25);
    let goal_all = posture_inside(model, rng, 0.25);
    let mut start = model.neutral().as_slice().to_vec();
    let mut goal = start.clone();
    for f in model.fingers().iter().filter(|f| fingers.contains(&f.name)) {
        for &c in &f.coordinates {
            start[c] = start_all[c];
            goal[c] = start_all[c] + (goal_all[c] - start_all[c]).clamp(-0.4, 0.4);
        }
    }
    (start, goal)
}

/// λ_min of the nominal task inertia of `finger` at q (tip tasks: Khatib's
/// Λ; one- and two-coordinate fingers: their block of M); None if singular.
fn smallest_task_inertia(model: &Model, finger: &str, q: &[f64]) -> Option<f64> {
    let f = model.fingers().iter().find(|f| f.name == finger)?;
    let mut data = DynamicsData::new(model);
    let zeros = vec![0.0; model.nq()];
    let matrix = if f.coordinates.len() >= 3 {
        let mut task =
            hand_dynamics::TaskDynamics::new(model, finger, hand_dynamics::TaskSpace::Translation)
                .ok()?;
        task.compute(model, &mut data, q, &zeros, &zeros).ok()?;
        task.mass().clone()
    } else {
        let m = hand_dynamics::crba(model, &mut data, q).ok()?;
        let c = &f.coordinates;
        nalgebra::DMatrix::from_fn(c.len(), c.len(), |a, b| m[(c[a], c[b])])
    };
    Some(matrix.symmetric_eigenvalues().min())
}

const TIP_TOLERANCE: f64 = 5e-4; // m
const JOINT_TOLERANCE: f64 = 1e-2; // rad (a 150 g payload is ~20× a biomimetic finger)

fn check_case(index: usize, seed: u64) -> std::result::Result<(), TestCaseError> {
    let (nominal, fingers) = case(index, seed);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let payload = rng.random_range(0.0..0.15);
    let scale = rng.random_range(0.7..1.3);
    let (start, goal) = postures(&nominal, &fingers, &mut rng);
    let names: Vec<&str> = fingers.iter().map(|s| s.as_str()).collect();
    let config = RbfAdaptiveConfig::for_model(&nominal, 25.0).and_then(|c| c.only(&names));
    // A random D-H finger may be singular over most of its range (no
    // well-conditioned 3-D tip task): such hands are not cases.
    prop_assume!(config.is_ok());
    let mut config = config.unwrap();
    config.robust = RobustTerm::Saturation(0.002);
    // The sampled loop must resolve its fastest pole K / λ_min(D_x): a
    // precondition of any discrete-time law, not checked by the controller.
    let (dt, move_time, duration) = (1e-4, 0.5, 3.0);
    for gains in &config.fingers {
        for q in [&start, &goal] {
            let lambda_min = smallest_task_inertia(&nominal, &gains.finger, q);
            prop_assume!(lambda_min.is_some_and(|l| gains.k * dt < 0.5 * l));
        }
    }
    let built = RbfAdaptive::new(&nominal, config.clone());
    prop_assume!(built.is_ok());
    let mut adaptive = built.unwrap();
    let truth = plant(&nominal, scale, payload, &fingers);
    let on = track(
        &truth,
        &nominal,
        &mut adaptive,
        &start,
        &goal,
        dt,
        move_time,
        duration,
    );
    config.adapt = false;
    let mut frozen = RbfAdaptive::new(&nominal, config).unwrap();
    let off = track(
        &truth,
        &nominal,
        &mut frozen,
        &start,
        &goal,
        dt,
        move_time,
        duration,
    );
    let tolerance = if (0..adaptive.finger_count()).all(|i| adaptive.is_tip_task(i)) {
        TIP_TOLERANCE
    } else {
        JOINT_TOLERANCE
    };
    // Bound on r: the reference moves ≤ 0.4 rad in 0.5 s (peak joint speed
    // 1.5 rad/s, tip speed ≤ 0.15 m/s on these fingers); a stable loop keeps
    // ‖r‖ = ‖ė + Λ e‖ within a small multiple of that.
    let r_bound = 3.0;
    prop_assert!(
        on.max_r.is_finite() && on.max_r < r_bound,
        "max ‖r‖ {} ({on:?})",
        on.max_r
    );
    prop_assert!(
        on.final_error < tolerance,
        "final ‖e‖ {} ≥ {tolerance} ({on:?}, off {off:?})",
        on.final_error
    );
    prop_assert!(
        on.final_error <= off.final_error + 1e-6,
        "adaptive {} vs frozen {}",
        on.final_error,
        off.final_error
    );
    prop_assert!(
        on.max_weight_ratio <= 1.0 + 1e-12,
        "‖Ŵ‖/R = {}",
        on.max_weight_ratio
    );
    println!(
        "case {index} seed {seed} payload {:.0} g scale {scale:.2}: max r {:.3e}, e {:.2e} (frozen {:.2e}), ‖W‖/R {:.2e}",
        payload * 1e3, on.max_r, on.final_error, off.final_error, on.max_weight_ratio
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 14,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(2002),
        ..ProptestConfig::default()
    })]

    /// Payload 0–150 g at every controlled fingertip and ±30 % mass error,
    /// zero initial weights: r bounded, the error converges below the
    /// tolerance and below that of the same law with adaptation off, the
    /// weights stay inside their projection balls.
    #[test]
    fn adaptive_tracking_under_payload_and_model_error(index in 0usize..6, seed in 0u64..1_000_000) {
        check_case(index, seed)?;
    }
}

/// sat(r/φ) against sgn on the loaded coupled finger: the steady error of
/// the boundary layer is O(φ / Λ) (inside the layer the residual force is
/// balanced by (K + k_s/φ) r, so |e| ≲ φ/Λ), and its torque has a much
/// smaller total variation than the sampled sgn law's chattering.
#[test]
fn boundary_layer_bounds_the_error_and_smooths_the_torque() {
    let nominal = builtin::seed_finger_coupled().unwrap();
    let truth = plant(&nominal, 1.2, 0.1, &["finger".into()]);
    let (start, goal) = ([0.0, 0.5, 0.6], [0.15, 0.9, 0.9]);
    let mut config = RbfAdaptiveConfig::for_model(&nominal, 30.0).unwrap();
    config.fingers[0].ks *= 10.0; // a robust term that matters
    let lambda = config.fingers[0].lambda;
    let mut sgn = RbfAdaptive::new(&nominal, config.clone()).unwrap();
    let sgn_run = track(&truth, &nominal, &mut sgn, &start, &goal, 2e-4, 0.5, 3.0);
    for phi in [0.002, 0.01] {
        config.robust = RobustTerm::Saturation(phi);
        let mut sat = RbfAdaptive::new(&nominal, config.clone()).unwrap();
        let sat_run = track(&truth, &nominal, &mut sat, &start, &goal, 2e-4, 0.5, 3.0);
        assert!(
            sat_run.final_error < phi / lambda,
            "φ = {phi}: steady error {} ≥ φ/Λ = {}",
            sat_run.final_error,
            phi / lambda
        );
        assert!(
            sat_run.torque_variation < 0.2 * sgn_run.torque_variation,
            "φ = {phi}: torque variation {} vs sgn {}",
            sat_run.torque_variation,
            sgn_run.torque_variation
        );
    }
}

/// A tiny projection radius is reached and never exceeded, and the loop
/// stays bounded with the weights pinned to the ball.
#[test]
fn projection_keeps_the_weights_on_the_ball() {
    let nominal = builtin::seed_finger_coupled().unwrap();
    let truth = plant(&nominal, 1.3, 0.15, &["finger".into()]);
    let mut config = RbfAdaptiveConfig::for_model(&nominal, 30.0).unwrap();
    config.weight_bound = 1e-3;
    config.robust = RobustTerm::Saturation(0.002);
    let mut control = RbfAdaptive::new(&nominal, config).unwrap();
    let run = track(
        &truth,
        &nominal,
        &mut control,
        &[0.0, 0.5, 0.6],
        &[0.15, 0.9, 0.9],
        2e-4,
        0.5,
        2.0,
    );
    assert!(run.max_weight_ratio <= 1.0 + 1e-12, "{run:?}");
    assert!(
        run.max_weight_ratio > 0.999,
        "the ball was never reached: {run:?}"
    );
    assert!(run.max_r < 1.0 && run.final_error.is_finite(), "{run:?}");
}

/// Repeated calls at one time leave the weights and the torque unchanged;
/// a later call changes the weights by Γ Δt × regressor; an earlier one is
/// an error until reset; reset restores the initial weights.
#[test]
fn weights_advance_with_elapsed_time_only() {
    let model = builtin::seed_finger_coupled().unwrap();
    let config = RbfAdaptiveConfig::for_model(&model, 30.0).unwrap();
    let mut control = RbfAdaptive::new(&model, config).unwrap();
    let mut data = DynamicsData::new(&model);
    let reference = Reference::hold(&model, &[0.1, 0.7, 0.5]).unwrap();
    let (q, qd) = ([0.0, 0.6, 0.6], [0.1, -0.2, 0.3]);
    let mut tau = [0.0; 3];
    let mut call = |c: &mut RbfAdaptive, t: f64, tau: &mut [f64; 3]| {
        c.torque(&model, &mut data, &State::new(t, &q, &qd), &reference, tau)
    };
    call(&mut control, 0.5, &mut tau).unwrap();
    let w0 = control.weight_norms(0);
    assert_eq!(w0, [0.0; 3], "first call: no elapsed time");
    call(&mut control, 0.501, &mut tau).unwrap();
    let (w1, tau1) = (control.weight_norms(0), tau);
    assert!(w1[2] > 0.0);
    for _ in 0..3 {
        call(&mut control, 0.501, &mut tau).unwrap();
        assert_eq!(control.weight_norms(0), w1);
        assert_eq!(tau, tau1);
    }
    let err = call(&mut control, 0.4, &mut tau).unwrap_err().to_string();
    assert!(err.contains("earlier"), "{err}");
    control.reset();
    assert_eq!(control.weight_norms(0), [0.0; 3]);
    call(&mut control, 0.4, &mut tau).unwrap();
}

/// Bad gains are refused with the gain's name.
#[test]
fn bad_gains_are_named() {
    let model = builtin::seed_finger_coupled().unwrap();
    let base = RbfAdaptiveConfig::for_model(&model, 30.0).unwrap();
    type Edit = Box<dyn Fn(&mut RbfAdaptiveConfig)>;
    let cases: Vec<(Edit, &str)> = vec![
        (Box::new(|c| c.fingers[0].lambda = f64::NAN), "lambda"),
        (
            Box::new(|c| c.fingers[0].k = -1.0),
            "gain k of finger `finger`",
        ),
        (Box::new(|c| c.fingers[0].ks = f64::INFINITY), "ks"),
        (Box::new(|c| c.fingers[0].gamma_g = -1.0), "gamma_g"),
        (Box::new(|c| c.robust = RobustTerm::Saturation(0.0)), "phi"),
        (Box::new(|c| c.sigma = f64::NAN), "sigma"),
        (Box::new(|c| c.weight_bound = 0.0), "weight_bound"),
        (
            Box::new(|c| c.null_stiffness.pop().map(|_| ()).unwrap()),
            "null_stiffness",
        ),
        (Box::new(|c| c.fingers[0].finger = "pinky".into()), "pinky"),
    ];
    for (edit, name) in cases {
        let mut config = base.clone();
        edit(&mut config);
        let err = RbfAdaptive::new(&model, config).unwrap_err().to_string();
        assert!(err.contains(name), "{name}: {err}");
    }
    assert!(RbfAdaptiveConfig::for_model(&model, -1.0).is_err());
}

/// torque() allocates nothing on the 20-joint seed hand with every finger
/// under the law (tip tasks with null-space posture terms).
#[test]
fn torque_calls_allocate_nothing() {
    let model = builtin::seed_hand().unwrap();
    let n = model.nq();
    let mut config = RbfAdaptiveConfig::for_model(&model, 30.0).unwrap();
    config.initial_fit = true;
    let mut control = RbfAdaptive::new(&model, config).unwrap();
    let q: Vec<f64> = (0..n).map(|i| 0.3 + 0.01 * i as f64).collect();
    let qd = vec![0.1; n];
    let reference = Reference::hold(&model, &vec![0.35; n]).unwrap();
    let mut data = DynamicsData::new(&model);
    let mut tau = vec![0.0; n];
    control
        .torque(
            &model,
            &mut data,
            &State::new(0.0, &q, &qd),
            &reference,
            &mut tau,
        )
        .unwrap();
    let before = allocation_count();
    for k in 1..=10 {
        control
            .torque(
                &model,
                &mut data,
                &State::new(k as f64 * 1e-4, &q, &qd),
                &reference,
                &mut tau,
            )
            .unwrap();
    }
    assert_eq!(allocation_count() - before, 0);
}
