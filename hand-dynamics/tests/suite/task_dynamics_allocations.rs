//! `TaskDynamics::compute` allocates nothing once its buffers exist.

use hand_dynamics::{DynamicsData, TaskDynamics, TaskSpace};
use hand_kinematics::builtin;

#[test]
fn task_dynamics_compute_does_not_allocate() {
    for (name, finger) in [("seed_hand", "index"), ("modular_hand", "thumb")] {
        let model = builtin::by_name(name).unwrap();
        let mut data = DynamicsData::new(&model);
        let mut task = TaskDynamics::new(&model, finger, TaskSpace::Translation).unwrap();
        let q: Vec<f64> = (0..model.nq()).map(|i| 0.3 + 0.01 * i as f64).collect();
        let v: Vec<f64> = (0..model.nq()).map(|i| 0.5 - 0.1 * i as f64).collect();
        let tau: Vec<f64> = (0..model.nq()).map(|i| 0.02 * i as f64).collect();
        task.compute(&model, &mut data, &q, &v, &tau).unwrap();
        let before = dexhand_tests::allocation_count();
        for _ in 0..5 {
            task.compute(&model, &mut data, &q, &v, &tau).unwrap();
        }
        let count = dexhand_tests::allocation_count() - before;
        assert_eq!(count, 0, "{name} {finger}: {count} allocations");
        assert!(task.mass().iter().all(|x| x.is_finite()));
    }
}
