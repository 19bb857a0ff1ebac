//! The dynamics algorithms allocate nothing once `DynamicsData` exists.

use hand_dynamics::batch::{self, BatchData};
use hand_dynamics::{
    aba, coriolis_matrix, crba, forward_dynamics, forward_dynamics_derivatives, gravity,
    kinetic_energy, nonlinear_effects, potential_energy, rnea, rnea_derivatives, DynamicsData,
};
use hand_kinematics::builtin;

#[test]
fn dynamics_hot_calls_do_not_allocate() {
    for name in ["seed_hand", "seed_finger_coupled", "biomimetic_hand"] {
        let model = builtin::by_name(name).unwrap();
        let mut data = DynamicsData::new(&model);
        let q: Vec<f64> = (0..model.nq()).map(|i| 0.1 * i as f64).collect();
        let v: Vec<f64> = (0..model.nq()).map(|i| 0.5 - 0.1 * i as f64).collect();
        let a: Vec<f64> = (0..model.nq()).map(|i| 0.2 * i as f64 - 1.0).collect();
        let before = dexhand_tests::allocation_count();
        for _ in 0..5 {
            rnea(&model, &mut data, &q, &v, &a).unwrap();
            nonlinear_effects(&model, &mut data, &q, &v).unwrap();
            crba(&model, &mut data, &q).unwrap();
            coriolis_matrix(&model, &mut data, &q, &v).unwrap();
            gravity(&model, &mut data, &q).unwrap();
            forward_dynamics(&model, &mut data, &q, &v, &a).unwrap();
            if !model.has_couplings() {
                aba(&model, &mut data, &q, &v, &a).unwrap();
            }
            kinetic_energy(&model, &mut data, &q, &v).unwrap();
            potential_energy(&model, &mut data, &q).unwrap();
            rnea_derivatives(&model, &mut data, &q, &v, &a).unwrap();
            forward_dynamics_derivatives(&model, &mut data, &q, &v, &a).unwrap();
        }
        let count = dexhand_tests::allocation_count() - before;
        assert_eq!(count, 0, "{name}: {count} allocations");
    }
}

#[test]
fn batch_calls_do_not_allocate() {
    for name in ["seed_hand", "seed_finger_coupled", "biomimetic_hand"] {
        let model = builtin::by_name(name).unwrap();
        let mut data = BatchData::new(&model);
        let (nq, n) = (model.nq(), 2 * batch::LANES + 1);
        let q: Vec<f64> = (0..n * nq).map(|i| 0.01 * i as f64).collect();
        let v: Vec<f64> = (0..n * nq).map(|i| 0.5 - 0.01 * i as f64).collect();
        let mut out = vec![0.0; n * nq];
        let mut m = vec![0.0; n * nq * nq];
        let before = dexhand_tests::allocation_count();
        for _ in 0..5 {
            batch::rnea(&model, &mut data, &q, &v, &q, &mut out).unwrap();
            batch::crba(&model, &mut data, &q, &mut m).unwrap();
            if !model.has_couplings() {
                batch::aba(&model, &mut data, &q, &v, &q, &mut out).unwrap();
            }
        }
        let count = dexhand_tests::allocation_count() - before;
        assert_eq!(count, 0, "{name}: {count} allocations");
    }
}
