//! Minimum-jerk trajectories against closed forms, finite differences, an
//! independent Hermite construction of competing C² quintics, and dense
//! sampling of their peaks.

use approx::assert_relative_eq;
use hand_control::trajectory::{FingertipTrajectory, JointTrajectory, MinimumJerk};
use hand_kinematics::builtin;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Samples one dimension: (x, ẋ, ẍ).
fn sample1(traj: &MinimumJerk, t: f64, i: usize) -> (f64, f64, f64) {
    let d = traj.dimension();
    let (mut x, mut v, mut a) = (vec![0.0; d], vec![0.0; d], vec![0.0; d]);
    traj.sample(t, &mut x, &mut v, &mut a).unwrap();
    (x[i], v[i], a[i])
}

/// Coefficients of the quintic on [0, h] with the given end states.
fn hermite_quintic(start: (f64, f64, f64), end: (f64, f64, f64), h: f64) -> [f64; 6] {
    let (p0, v0, a0) = start;
    let (p1, v1, a1) = end;
    let m = Matrix3::new(
        h.powi(3),
        h.powi(4),
        h.powi(5),
        3.0 * h.powi(2),
        4.0 * h.powi(3),
        5.0 * h.powi(4),
        6.0 * h,
        12.0 * h.powi(2),
        20.0 * h.powi(3),
    );
    let rhs = Vector3::new(
        p1 - (p0 + v0 * h + 0.5 * a0 * h * h),
        v1 - (v0 + a0 * h),
        a1 - a0,
    );
    let c = m.lu().solve(&rhs).unwrap();
    [p0, v0, 0.5 * a0, c[0], c[1], c[2]]
}

/// ∫₀ʰ jerk² of a quintic, expanded by hand: jerk = A + Bτ + Cτ².
fn quintic_jerk_cost(c: &[f64; 6], h: f64) -> f64 {
    let (a, b, cc) = (6.0 * c[3], 24.0 * c[4], 60.0 * c[5]);
    a * a * h
        + a * b * h.powi(2)
        + (b * b + 2.0 * a * cc) * h.powi(3) / 3.0
        + b * cc * h.powi(4) / 2.0
        + cc * cc * h.powi(5) / 5.0
}

/// ∫ jerk² of the C² piecewise quintic through `states` (x, ẋ, ẍ) at `times`.
fn piecewise_cost(times: &[f64], states: &[(f64, f64, f64)]) -> f64 {
    (0..times.len() - 1)
        .map(|k| {
            let h = times[k + 1] - times[k];
            quintic_jerk_cost(&hermite_quintic(states[k], states[k + 1], h), h)
        })
        .sum()
}

fn spline_1d(times: &[f64], points: &[f64]) -> MinimumJerk {
    let waypoints: Vec<[f64; 1]> = points.iter().map(|&p| [p]).collect();
    MinimumJerk::through_waypoints(times, &waypoints).unwrap()
}

#[test]
fn rest_to_rest_matches_the_closed_form_and_its_peaks() {
    let (x0, x1, t0, duration) = (0.2, -0.7, 1.5, 0.8);
    let distance: f64 = x1 - x0;
    let traj = MinimumJerk::rest_to_rest(&[x0], &[x1], t0, duration).unwrap();
    assert_eq!(traj.dimension(), 1);
    assert_relative_eq!(traj.duration(), duration, epsilon = 1e-15);
    for j in 0..=100 {
        let s = j as f64 / 100.0;
        let (x, v, a) = sample1(&traj, t0 + s * duration, 0);
        let shape = 10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5);
        let shape_d = 30.0 * s.powi(2) - 60.0 * s.powi(3) + 30.0 * s.powi(4);
        let shape_dd = 60.0 * s - 180.0 * s.powi(2) + 120.0 * s.powi(3);
        assert_relative_eq!(x, x0 + distance * shape, epsilon = 1e-14);
        assert_relative_eq!(v, distance * shape_d / duration, epsilon = 1e-12);
        assert_relative_eq!(a, distance * shape_dd / duration.powi(2), epsilon = 1e-11);
    }
    let v_peak = traj.peak_velocities()[0];
    assert_relative_eq!(
        v_peak.value,
        15.0 / 8.0 * distance.abs() / duration,
        max_relative = 1e-13
    );
    assert_relative_eq!(v_peak.time, t0 + duration / 2.0, epsilon = 1e-9);
    let a_peak = traj.peak_accelerations()[0];
    assert_relative_eq!(
        a_peak.value,
        10.0 / 3f64.sqrt() * distance.abs() / duration.powi(2),
        max_relative = 1e-13
    );
    let s_peak = (a_peak.time - t0) / duration;
    let candidates = [0.5 - 3f64.sqrt() / 6.0, 0.5 + 3f64.sqrt() / 6.0];
    assert!(
        candidates.iter().any(|s| (s - s_peak).abs() < 1e-9),
        "peak acceleration at s = {s_peak}"
    );
    // J = 720 D²/T⁵.
    assert_relative_eq!(
        traj.jerk_cost(),
        720.0 * distance * distance / duration.powi(5),
        max_relative = 1e-12
    );
}

#[test]
fn one_segment_spline_is_the_rest_to_rest_quintic() {
    let (start, goal) = ([0.1, -0.4, 2.0], [0.9, 0.3, 2.0]);
    let spline = MinimumJerk::through_waypoints(&[0.5, 1.7], &[start, goal]).unwrap();
    let closed = MinimumJerk::rest_to_rest(&start, &goal, 0.5, 1.2).unwrap();
    for i in 0..3 {
        let (a, b) = (
            spline.coefficients(0, i).unwrap(),
            closed.coefficients(0, i).unwrap(),
        );
        for m in 0..6 {
            assert_relative_eq!(a[m], b[m], epsilon = 1e-12, max_relative = 1e-12);
        }
    }
    assert_relative_eq!(spline.jerk_cost(), closed.jerk_cost(), max_relative = 1e-12);
}

#[test]
fn finite_differences_reproduce_velocity_and_acceleration() {
    let times = [0.0, 0.3, 0.45, 1.1, 1.6, 2.5];
    let points = [0.0, 0.8, 0.5, -0.4, 0.2, 1.0];
    let traj = spline_1d(&times, &points);
    let step = 1e-5;
    let (mut worst_v, mut worst_a) = (0.0f64, 0.0f64);
    for j in 1..500 {
        let t = j as f64 * 2.5 / 500.0;
        let (_, v, a) = sample1(&traj, t, 0);
        let (xm, vm, _) = sample1(&traj, t - step, 0);
        let (xp, vp, _) = sample1(&traj, t + step, 0);
        let (x, _, _) = sample1(&traj, t, 0);
        worst_v = worst_v.max((v - (xp - xm) / (2.0 * step)).abs());
        worst_a = worst_a.max((a - (vp - vm) / (2.0 * step)).abs());
        // Second difference of the position as an acceleration check too.
        let second = (xp - 2.0 * x + xm) / (step * step);
        assert!(
            (a - second).abs() < 1e-3 * (1.0 + a.abs()),
            "t {t}: {a} vs {second}"
        );
    }
    println!("FD agreement: velocity {worst_v:.2e}, acceleration {worst_a:.2e}");
    // Central differences err by step²/6 · |x⃛| (≈ 1e-11 · |x⃛|, jerk is
    // O(10³) on the 0.15 s segment) plus rounding ε|x|/step ≈ 1e-11.
    assert!(worst_v < 1e-7, "velocity FD error {worst_v}");
    assert!(worst_a < 1e-5, "acceleration FD error {worst_a}");
}

#[test]
fn spline_is_c4_at_knots_and_interpolates() {
    let times = [0.0, 0.2, 0.9, 1.0, 1.8];
    let points = [[0.0, 1.0], [0.5, 0.9], [0.1, -0.3], [0.2, -0.2], [0.6, 0.4]];
    let traj = MinimumJerk::through_waypoints(&times, &points).unwrap();
    for (k, &t) in times.iter().enumerate() {
        let (mut x, mut v, mut a) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        traj.sample(t, &mut x, &mut v, &mut a).unwrap();
        for i in 0..2 {
            assert_relative_eq!(x[i], points[k][i], epsilon = 1e-12);
        }
        if k == 0 || k == times.len() - 1 {
            for i in 0..2 {
                assert!(
                    v[i].abs() < 1e-10 && a[i].abs() < 1e-9,
                    "knot {k}: {v:?} {a:?}"
                );
            }
        }
    }
    // Left and right limits of every derivative up to snap, evaluated from
    // the segment coefficients.
    let derivative_at = |c: [f64; 6], order: usize, tau: f64| -> f64 {
        (order..6)
            .map(|m| {
                let falling: f64 = (0..order).map(|j| (m - j) as f64).product();
                c[m] * falling * tau.powi((m - order) as i32)
            })
            .sum()
    };
    for k in 1..times.len() - 1 {
        let h = times[k] - times[k - 1];
        for i in 0..2 {
            let (left, right) = (
                traj.coefficients(k - 1, i).unwrap(),
                traj.coefficients(k, i).unwrap(),
            );
            for order in 0..=4 {
                let (l, r) = (
                    derivative_at(left, order, h),
                    derivative_at(right, order, 0.0),
                );
                assert_relative_eq!(l, r, epsilon = 1e-8, max_relative = 1e-9);
            }
        }
    }
    // Jerk through the public sampler just before and after each knot.
    let eps = 1e-7;
    for &t in &times[1..times.len() - 1] {
        let (mut before, mut after) = ([0.0; 2], [0.0; 2]);
        traj.derivative(t - eps, 3, &mut before).unwrap();
        traj.derivative(t + eps, 3, &mut after).unwrap();
        for i in 0..2 {
            assert!(
                (before[i] - after[i]).abs() < 1e-3,
                "jerk jump at {t}: {before:?} {after:?}"
            );
        }
    }
}

#[test]
fn spline_has_less_jerk_than_any_perturbed_c2_quintic() {
    let times = [0.0, 0.4, 0.7, 1.5, 2.0];
    let points = [0.0, 0.6, 0.2, 0.9, 0.3];
    let traj = spline_1d(&times, &points);
    let states: Vec<(f64, f64, f64)> = times.iter().map(|&t| sample1(&traj, t, 0)).collect();
    let optimal = piecewise_cost(&times, &states);
    // The independent Hermite construction reproduces the spline's cost.
    assert_relative_eq!(optimal, traj.jerk_cost(), max_relative = 1e-10);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut smallest_increase = f64::INFINITY;
    for scale in [1e-3, 1e-2, 0.1, 1.0] {
        for _ in 0..50 {
            let mut other = states.clone();
            for s in &mut other[1..times.len() - 1] {
                s.1 += scale * rng.random_range(-1.0..1.0);
                s.2 += scale * 10.0 * rng.random_range(-1.0..1.0);
            }
            let cost = piecewise_cost(&times, &other);
            assert!(cost > optimal, "perturbation {scale}: {cost} ≤ {optimal}");
            smallest_increase = smallest_increase.min((cost - optimal) / optimal);
        }
    }
    println!("jerk cost: optimal {optimal:.6}, smallest relative increase of 200 perturbed {smallest_increase:.3e}");
}

#[test]
fn end_velocities_are_met() {
    let traj =
        MinimumJerk::with_end_velocities(&[0.0, 0.5, 1.0], &[[0.0], [0.4], [0.5]], &[0.3], &[-0.2])
            .unwrap();
    let (_, v0, a0) = sample1(&traj, 0.0, 0);
    let (x1, v1, a1) = sample1(&traj, 1.0, 0);
    assert_relative_eq!(v0, 0.3, epsilon = 1e-12);
    assert_relative_eq!(v1, -0.2, epsilon = 1e-12);
    assert!(a0.abs() < 1e-10 && a1.abs() < 1e-10);
    assert_relative_eq!(x1, 0.5, epsilon = 1e-12);
}

#[test]
fn times_outside_the_span_clamp_to_the_end_states() {
    let traj = spline_1d(&[1.0, 2.0, 3.0], &[0.0, 1.0, 0.5]);
    let (x, v, a) = sample1(&traj, -5.0, 0);
    assert!(x.abs() < 1e-15 && v.abs() < 1e-12 && a.abs() < 1e-10);
    let (x, v, a) = sample1(&traj, 10.0, 0);
    assert_relative_eq!(x, 0.5, epsilon = 1e-12);
    assert!(v.abs() < 1e-12 && a.abs() < 1e-10);
    let mut out = [0.0];
    assert!(traj
        .sample(f64::NAN, &mut out, &mut [0.0], &mut [0.0])
        .is_err());
    let err = traj
        .sample(1.5, &mut out, &mut [0.0; 2], &mut [0.0])
        .unwrap_err();
    assert!(err.to_string().contains("velocity"), "{err}");
}

#[test]
fn bad_waypoints_and_times_are_named() {
    let good = [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]];
    let err = MinimumJerk::through_waypoints(&[0.0, 1.0, 1.0, 2.0], &good).unwrap_err();
    assert!(err.to_string().contains("time 2"), "{err}");
    let err = MinimumJerk::through_waypoints(&[0.0, f64::NAN, 1.0, 2.0], &good).unwrap_err();
    assert!(err.to_string().contains("time 1"), "{err}");
    let mut bad = good;
    bad[3][1] = f64::INFINITY;
    let err = MinimumJerk::through_waypoints(&[0.0, 1.0, 2.0, 3.0], &bad).unwrap_err();
    assert!(
        err.to_string()
            .contains("waypoint 3 is not finite (entry 1 = inf)"),
        "{err}"
    );
    let ragged: Vec<Vec<f64>> = vec![vec![0.0, 0.0], vec![1.0], vec![2.0, 2.0]];
    let err = MinimumJerk::through_waypoints(&[0.0, 1.0, 2.0], &ragged).unwrap_err();
    assert!(err.to_string().contains("waypoint 1"), "{err}");
    assert!(MinimumJerk::through_waypoints(&[0.0], &[[1.0]]).is_err());
    assert!(MinimumJerk::through_waypoints(&[0.0, 1.0], &[[1.0]]).is_err());
    assert!(MinimumJerk::rest_to_rest(&[0.0], &[1.0], 0.0, 0.0).is_err());
    let err = MinimumJerk::with_end_velocities(&[0.0, 1.0], &[[0.0], [1.0]], &[f64::NAN], &[0.0])
        .unwrap_err();
    assert!(
        err.to_string()
            .contains("start velocity is not finite (entry 0 = NaN)"),
        "{err}"
    );
}

#[test]
fn limit_checks_catch_a_fast_move_and_pass_a_slow_one() {
    // 1.2 rad in 0.3 s: peak 7.5 rad/s and 76.98 rad/s².
    let fast = MinimumJerk::rest_to_rest(&[0.0, 0.0], &[0.1, 1.2], 0.0, 0.3).unwrap();
    let err = fast
        .check_limits(&[5.0, 5.0], &[1e3, 1e3])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("velocity of dimension 1") && err.contains("7.5") && err.contains("0.15"),
        "{err}"
    );
    let err = fast
        .check_limits(&[10.0, 10.0], &[50.0, 50.0])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("acceleration of dimension 1") && err.contains("76.98"),
        "{err}"
    );
    let slow = MinimumJerk::rest_to_rest(&[0.0, 0.0], &[0.1, 1.2], 0.0, 2.0).unwrap();
    slow.check_limits(&[5.0, 5.0], &[5.0, 5.0]).unwrap();
    slow.check_limits(&[f64::INFINITY, 2.0], &[f64::INFINITY, 5.0])
        .unwrap();
    let err = slow.check_limits(&[5.0, -1.0], &[5.0, 5.0]).unwrap_err();
    assert!(err.to_string().contains("v_max[1]"), "{err}");
    assert!(slow.check_limits(&[5.0], &[5.0, 5.0]).is_err());
}

#[test]
fn joint_trajectories_check_the_model_limits_by_coordinate() {
    let model = builtin::seed_hand().unwrap();
    let nq = model.nq();
    let open = vec![0.0; nq];
    let mut fist = open.clone();
    for (i, c) in model.coordinates().iter().enumerate() {
        if c.limits.lower >= 0.0 {
            fist[i] = 0.8 * c.limits.upper;
        }
    }
    let grasp = JointTrajectory::through_postures(&model, &[0.0, 0.7, 1.5], &[&open, &fist, &open])
        .unwrap();
    assert_eq!(grasp.trajectory().dimension(), nq);
    grasp.check_limits(&vec![100.0; nq]).unwrap();
    let err = grasp.check_limits(&vec![1.0; nq]).unwrap_err().to_string();
    assert!(err.contains("coordinate q1 (thumb_j2)"), "{err}");

    let mut beyond = fist.clone();
    beyond[13] = -0.1;
    let err =
        JointTrajectory::through_postures(&model, &[0.0, 1.0], &[&open, &beyond]).unwrap_err();
    assert!(
        err.to_string()
            .contains("posture 1 coordinate q13 (ring_j2)"),
        "{err}"
    );
    let err =
        JointTrajectory::through_postures(&model, &[0.0, 1.0], &[&open, &fist[..3]]).unwrap_err();
    assert!(err.to_string().contains("posture 1"), "{err}");

    // Via points at the lower limit 0 with motion on both sides overshoot
    // below it; the path check finds that, the rest-to-rest move does not.
    let mut middle = fist.clone();
    middle[5] = 0.0;
    let dip = JointTrajectory::through_postures(&model, &[0.0, 0.3, 1.0], &[&fist, &middle, &fist])
        .unwrap();
    let err = dip.check_path_limits().unwrap_err();
    assert!(err.to_string().contains("index_j2"), "{err}");
    JointTrajectory::rest_to_rest(&model, &open, &fist, 0.0, 1.0)
        .unwrap()
        .check_path_limits()
        .unwrap();
}

#[test]
fn fingertip_paths_are_straight_from_rest_to_rest() {
    let start = Vector3::new(0.08, 0.01, 0.03);
    let goal = Vector3::new(0.11, -0.02, 0.05);
    let reach = FingertipTrajectory::rest_to_rest(&start, &goal, 0.2, 0.6).unwrap();
    for j in 0..=20 {
        let t = 0.2 + 0.6 * j as f64 / 20.0;
        let state = reach.sample(t).unwrap();
        let along = (state.position - start).cross(&(goal - start)).norm();
        assert!(along < 1e-15, "off the line by {along}");
        assert!(state.velocity.cross(&(goal - start)).norm() < 1e-13);
    }
    assert_relative_eq!(
        reach.trajectory().peak_velocities()[0].value,
        15.0 / 8.0 * 0.03 / 0.6,
        max_relative = 1e-12
    );
    reach.check_limits(0.2, 2.0).unwrap();
    let err = reach.check_limits(0.05, 2.0).unwrap_err();
    assert!(err.to_string().contains("fingertip"), "{err}");
    let via =
        FingertipTrajectory::through_waypoints(&[0.0, 0.3, 0.6], &[start, goal, start]).unwrap();
    assert_relative_eq!(
        (via.sample(0.3).unwrap().position - goal).norm(),
        0.0,
        epsilon = 1e-12
    );
}

/// Random knot times (segments 0.05–1 s) and waypoints in [−1, 1]ᵈ.
fn problem() -> impl Strategy<Value = (Vec<f64>, Vec<Vec<f64>>)> {
    (2usize..7, 1usize..4).prop_flat_map(|(n, d)| {
        (
            prop::collection::vec(0.05f64..1.0, n - 1),
            prop::collection::vec(prop::collection::vec(-1.0f64..1.0, d), n),
        )
            .prop_map(|(steps, points)| {
                let mut times = vec![0.0];
                for s in steps {
                    times.push(times[times.len() - 1] + s);
                }
                (times, points)
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn random_splines_interpolate_rest_and_bound_their_samples((times, points) in problem()) {
        let traj = MinimumJerk::through_waypoints(&times, &points).unwrap();
        let d = traj.dimension();
        let (mut x, mut v, mut a) = (vec![0.0; d], vec![0.0; d], vec![0.0; d]);
        for (k, &t) in times.iter().enumerate() {
            traj.sample(t, &mut x, &mut v, &mut a).unwrap();
            for i in 0..d {
                prop_assert!((x[i] - points[k][i]).abs() < 1e-9);
            }
        }
        for &t in &[times[0], times[times.len() - 1]] {
            traj.sample(t, &mut x, &mut v, &mut a).unwrap();
            for i in 0..d {
                prop_assert!(v[i].abs() < 1e-7 && a[i].abs() < 1e-6, "{:?} {:?}", v, a);
            }
        }
        let (vp, ap) = (traj.peak_velocities(), traj.peak_accelerations());
        let mut v_seen = vec![0.0f64; d];
        let mut a_seen = vec![0.0f64; d];
        let samples = 4000;
        for j in 0..=samples {
            let t = traj.start_time() + traj.duration() * j as f64 / samples as f64;
            traj.sample(t, &mut x, &mut v, &mut a).unwrap();
            for i in 0..d {
                v_seen[i] = v_seen[i].max(v[i].abs());
                a_seen[i] = a_seen[i].max(a[i].abs());
            }
        }
        for i in 0..d {
            // The exact peak bounds every sample and is reached (to the
            // sampling resolution).
            prop_assert!(vp[i].value >= v_seen[i] * (1.0 - 1e-12) - 1e-12);
            prop_assert!(vp[i].value <= v_seen[i] * (1.0 + 1e-3) + 1e-9, "{} vs {}", vp[i].value, v_seen[i]);
            prop_assert!(ap[i].value >= a_seen[i] * (1.0 - 1e-12) - 1e-12);
            prop_assert!(ap[i].value <= a_seen[i] * (1.0 + 1e-3) + 1e-9, "{} vs {}", ap[i].value, a_seen[i]);
            traj.sample(vp[i].time, &mut x, &mut v, &mut a).unwrap();
            prop_assert!((v[i].abs() - vp[i].value).abs() <= 1e-9 * (1.0 + vp[i].value));
        }
    }

    #[test]
    fn random_splines_beat_random_c2_competitors(
        (times, points) in problem(),
        seed in any::<u64>(),
    ) {
        let traj = MinimumJerk::through_waypoints(&times, &points).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for i in 0..traj.dimension() {
            let states: Vec<(f64, f64, f64)> = times.iter().map(|&t| sample1(&traj, t, i)).collect();
            let optimal = piecewise_cost(&times, &states);
            prop_assert!((optimal - traj.jerk_costs()[i]).abs() <= 1e-8 * (1.0 + optimal));
            if times.len() > 2 {
                let mut other = states.clone();
                for s in &mut other[1..times.len() - 1] {
                    s.1 += 0.05 * rng.random_range(-1.0..1.0);
                    s.2 += 0.5 * rng.random_range(-1.0..1.0);
                }
                prop_assert!(piecewise_cost(&times, &other) > optimal);
            }
        }
    }
}

#[test]
fn long_uneven_splines_stay_accurate() {
    // 60 segments from 2 ms to 1.5 s long (ratios up to 750 between
    // neighbours).
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut times = vec![0.0];
    for k in 0..60 {
        let h = if k % 7 == 3 {
            0.002
        } else {
            rng.random_range(0.05..1.5)
        };
        times.push(times[k] + h);
    }
    let points: Vec<f64> = (0..times.len())
        .map(|_| rng.random_range(-1.0..1.0))
        .collect();
    let traj = spline_1d(&times, &points);
    let mut worst = 0.0f64;
    for (&t, &p) in times.iter().zip(&points) {
        worst = worst.max((sample1(&traj, t, 0).0 - p).abs());
    }
    println!("60 uneven segments: worst waypoint error {worst:.1e}");
    assert!(worst < 1e-9, "{worst}");
    let (_, v_end, a_end) = sample1(&traj, *times.last().unwrap(), 0);
    assert!(v_end.abs() < 1e-6 && a_end.abs() < 1e-4, "{v_end} {a_end}");
}
