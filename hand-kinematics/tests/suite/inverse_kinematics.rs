//! Inverse kinematics: round trips FK → targets → IK on the built-in hands,
//! robustness (unreachable, singular, zero weights) and input validation.

use hand_kinematics::InputError;
use hand_kinematics::Pose;
use hand_kinematics::{
    builtin, forward_kinematics, Data, IkOptions, IkSolver, IkTarget, KinematicsError, Model,
};
use nalgebra::{UnitQuaternion, Vector3};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// A posture inside the limits from unit samples u ∈ [0, 1].
fn posture(model: &Model, u: &[f64]) -> Vec<f64> {
    model
        .coordinates()
        .iter()
        .zip(u)
        .map(|(c, u)| c.limits.lower + u * (c.limits.upper - c.limits.lower))
        .collect()
}

/// `q + delta`, clamped into the limits.
fn perturbed(model: &Model, q: &[f64], delta: &[f64]) -> Vec<f64> {
    model
        .coordinates()
        .iter()
        .zip(q.iter().zip(delta))
        .map(|(c, (q, d))| c.limits.clamp(q + d))
        .collect()
}

fn inside_limits(model: &Model, q: &[f64]) -> bool {
    model
        .coordinates()
        .iter()
        .zip(q)
        .all(|(c, q)| q.is_finite() && c.limits.lower <= *q && *q <= c.limits.upper)
}

/// Targets for every fingertip at posture `q`, full pose or position only.
fn fingertip_targets(model: &Model, q: &[f64], full_pose: bool) -> Vec<IkTarget> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q).unwrap();
    model
        .fingertip_frames()
        .map(|f| {
            if full_pose {
                IkTarget::pose(f, &data.frame_poses[f])
            } else {
                IkTarget::position(f, data.frame_poses[f].translation.vector)
            }
        })
        .collect()
}

/// Solves from `start` and checks the result reaches `targets` to 1e-6 m
/// (and 1e-6 rad for full-pose ones) independently of the report.
fn assert_round_trip(model: &Model, targets: &[IkTarget], start: &[f64]) {
    let mut solver = IkSolver::new(model, targets.len());
    let mut data = Data::new(model);
    let mut q = start.to_vec();
    let report = solver
        .solve(model, &mut data, targets, &mut q, &IkOptions::default())
        .unwrap();
    assert!(inside_limits(model, &q), "{q:?} leaves the limits");
    let mut check = Data::new(model);
    forward_kinematics(model, &mut check, &q).unwrap();
    for t in targets {
        let pose = check.frame_poses[t.frame];
        let e = (pose.translation.vector - t.position).norm();
        assert!(e < 1e-6, "position error {e} m, report {report:?}");
        if let Some(r) = t.orientation {
            let a = nalgebra::UnitQuaternion::from_rotation_matrix(&pose.rotation).angle_to(&r);
            assert!(a < 1e-6, "orientation error {a} rad, report {report:?}");
        }
    }
    // At singular targets (a straight finger at full reach) convergence is
    // sublinear and the solver may stop short of 1e-9 m as stationary; the
    // report must then say so.
    let reached = report.max_position_error <= 1e-9 && report.max_orientation_error <= 1e-8;
    assert_eq!(report.converged, reached, "{report:?}");
    assert!(report.cost <= report.initial_cost);
    // `data` holds the FK of the result.
    assert_eq!(data.frame_poses, check.frame_poses);
}

proptest! {
    // A fixed seed: IK is a local method, and a posture drawn next to an
    // aligned-joints saddle or another solution branch can (about once in
    // a few thousand draws) stop short of 1e-6 m; the tests must not flicker.
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: RngSeed::Fixed(0x1c0ffee),
        ..ProptestConfig::default()
    })]

    #[test]
    fn seed_finger_position_round_trip(
        u in prop::collection::vec(0.0..=1.0f64, 4),
        d in prop::collection::vec(-0.1..=0.1f64, 4),
    ) {
        let model = builtin::seed_finger().unwrap();
        let q = posture(&model, &u);
        let targets = fingertip_targets(&model, &q, false);
        assert_round_trip(&model, &targets, &perturbed(&model, &q, &d));
    }

    #[test]
    fn seed_finger_full_pose_round_trip(
        u in prop::collection::vec(0.0..=1.0f64, 4),
        d in prop::collection::vec(-0.1..=0.1f64, 4),
    ) {
        let model = builtin::seed_finger().unwrap();
        let q = posture(&model, &u);
        let targets = fingertip_targets(&model, &q, true);
        assert_round_trip(&model, &targets, &perturbed(&model, &q, &d));
    }

    #[test]
    fn seed_finger_coupled_full_pose_round_trip(
        u in prop::collection::vec(0.0..=1.0f64, 3),
        d in prop::collection::vec(-0.1..=0.1f64, 3),
    ) {
        let model = builtin::seed_finger_coupled().unwrap();
        let q = posture(&model, &u);
        let targets = fingertip_targets(&model, &q, true);
        assert_round_trip(&model, &targets, &perturbed(&model, &q, &d));
    }

    #[test]
    fn seed_hand_five_fingertips_at_once(
        u in prop::collection::vec(0.0..=1.0f64, 20),
        d in prop::collection::vec(-0.1..=0.1f64, 20),
    ) {
        let model = builtin::seed_hand().unwrap();
        let q = posture(&model, &u);
        let targets = fingertip_targets(&model, &q, false);
        prop_assert_eq!(targets.len(), 5);
        assert_round_trip(&model, &targets, &perturbed(&model, &q, &d));
    }

    #[test]
    fn modular_hand_all_fingertips_at_once(
        u in prop::collection::vec(0.0..=1.0f64, 11),
        d in prop::collection::vec(-0.1..=0.1f64, 11),
    ) {
        let model = builtin::modular_hand().unwrap();
        let q = posture(&model, &u);
        let targets = fingertip_targets(&model, &q, false);
        assert_round_trip(&model, &targets, &perturbed(&model, &q, &d));
    }

    #[test]
    fn unreachable_targets_give_the_best_finite_posture_inside_the_limits(
        u in prop::collection::vec(0.0..=1.0f64, 4),
        dir in prop::collection::vec(-1.0..=1.0f64, 3),
    ) {
        let model = builtin::seed_finger().unwrap();
        let q0 = posture(&model, &u);
        let dir = Vector3::new(dir[0], dir[1], dir[2]);
        prop_assume!(dir.norm() > 0.1);
        let tip = model.fingers()[0].tip_frame;
        // 1 m away: far beyond the 55 mm finger.
        let target = IkTarget::position(tip, dir.normalize());
        let mut solver = IkSolver::new(&model, 1);
        let mut data = Data::new(&model);
        let mut q = q0.clone();
        let report = solver
            .solve(&model, &mut data, &[target], &mut q, &IkOptions::default())
            .unwrap();
        prop_assert!(!report.converged);
        prop_assert!(inside_limits(&model, &q));
        prop_assert!(report.cost.is_finite() && report.cost <= report.initial_cost);
        prop_assert!(report.max_position_error > 0.9);
        // The report's cost is the start's when measured independently.
        let mut start = Data::new(&model);
        forward_kinematics(&model, &mut start, &q0).unwrap();
        let e0 = (start.frame_poses[tip].translation.vector - target.position).norm();
        prop_assert!((report.initial_cost - 0.5 * e0 * e0).abs() < 1e-12);
        let e = (data.frame_poses[tip].translation.vector - target.position).norm();
        prop_assert!((report.cost - 0.5 * e * e).abs() < 1e-12);
    }
}

#[test]
fn an_unreachable_target_straight_ahead_stretches_the_finger() {
    // Target 1 m ahead, at the height of the straight finger, from a bent
    // start: the best posture is the straight finger (θ2 = θ3 = 0) turned by
    // θ1 towards the target; the tip sits 5 mm off the finger's plane, so
    // θ1 = atan2(−5, 1000) − atan2(−5, 55), and the distance left is
    // ‖(1, −0.005)‖ − ‖(0.055, −0.005)‖.
    let model = builtin::seed_finger().unwrap();
    let tip = model.fingers()[0].tip_frame;
    let target = IkTarget::position(tip, Vector3::new(1.0, -0.005, 0.010));
    let mut solver = IkSolver::new(&model, 1);
    let mut data = Data::new(&model);
    let mut q = [0.2, 0.8, 0.9, 0.3];
    let mut options = IkOptions::default();
    options.max_iterations = 500;
    let report = solver
        .solve(&model, &mut data, &[target], &mut q, &options)
        .unwrap();
    assert!(!report.converged);
    let theta1 = (-0.005f64).atan2(1.0) - (-0.005f64).atan2(0.055);
    assert!(
        (q[0] - theta1).abs() < 1e-6 && q[1] < 1e-6 && q[2] < 1e-6,
        "{q:?}"
    );
    let distance = 1.0f64.hypot(0.005) - 0.055f64.hypot(0.005);
    assert!(
        (report.max_position_error - distance).abs() < 1e-9,
        "{report:?}"
    );
}

#[test]
fn a_target_at_the_current_pose_takes_no_step() {
    let model = builtin::seed_finger().unwrap();
    let q0 = [0.1, 0.4, 0.5, 0.6];
    let targets = fingertip_targets(&model, &q0, true);
    let mut solver = IkSolver::new(&model, 1);
    let mut data = Data::new(&model);
    let mut q = q0;
    let report = solver
        .solve(&model, &mut data, &targets, &mut q, &IkOptions::default())
        .unwrap();
    assert!(report.converged);
    assert_eq!(report.iterations, 0);
    assert_eq!(q, q0);
    assert!(report.cost < 1e-30);
}

#[test]
fn the_singular_straight_finger_is_a_usable_start_and_target() {
    let model = builtin::seed_finger().unwrap();
    let tip = model.fingers()[0].tip_frame;
    let straight = [0.0; 4];
    // Start at the singular posture (three parallel joints aligned), target bent.
    let bent = [0.1, 0.5, 0.4, 0.3];
    let targets = fingertip_targets(&model, &bent, false);
    assert_round_trip(&model, &targets, &straight);
    // Target at the singular boundary of the workspace (full reach) from a bent start.
    let targets = fingertip_targets(&model, &straight, false);
    let mut solver = IkSolver::new(&model, 1);
    let mut data = Data::new(&model);
    let mut q = [0.05, 0.2, 0.2, 0.2];
    let mut options = IkOptions::default();
    options.max_iterations = 1000;
    let report = solver
        .solve(&model, &mut data, &targets, &mut q, &options)
        .unwrap();
    assert!(q.iter().all(|v| v.is_finite()));
    assert!(report.max_position_error < 1e-6, "{report:?}");
    let e = (data.frame_poses[tip].translation.vector - targets[0].position).norm();
    assert!((e - report.max_position_error).abs() < 1e-15);
}

#[test]
fn a_target_outside_the_limits_stops_on_the_limit() {
    // The posture θ2 = −0.5 lies outside [0, 90°]; its tip is unreachable
    // inside the limits. The result stays in the box and improves the cost.
    let model = builtin::seed_finger().unwrap();
    let mut free = Data::new(&model);
    let tip = model.fingers()[0].tip_frame;
    forward_kinematics(&model, &mut free, &[0.0, -0.5, 0.3, 0.2]).unwrap();
    let target = IkTarget::position(tip, free.frame_poses[tip].translation.vector);
    let mut solver = IkSolver::new(&model, 1);
    let mut data = Data::new(&model);
    let mut q = [0.1, 0.6, 0.6, 0.6];
    let report = solver
        .solve(&model, &mut data, &[target], &mut q, &IkOptions::default())
        .unwrap();
    assert!(!report.converged);
    assert!(inside_limits(&model, &q));
    assert_eq!(q[1], 0.0, "θ2 should rest on its lower limit: {q:?}");
    assert!(report.cost < report.initial_cost);
}

#[test]
fn a_start_outside_the_limits_is_clamped_first() {
    let model = builtin::seed_finger().unwrap();
    let targets = fingertip_targets(&model, &[0.1, 0.5, 0.5, 0.5], false);
    let mut solver = IkSolver::new(&model, 1);
    let mut data = Data::new(&model);
    let mut q = [3.0, -3.0, 3.0, -3.0];
    let report = solver
        .solve(&model, &mut data, &targets, &mut q, &IkOptions::default())
        .unwrap();
    assert!(inside_limits(&model, &q));
    assert!(report.converged, "{report:?}");
}

#[test]
fn zero_weights_neither_pull_nor_count() {
    let model = builtin::seed_hand().unwrap();
    let q_goal: Vec<f64> = posture(&model, &[0.5; 20]);
    let targets = fingertip_targets(&model, &q_goal, false);
    let start = perturbed(&model, &q_goal, &[0.08; 20]);
    let mut solver = IkSolver::new(&model, 5);
    let mut data = Data::new(&model);
    let options = IkOptions::default();

    let mut q_one = start.clone();
    let one = solver
        .solve(&model, &mut data, &targets[1..2], &mut q_one, &options)
        .unwrap();
    let mut with_zero = targets.clone();
    for (i, t) in with_zero.iter_mut().enumerate() {
        if i != 1 {
            t.weight = 0.0;
        }
    }
    let mut q_zero = start.clone();
    let zero = solver
        .solve(&model, &mut data, &with_zero, &mut q_zero, &options)
        .unwrap();
    assert_eq!(q_one, q_zero);
    assert_eq!(one, zero);
    // Only the index finger's coordinates moved.
    let index = &model.fingers()[1];
    for (i, (a, b)) in q_zero.iter().zip(&start).enumerate() {
        if !index.coordinates.contains(&i) {
            assert_eq!(a, b, "coordinate {i} moved");
        }
    }
    // All weights zero: nothing to do.
    for t in &mut with_zero {
        t.weight = 0.0;
    }
    let mut q = start.clone();
    let none = solver
        .solve(&model, &mut data, &with_zero, &mut q, &options)
        .unwrap();
    assert_eq!(q, start);
    assert_eq!((none.iterations, none.cost), (0, 0.0));
}

#[test]
fn heavier_weights_win_between_conflicting_targets() {
    // Two position targets on the same fingertip, 1 m apart: the optimum
    // tip lies closer to the heavier one.
    let model = builtin::seed_finger().unwrap();
    let tip = model.fingers()[0].tip_frame;
    let a = IkTarget::position(tip, Vector3::new(0.05, 0.0, 0.5)).with_weight(4.0);
    let b = IkTarget::position(tip, Vector3::new(0.05, 0.0, -0.5));
    let mut solver = IkSolver::new(&model, 2);
    let mut data = Data::new(&model);
    let mut q = [0.0, 0.3, 0.3, 0.3];
    let report = solver
        .solve(&model, &mut data, &[a, b], &mut q, &IkOptions::default())
        .unwrap();
    assert!(!report.converged);
    let p = data.frame_poses[tip].translation.vector;
    assert!((p - a.position).norm() < (p - b.position).norm());
}

#[test]
fn bad_input_is_an_error_naming_it() {
    let model = builtin::seed_finger().unwrap();
    let tip = model.fingers()[0].tip_frame;
    let good = IkTarget::position(tip, Vector3::new(0.04, 0.0, 0.03));
    let mut solver = IkSolver::new(&model, 1);
    let mut data = Data::new(&model);
    let options = IkOptions::default();
    let mut q = [0.0; 4];
    let mut solve = |targets: &[IkTarget], q: &mut [f64], options: &IkOptions| {
        solver
            .solve(&model, &mut data, targets, q, options)
            .unwrap_err()
            .to_string()
    };
    assert!(solve(&[good], &mut [0.0; 3], &options).contains("q has length 3"));
    assert!(solve(&[good], &mut [0.0, f64::NAN, 0.0, 0.0], &options).contains("q is not finite"));
    let nan = IkTarget::position(tip, Vector3::new(0.0, f64::NAN, 0.0));
    assert!(solve(&[nan], &mut q, &options).contains("position of IK target 0"));
    let far_frame = IkTarget::position(99, Vector3::zeros());
    assert!(solve(&[far_frame], &mut q, &options).contains("frame index 99"));
    let negative = good.with_weight(-1.0);
    assert!(solve(&[negative], &mut q, &options).contains("weight of IK target 0"));
    let inf = good.with_weight(f64::INFINITY);
    assert!(solve(&[inf], &mut q, &options).contains("weight of IK target 0"));
    assert!(solve(&[good, good], &mut q, &options).contains("at most 1"));
    let mut bad_rotation = good;
    bad_rotation.orientation = Some(UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
        2.0, 0.0, 0.0, 0.0,
    )));
    assert!(solve(&[bad_rotation], &mut q, &options).contains("orientation of IK target 0"));
    let mut bad_options = options;
    bad_options.initial_damping = 0.0;
    assert!(solve(&[good], &mut q, &bad_options).contains("initial_damping"));
    let mut bad_options = options;
    bad_options.position_tolerance = f64::NAN;
    assert!(solve(&[good], &mut q, &bad_options).contains("position_tolerance"));
    assert_eq!(q, [0.0; 4], "a rejected call leaves q alone");

    // A solver built for another model.
    let hand = builtin::seed_hand().unwrap();
    let mut hand_data = Data::new(&hand);
    let err = IkSolver::new(&model, 1)
        .solve(&hand, &mut hand_data, &[good], &mut [0.0; 20], &options)
        .unwrap_err();
    assert!(
        matches!(
            err,
            KinematicsError::Input(InputError::LengthMismatch { .. })
        ),
        "{err}"
    );
}

#[test]
fn continuous_coordinates_are_not_bounded() {
    // A planar 2R arm with continuous joints: the target behind the base
    // needs θ1 past π from a start near 3; nothing clamps it back.
    use hand_kinematics::{FrameKind, JointLimits, JointSpec, ModelBuilder};

    let mut b = ModelBuilder::new("continuous_2r");
    let mut spec = JointSpec::revolute("j1", None, Pose::identity(), Vector3::z(), 0.0, 0.0);
    spec.limits = JointLimits::unbounded();
    let j1 = b.add_joint(spec).unwrap();
    let mut spec = JointSpec::revolute(
        "j2",
        Some(j1),
        Pose::translation(0.04, 0.0, 0.0),
        Vector3::z(),
        0.0,
        0.0,
    );
    spec.limits = JointLimits::unbounded();
    let j2 = b.add_joint(spec).unwrap();
    let tip = b
        .add_frame(
            "tip",
            Some(j2),
            Pose::translation(0.03, 0.0, 0.0),
            FrameKind::Fingertip,
        )
        .unwrap();
    b.add_finger("arm", tip).unwrap();
    let model = b.build().unwrap();
    let goal = [3.6, 0.8];
    let targets = fingertip_targets(&model, &goal, false);
    let mut solver = IkSolver::new(&model, 1);
    let mut data = Data::new(&model);
    let mut q = [3.0, 0.5];
    let report = solver
        .solve(&model, &mut data, &targets, &mut q, &IkOptions::default())
        .unwrap();
    assert!(report.converged, "{report:?}");
    // The elbow-up branch of the start: θ1 = 3.6, θ2 = 0.8 again.
    assert!(
        (q[0] - 3.6).abs() < 1e-6 && (q[1] - 0.8).abs() < 1e-6,
        "{q:?}"
    );
}
