//! `Integrator::step` and `Simulator::step` allocate nothing once built.

use hand_dynamics::{DynamicsData, Integrator, IntegratorKind, Simulator};
use hand_kinematics::builtin;

#[test]
fn steps_do_not_allocate() {
    for name in ["seed_hand", "seed_finger_coupled", "biomimetic_hand"] {
        for kind in [
            IntegratorKind::Rk4,
            IntegratorKind::SemiImplicitEuler,
            IntegratorKind::ImplicitVelocity,
        ] {
            let model = builtin::by_name(name).unwrap();
            let nq = model.nq();
            let tau: Vec<f64> = (0..nq).map(|i| 0.01 * (i as f64 - 3.0)).collect();
            let mut data = DynamicsData::new(&model);
            let mut integrator = Integrator::new(&model, kind);
            // A linear feedback (used by the implicit step only).
            integrator
                .set_linear_feedback(&vec![2.0; nq], &vec![0.05; nq])
                .unwrap();
            let mut q = model.neutral().as_slice().to_vec();
            let mut v: Vec<f64> = (0..nq).map(|i| 0.3 - 0.05 * i as f64).collect();
            let mut sim = Simulator::new(model.clone(), kind, 1e-3).unwrap();
            let upper = model.upper_limits().as_slice().to_vec();
            let (mut q_up, mut v_up, push) = (upper.clone(), vec![0.0; nq], vec![1.0; nq]);
            let before = dexhand_tests::allocation_count();
            for _ in 0..50 {
                integrator
                    .step(&model, &mut data, &mut q, &mut v, &tau, 1e-3)
                    .unwrap();
                sim.step(&tau).unwrap();
            }
            // Pressed against the upper stops: the held-set solve runs too.
            for _ in 0..20 {
                integrator
                    .step(&model, &mut data, &mut q_up, &mut v_up, &push, 1e-3)
                    .unwrap();
            }
            let count = dexhand_tests::allocation_count() - before;
            assert_eq!(q_up, upper);
            assert_eq!(count, 0, "{name} {kind:?}: {count} allocations");
            assert!(sim.time() > 0.049);
        }
    }
}
