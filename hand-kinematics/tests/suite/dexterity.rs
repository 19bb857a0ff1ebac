//! Dexterity measures against closed forms on a planar 2R chain, and
//! w = Π σ = √det(J Jᵀ) on the built-in fingers.

use approx::assert_relative_eq;
use hand_kinematics::Pose;
use hand_kinematics::{
    builtin, finger_dexterity, finger_jacobian, forward_kinematics, Data, Dexterity, FrameKind,
    JacobianPart, JointSpec, Model, ModelBuilder,
};
use nalgebra::{DMatrix, Vector3};
use proptest::prelude::*;

/// Two revolute joints about z, links l1 and l2 along x: the planar 2R arm.
fn planar_2r(l1: f64, l2: f64) -> Model {
    let mut b = ModelBuilder::new("planar_2r");
    let lim = std::f64::consts::PI;
    let j1 = b
        .add_joint(JointSpec::revolute(
            "j1",
            None,
            Pose::identity(),
            Vector3::z(),
            -lim,
            lim,
        ))
        .unwrap();
    let j2 = b
        .add_joint(JointSpec::revolute(
            "j2",
            Some(j1),
            Pose::translation(l1, 0.0, 0.0),
            Vector3::z(),
            -lim,
            lim,
        ))
        .unwrap();
    let tip = b
        .add_frame(
            "tip",
            Some(j2),
            Pose::translation(l2, 0.0, 0.0),
            FrameKind::Fingertip,
        )
        .unwrap();
    b.add_finger("arm", tip).unwrap();
    b.build().unwrap()
}

fn dexterity_at(model: &Model, q: &[f64], part: JacobianPart) -> Dexterity {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q).unwrap();
    finger_dexterity(model, &data, 0, part).unwrap()
}

/// √det(M) of a symmetric positive semi-definite M by its LU determinant.
fn sqrt_det(m: DMatrix<f64>) -> f64 {
    m.determinant().max(0.0).sqrt()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn planar_2r_matches_the_closed_forms(
        l1 in 0.01..0.1f64,
        l2 in 0.01..0.1f64,
        t1 in -3.0..3.0f64,
        t2 in -3.0..3.0f64,
    ) {
        let model = planar_2r(l1, l2);
        let d = dexterity_at(&model, &[t1, t2], JacobianPart::Translational);
        // w = l1 l2 |sin θ2|.
        prop_assert!((d.manipulability - l1 * l2 * t2.sin().abs()).abs() < 1e-15);
        // σ² are the eigenvalues of JᵀJ: (T ± √(T² − 4D)) / 2 with
        // T = l1² + 2 l2² + 2 l1 l2 cos θ2 and D = (l1 l2 sin θ2)².
        let trace = l1 * l1 + 2.0 * l2 * l2 + 2.0 * l1 * l2 * t2.cos();
        let det = (l1 * l2 * t2.sin()).powi(2);
        let root = (trace * trace - 4.0 * det).max(0.0).sqrt();
        let (s1, s2) = (((trace + root) / 2.0).sqrt(), ((trace - root) / 2.0).max(0.0).sqrt());
        prop_assert_eq!(d.singular_values.len(), 2);
        prop_assert!((d.singular_values[0] - s1).abs() < 1e-12);
        prop_assert!((d.singular_values[1] - s2).abs() < 1e-9);
        // η = σ_min/σ_max = √((T − √(T²−4D)) / (T + √(T²−4D))), independent of θ1.
        let eta = ((trace - root) / (trace + root)).max(0.0).sqrt();
        prop_assert!((d.inverse_condition - eta).abs() < 1e-7);
        let turned = dexterity_at(&model, &[t1 + 1.0, t2], JacobianPart::Translational);
        prop_assert!((turned.inverse_condition - d.inverse_condition).abs() < 1e-9);
    }

    #[test]
    fn manipulability_is_the_product_of_singular_values_and_sqrt_det(
        u in prop::collection::vec(0.0..=1.0f64, 4),
    ) {
        let model = builtin::seed_finger().unwrap();
        let q: Vec<f64> = model
            .coordinates()
            .iter()
            .zip(&u)
            .map(|(c, u)| c.limits.lower + u * (c.limits.upper - c.limits.lower))
            .collect();
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &q).unwrap();
        // 3 × 4: Yoshikawa's √det(J Jᵀ).
        let j = finger_jacobian(&model, &data, 0, JacobianPart::Translational).unwrap();
        let d = Dexterity::from_jacobian(&j).unwrap();
        let product: f64 = d.singular_values.iter().product();
        prop_assert!((d.manipulability - product).abs() < 1e-18);
        prop_assert!((d.manipulability - sqrt_det(&j * j.transpose())).abs() < 1e-9);
        // 6 × 4: more rows than coordinates, w = √det(Jᵀ J).
        let j = finger_jacobian(&model, &data, 0, JacobianPart::Full).unwrap();
        let d = Dexterity::from_jacobian(&j).unwrap();
        prop_assert_eq!(d.singular_values.len(), 4);
        prop_assert!((d.manipulability - sqrt_det(j.transpose() * &j)).abs() < 1e-9);
        prop_assert!(d.singular_values.windows(2).all(|w| w[0] >= w[1]));
        prop_assert!((0.0..=1.0).contains(&d.inverse_condition));
    }
}

#[test]
fn the_straight_2r_arm_is_singular() {
    let model = planar_2r(0.04, 0.03);
    for t2 in [0.0, std::f64::consts::PI] {
        let d = dexterity_at(&model, &[0.7, t2], JacobianPart::Translational);
        assert!(d.inverse_condition < 1e-12, "{d:?}");
        assert!(d.manipulability < 1e-15, "{d:?}");
        // Both columns are tangential, of lengths |l1 ± l2| and l2:
        // σ₁ = √((l1 ± l2)² + l2²).
        let reach = if t2 == 0.0 { 0.07 } else { 0.01 };
        assert_relative_eq!(
            d.singular_values[0],
            (reach * reach + 0.03f64 * 0.03).sqrt(),
            epsilon = 1e-12
        );
    }
}

#[test]
fn the_2r_arm_is_isotropic_at_l1_sqrt2_l2_and_135_degrees() {
    // Classic result: l1 = √2 l2, θ2 = ±3π/4 gives JᵀJ = l2² I.
    let l2 = 0.03;
    let model = planar_2r(2f64.sqrt() * l2, l2);
    for t2 in [0.75 * std::f64::consts::PI, -0.75 * std::f64::consts::PI] {
        let d = dexterity_at(&model, &[0.2, t2], JacobianPart::Translational);
        assert_relative_eq!(d.inverse_condition, 1.0, epsilon = 1e-7);
        assert_relative_eq!(d.singular_values[0], l2, epsilon = 1e-12);
        assert_relative_eq!(d.manipulability, l2 * l2, epsilon = 1e-15);
    }
}

#[test]
fn full_part_of_the_2r_arm_adds_the_rotation_rows() {
    // J = [J_v; J_ω], J_ω = [[0,0],[0,0],[1,1]]: JᵀJ = J_vᵀJ_v + 11ᵀ.
    let (l1, l2, t2) = (0.04, 0.03, 0.9f64);
    let model = planar_2r(l1, l2);
    let d = dexterity_at(&model, &[0.3, t2], JacobianPart::Full);
    let a = l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * t2.cos() + 1.0;
    let b = l2 * l2 + l1 * l2 * t2.cos() + 1.0;
    let c = l2 * l2 + 1.0;
    assert_relative_eq!(d.manipulability, (a * c - b * b).sqrt(), epsilon = 1e-12);
}

#[test]
fn a_finger_of_the_hand_is_measured_on_its_own_coordinates() {
    // The index finger of seed_hand is the seed finger rotated and moved:
    // the same singular values at the same joint angles. Restricting J to
    // the finger's 4 columns matters for the 6-row part, whose Π σ over
    // min(6, 20) = 6 values would vanish on the 20 hand columns.
    let finger = builtin::seed_finger().unwrap();
    let hand = builtin::seed_hand().unwrap();
    let index = hand
        .fingers()
        .iter()
        .position(|f| f.name == "index")
        .unwrap();
    let angles = [0.1, 0.5, 0.7, 0.3];
    let mut q = vec![0.0; hand.nq()];
    for (k, &c) in hand.fingers()[index].coordinates.iter().enumerate() {
        q[c] = angles[k];
    }
    let mut data = Data::new(&hand);
    forward_kinematics(&hand, &mut data, &q).unwrap();
    for part in [JacobianPart::Translational, JacobianPart::Full] {
        let in_hand = finger_dexterity(&hand, &data, index, part).unwrap();
        let alone = dexterity_at(&finger, &angles, part);
        assert_eq!(in_hand.singular_values.len(), alone.singular_values.len());
        for (a, b) in in_hand.singular_values.iter().zip(&alone.singular_values) {
            assert_relative_eq!(a, b, epsilon = 1e-12);
        }
        assert!(in_hand.manipulability > 0.0);
    }
}

#[test]
fn couplings_are_included() {
    // θ4 = (2/3) θ3: the coupled finger's third column is J3 + (2/3) J4 of
    // the free finger.
    let coupled = builtin::seed_finger_coupled().unwrap();
    let free = builtin::seed_finger().unwrap();
    let mut data = Data::new(&coupled);
    forward_kinematics(&coupled, &mut data, &[0.1, 0.4, 0.6]).unwrap();
    let jc = finger_jacobian(&coupled, &data, 0, JacobianPart::Full).unwrap();
    let mut data = Data::new(&free);
    forward_kinematics(&free, &mut data, &[0.1, 0.4, 0.6, 0.4]).unwrap();
    let jf = finger_jacobian(&free, &data, 0, JacobianPart::Full).unwrap();
    assert_eq!(jc.shape(), (6, 3));
    let expected = jf.column(2) + jf.column(3) * (2.0 / 3.0);
    assert_relative_eq!(jc.column(2).into_owned(), expected, epsilon = 1e-15);
}

#[test]
fn bad_finger_index_and_non_finite_jacobian_are_errors() {
    let model = builtin::seed_finger().unwrap();
    let data = Data::new(&model);
    let err = finger_dexterity(&model, &data, 3, JacobianPart::Full).unwrap_err();
    assert!(err.to_string().contains("finger index"), "{err}");
    let nan = DMatrix::from_element(3, 2, f64::NAN);
    assert!(Dexterity::from_jacobian(&nan).is_err());
    let zero = Dexterity::from_jacobian(&DMatrix::zeros(3, 2)).unwrap();
    assert_eq!((zero.inverse_condition, zero.manipulability), (0.0, 0.0));
}
