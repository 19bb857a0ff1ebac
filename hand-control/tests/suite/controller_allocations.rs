//! Every controller's torque call allocates nothing (a counting global
//! allocator), with every term of its law active.

use dexhand_tests::allocation_count;
use hand_control::{
    CartesianImpedance, CartesianImpedanceConfig, ComputedTorque, Controller, HybridPostureForce,
    OperationalSpaceConfig, OperationalSpaceControl, Pid, PidConfig, Reference, State,
};
use hand_dynamics::DynamicsData;
use nalgebra::Vector3;

#[test]
fn torque_calls_allocate_nothing() {
    let model = hand_kinematics::builtin::seed_hand().unwrap();
    let n = model.nq();
    let q: Vec<f64> = (0..n).map(|i| 0.2 + 0.01 * i as f64).collect();
    let qd: Vec<f64> = (0..n).map(|i| 0.1 - 0.01 * i as f64).collect();
    let mut reference = Reference::hold(&model, &vec![0.3; n]).unwrap();
    reference.qd.fill(0.05);
    reference.qdd.fill(0.5);
    for tip in &mut reference.tips {
        tip.force = Vector3::new(0.1, -0.2, 0.3);
        tip.velocity = Vector3::new(0.01, 0.0, 0.0);
    }
    let mut pid_config = PidConfig::uniform(&model, 1.0, 2.0, 0.05);
    pid_config.derivative_time_constant = 0.01;
    pid_config.integral_limit.fill(0.1);
    pid_config.torque_limit.fill(0.5);
    pid_config.gravity_compensation = true;
    let mut impedance = CartesianImpedanceConfig::uniform(&model, 200.0, 2.0);
    impedance.null_stiffness.fill(0.5);
    impedance.null_damping.fill(0.01);
    let mut controllers: Vec<Box<dyn Controller>> = vec![
        Box::new(Pid::new(&model, pid_config).unwrap()),
        Box::new(ComputedTorque::critically_damped(&model, 20.0).unwrap()),
        Box::new(HybridPostureForce::new(&model, &vec![1.0; n], &vec![0.01; n], true).unwrap()),
        Box::new(CartesianImpedance::new(&model, impedance).unwrap()),
        Box::new(
            OperationalSpaceControl::new(
                &model,
                OperationalSpaceConfig::for_model(&model, 20.0, 0.5, 0.01),
            )
            .unwrap(),
        ),
    ];
    let mut data = DynamicsData::new(&model);
    let mut tau = vec![0.0; n];
    for controller in &mut controllers {
        controller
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
            let state = State::new(k as f64 * 1e-3, &q, &qd);
            controller
                .torque(&model, &mut data, &state, &reference, &mut tau)
                .unwrap();
        }
        assert_eq!(
            allocation_count() - before,
            0,
            "{} allocated per call",
            controller.name()
        );
    }
}
