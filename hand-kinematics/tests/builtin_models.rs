//! The built-in models have the geometry their source papers state.

use approx::assert_relative_eq;
use hand_kinematics::dh::dh_chain_transform;
use hand_kinematics::{builtin, forward_kinematics, Data, Model};
use nalgebra::Vector3;

fn tip_at(model: &Model, finger: usize, q: &[f64]) -> nalgebra::Isometry3<f64> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q).unwrap();
    data.frame_poses[model.fingers()[finger].tip_frame]
}

#[test]
fn seed_finger_matches_the_dh_product_of_papers_001() {
    let model = builtin::seed_finger().unwrap();
    assert_eq!((model.nj(), model.nq()), (4, 4));
    let rows = builtin::hand_file("seed_finger")
        .unwrap()
        .dh_rows(0)
        .unwrap();
    // Table of papers/001 in SI units.
    let expected = [
        (0.010, 0.0, 90f64),
        (0.0, 0.030, 0.0),
        (0.0, 0.025, 0.0),
        (0.005, 0.0, -90.0),
    ];
    for (row, (d, a, alpha)) in rows.iter().zip(expected) {
        assert_relative_eq!(row.d, d, epsilon = 1e-15);
        assert_relative_eq!(row.a, a, epsilon = 1e-15);
        assert_relative_eq!(row.alpha, alpha.to_radians(), epsilon = 1e-15);
    }
    // Straight finger: tip at (a2 + a3, −d4, d1).
    let tip = tip_at(&model, 0, &[0.0; 4]);
    assert_relative_eq!(
        tip.translation.vector,
        Vector3::new(0.055, -0.005, 0.010),
        epsilon = 1e-15
    );
    for q in [
        [0.1, 0.2, 0.3, 0.4],
        [-0.3, 1.2, 0.7, 1.5],
        [0.2, 0.0, 1.5, 0.2],
    ] {
        let reference = dh_chain_transform(hand_kinematics::DhConvention::Standard, &rows, &q);
        let tip = tip_at(&model, 0, &q);
        assert_relative_eq!(
            tip.to_homogeneous(),
            reference.to_homogeneous(),
            epsilon = 1e-14
        );
    }
}

#[test]
fn coupled_seed_finger_follows_theta4_equals_k_theta3() {
    let model = builtin::seed_finger_coupled().unwrap();
    assert_eq!((model.nj(), model.nq()), (4, 3));
    let free = builtin::seed_finger().unwrap();
    let q = [0.1, 0.5, 0.9];
    let coupled = tip_at(&model, 0, &q);
    let reference = tip_at(&free, 0, &[0.1, 0.5, 0.9, 0.9 * 2.0 / 3.0]);
    assert_relative_eq!(
        coupled.to_homogeneous(),
        reference.to_homogeneous(),
        epsilon = 1e-14
    );
}
