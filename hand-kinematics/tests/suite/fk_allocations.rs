//! Forward kinematics, frame Jacobians and J̇ allocate nothing once `Data`
//! exists (a counting global allocator proves it).

use hand_kinematics::{
    builtin, forward_kinematics, forward_kinematics_velocity, frame_jacobian,
    frame_jacobian_time_variation, Data,
};
use nalgebra::Matrix6xX;

#[test]
fn hot_kinematic_calls_do_not_allocate() {
    for name in ["seed_hand", "biomimetic_hand", "seed_finger_coupled"] {
        let model = builtin::by_name(name).unwrap();
        let mut data = Data::new(&model);
        let mut jac = Matrix6xX::zeros(model.nq());
        let mut jdot = Matrix6xX::zeros(model.nq());
        let q: Vec<f64> = (0..model.nq()).map(|i| 0.1 * i as f64).collect();
        let qd: Vec<f64> = (0..model.nq()).map(|i| 0.3 - 0.05 * i as f64).collect();
        let before = dexhand_tests::allocation_count();
        for _ in 0..10 {
            forward_kinematics(&model, &mut data, &q).unwrap();
            for frame in model.fingertip_frames() {
                frame_jacobian(&model, &data, frame, &mut jac).unwrap();
            }
            forward_kinematics_velocity(&model, &mut data, &q, &qd).unwrap();
            for frame in model.fingertip_frames() {
                frame_jacobian_time_variation(&model, &data, frame, &mut jdot).unwrap();
                hand_kinematics::compute_frame_jacobian(&model, &mut data, &q, frame, &mut jac)
                    .unwrap();
            }
        }
        let after = dexhand_tests::allocation_count();
        assert_eq!(
            after - before,
            0,
            "{name}: {} allocations in hot calls",
            after - before
        );
    }
}

#[test]
fn the_counter_sees_allocations() {
    let before = dexhand_tests::allocation_count();
    let v = std::hint::black_box(vec![1u8; 64]);
    assert!(dexhand_tests::allocation_count() > before);
    drop(v);
}
