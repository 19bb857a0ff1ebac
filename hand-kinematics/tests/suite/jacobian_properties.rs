//! Frame Jacobians and their time derivative against central finite
//! differences of forward kinematics, on every built-in model and every frame.

use hand_kinematics::dh_chain_transform;
use hand_kinematics::{
    builtin, forward_kinematics, forward_kinematics_velocity, frame_jacobian,
    frame_jacobian_time_variation, Data, Model,
};
use nalgebra::{Matrix6xX, Vector3};
use proptest::prelude::*;
use rand::SeedableRng;

use dexhand_tests::TEST_MODELS as MODELS;

/// A built-in model, or a real hand from `shared/models` beside the checkout.
fn load(name: &str) -> Model {
    let source = dexhand_tests::model_source(name).unwrap_or_else(|e| panic!("{e}"));
    builtin::load(&source).unwrap()
}

/// Rotation vector of the small rotation R_b R_aᵀ (world frame), as the
/// axial vector of its skew part: exact to O(θ³), unlike an acos.
fn world_rotation_delta(a: &hand_kinematics::Pose, b: &hand_kinematics::Pose) -> Vector3<f64> {
    let r = (b.rotation * a.rotation.inverse()).into_inner();
    Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5
}

/// Central finite difference of every frame's pose along coordinate `c`,
/// as [linear; angular] world-aligned velocities.
fn fd_jacobian(model: &Model, q: &[f64], frame: usize, h: f64) -> Matrix6xX<f64> {
    let mut data = Data::new(model);
    let mut jac = Matrix6xX::zeros(model.nq());
    for c in 0..model.nq() {
        let mut qp = q.to_vec();
        let mut qm = q.to_vec();
        qp[c] += h;
        qm[c] -= h;
        forward_kinematics(model, &mut data, &qp).unwrap();
        let plus = data.frame_poses[frame];
        forward_kinematics(model, &mut data, &qm).unwrap();
        let minus = data.frame_poses[frame];
        let lin = (plus.translation.vector - minus.translation.vector) / (2.0 * h);
        let ang = world_rotation_delta(&minus, &plus) / (2.0 * h);
        jac.fixed_view_mut::<3, 1>(0, c).copy_from(&lin);
        jac.fixed_view_mut::<3, 1>(3, c).copy_from(&ang);
    }
    jac
}

fn random_posture(model: &Model, seed: u64) -> Vec<f64> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    model.random_configuration(&mut rng).as_slice().to_vec()
}

fn analytic_jacobian(model: &Model, q: &[f64], frame: usize) -> Matrix6xX<f64> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q).unwrap();
    let mut jac = Matrix6xX::zeros(model.nq());
    frame_jacobian(model, &data, frame, &mut jac).unwrap();
    jac
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn jacobian_matches_finite_differences(model_index in 0..MODELS.len(), seed in any::<u64>()) {
        let model = load(MODELS[model_index]);
        let q = random_posture(&model, seed);
        for frame in 0..model.frames().len() {
            let analytic = analytic_jacobian(&model, &q, frame);
            let numeric = fd_jacobian(&model, &q, frame, 1e-6);
            let err = (&analytic - &numeric).abs().max();
            prop_assert!(err < 1e-8, "{} frame {}: |J − J_fd| = {err:e}", model.name, model.frames()[frame].name);
        }
    }

    #[test]
    fn jacobian_time_variation_matches_finite_differences(model_index in 0..MODELS.len(), seed in any::<u64>()) {
        let model = load(MODELS[model_index]);
        let q = random_posture(&model, seed);
        let qd = random_posture(&model, seed.wrapping_add(1));
        let h = 1e-6;
        let mut data = Data::new(&model);
        forward_kinematics_velocity(&model, &mut data, &q, &qd).unwrap();
        let mut jdot = Matrix6xX::zeros(model.nq());
        for frame in model.fingertip_frames() {
            frame_jacobian_time_variation(&model, &data, frame, &mut jdot).unwrap();
            let step = |s: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(a, b)| a + s * b).collect() };
            let numeric = (analytic_jacobian(&model, &step(h), frame) - analytic_jacobian(&model, &step(-h), frame)) / (2.0 * h);
            let err = (&jdot - &numeric).abs().max();
            prop_assert!(err < 1e-7, "{} frame {}: |J̇ − J̇_fd| = {err:e}", model.name, model.frames()[frame].name);
        }
    }
}

#[test]
fn coupled_jacobian_is_the_joint_jacobian_times_the_coupling_matrix() {
    let coupled = builtin::seed_finger_coupled().unwrap();
    let free = builtin::seed_finger().unwrap();
    let q = [0.1, 0.4, 0.7];
    let theta = [0.1, 0.4, 0.7, 0.7 * 2.0 / 3.0];
    let tip = coupled.fingers()[0].tip_frame;
    let j_coupled = analytic_jacobian(&coupled, &q, tip);
    let j_free = analytic_jacobian(&free, &theta, free.fingers()[0].tip_frame);
    let s = coupled.coupling_matrix();
    let expected = Matrix6xX::from_iterator(3, (&j_free * &s).iter().copied());
    assert!((j_coupled - expected).abs().max() < 1e-15);
}

#[test]
fn seed_finger_joint4_moves_only_the_tip_orientation() {
    // Link 4 lies on its own joint axis (d4 along z3): column 4 has no linear part.
    let model = builtin::seed_finger().unwrap();
    let j = analytic_jacobian(&model, &[0.2, 0.5, 0.3, 0.4], model.fingers()[0].tip_frame);
    assert!(j.fixed_view::<3, 1>(0, 3).norm() < 1e-15);
    assert!((j.fixed_view::<3, 1>(3, 3).norm() - 1.0).abs() < 1e-15);
}

/// A random two-finger hand: standard or modified D-H, revolute and prismatic
/// rows, random base poses, and a coupling in the first finger.
fn random_hand(seed: u64) -> (hand_kinematics::HandFile, Model) {
    use hand_kinematics::hand_file::{CouplingSpec, FingerSpec, JointRowSpec, PoseSpec, Quantity};
    use hand_kinematics::{DhConvention, HandFile, JointKind};
    use rand::Rng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut n = |lo: f64, hi: f64| Quantity::Number(rng.random_range(lo..hi));
    let mut fingers = Vec::new();
    for f in 0..2 {
        let mut joints = Vec::new();
        for k in 0..4 {
            let prismatic = k == 2 && f == 1;
            joints.push(JointRowSpec {
                name: Some(format!("f{f}_j{k}")),
                kind: Some(if prismatic {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                }),
                theta_offset: n(-1.0, 1.0),
                d: n(-0.02, 0.02),
                a: n(0.0, 0.04),
                alpha: n(-2.0, 2.0),
                lower: Some(Quantity::Number(-1.0)),
                upper: Some(Quantity::Number(1.0)),
                coupling: (f == 0 && k == 3).then(|| CouplingSpec {
                    leader: "f0_j2".into(),
                    ratio: -0.7,
                    offset: Quantity::Number(0.1),
                }),
                ..Default::default()
            });
        }
        fingers.push({
            let mut finger = FingerSpec::default();
            finger.name = format!("finger{f}");
            finger.origin = PoseSpec {
                xyz: [n(-0.05, 0.05), n(-0.05, 0.05), n(-0.05, 0.05)],
                rpy: [n(-3.0, 3.0), n(-1.5, 1.5), n(-3.0, 3.0)],
            };
            finger.tip = PoseSpec {
                xyz: [n(-0.01, 0.01), n(-0.01, 0.01), n(-0.01, 0.01)],
                rpy: Default::default(),
            };
            finger.link_radius = Quantity::Number(0.005);
            finger.base = None;
            finger.joints = joints;
            finger
        });
    }
    let file = HandFile {
        name: format!("random_{seed}"),
        convention: if seed.is_multiple_of(2) {
            DhConvention::Standard
        } else {
            DhConvention::Modified
        },
        length_unit: "m".into(),
        angle_unit: "rad".into(),
        fingers,
        ..Default::default()
    };
    let model = file.to_model().unwrap();
    (file, model)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn random_dh_hands_jacobians_match_finite_differences(seed in any::<u64>()) {
        let (_, model) = random_hand(seed);
        prop_assert_eq!((model.nj(), model.nq()), (8, 7));
        let q = random_posture(&model, seed ^ 0x5eed);
        for frame in 0..model.frames().len() {
            let err = (analytic_jacobian(&model, &q, frame) - fd_jacobian(&model, &q, frame, 1e-6)).abs().max();
            prop_assert!(err < 1e-8, "frame {}: {err:e}", model.frames()[frame].name);
        }
        let qd = random_posture(&model, seed ^ 0xd07);
        let mut data = Data::new(&model);
        forward_kinematics_velocity(&model, &mut data, &q, &qd).unwrap();
        let mut jdot = Matrix6xX::zeros(model.nq());
        for frame in model.fingertip_frames() {
            frame_jacobian_time_variation(&model, &data, frame, &mut jdot).unwrap();
            let step = |s: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(a, b)| a + s * b).collect() };
            let numeric = (analytic_jacobian(&model, &step(1e-6), frame) - analytic_jacobian(&model, &step(-1e-6), frame)) / 2e-6;
            let err = (&jdot - &numeric).abs().max();
            prop_assert!(err < 1e-7, "J̇ frame {}: {err:e}", model.frames()[frame].name);
        }
    }

    #[test]
    fn random_dh_fingers_match_the_textbook_dh_product(seed in any::<u64>()) {
        // Finger 1 is uncoupled: its tip equals origin · A_1(q_1) ⋯ A_4(q_4) · tip.
        let (file, model) = random_hand(seed);
        let q = random_posture(&model, seed ^ 0xabc);
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &q).unwrap();
        let finger = &model.fingers()[1];
        let coords: Vec<f64> = finger.joints.iter().map(|&j| q[model.joints()[j].coupling.coordinate]).collect();
        let reference = file.finger_origin(1).unwrap()
            * dh_chain_transform(file.convention, &file.dh_rows(1).unwrap(), &coords)
            * file.finger_tip(1).unwrap();
        let err = (data.frame_poses[finger.tip_frame].to_homogeneous() - reference.to_homogeneous()).abs().max();
        prop_assert!(err < 1e-14, "tip differs from the D-H product by {err:e}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn chain_only_jacobian_equals_the_full_one(model_index in 0..MODELS.len(), seed in any::<u64>()) {
        let model = load(MODELS[model_index]);
        let q = random_posture(&model, seed);
        let mut data = Data::new(&model);
        let mut jac = Matrix6xX::zeros(model.nq());
        for frame in 0..model.frames().len() {
            hand_kinematics::compute_frame_jacobian(&model, &mut data, &q, frame, &mut jac).unwrap();
            prop_assert_eq!(&jac, &analytic_jacobian(&model, &q, frame));
        }
    }
}
