//! Hybrid posture/force control pressing a fingertip on a stiff wall: the
//! steady contact force equals the set-point F_d, up to the posture
//! spring's share, which shrinks as the wall stiffens.

use hand_control::{
    add_transpose_force, Controller, HybridPostureForce, Reference, State, TipForceMap,
};
use hand_dynamics::{DynamicsData, IntegratorKind, Simulator};
use hand_kinematics::{builtin, forward_kinematics, frame_jacobian};
use nalgebra::{Matrix6xX, Vector3};

/// The steady wall force |F_c| for a push of `push` N into a wall of
/// stiffness `stiffness` (N/m) placed where the fingertip touches at the
/// posture q_d.
fn steady_wall_force(stiffness: f64, push: f64, dt: f64) -> f64 {
    let model = builtin::seed_finger().unwrap();
    let q_contact = [0.05, 0.5, 0.4, 0.3];
    let mut kin = hand_kinematics::Data::new(&model);
    forward_kinematics(&model, &mut kin, &q_contact).unwrap();
    let tip = model.fingers()[0].tip_frame;
    let x_contact = kin.frame_poses[tip].translation.vector;
    // The wall normal: the direction the tip moves when the finger flexes.
    let mut j = Matrix6xX::zeros(model.nq());
    frame_jacobian(&model, &kin, tip, &mut j).unwrap();
    let normal: Vector3<f64> = (j.fixed_rows::<3>(0)
        * nalgebra::DVector::from_column_slice(&[0.0, 1.0, 1.0, 1.0]))
    .fixed_rows::<3>(0)
    .normalize();
    let mut reference = Reference::new(&model);
    reference.q.copy_from_slice(&q_contact);
    reference.tips[0].force = push * normal;
    let n = model.nq();
    let mut control = HybridPostureForce::new(&model, &vec![0.5; n], &vec![0.02; n], true).unwrap();
    let mut data = DynamicsData::new(&model);
    let mut plant = hand_kinematics::Data::new(&model);
    let mut map = TipForceMap::new(&model);
    let damping = 2.0 * (stiffness * 0.01f64).sqrt();
    let mut wall_force = 0.0;
    let mut sim = Simulator::new(model.clone(), IntegratorKind::Rk4, dt).unwrap();
    sim.set_state(&q_contact, &[0.0; 4]).unwrap();
    sim.try_run(1.5, |t, q, qd, tau| {
        control.torque(&model, &mut data, &State::new(t, q, qd), &reference, tau)?;
        forward_kinematics(&model, &mut plant, q)?;
        let jacobian = map.jacobian(&model, &plant, 0)?;
        let x = plant.frame_poses[tip].translation.vector;
        let xd: Vector3<f64> = (jacobian.fixed_rows::<3>(0)
            * nalgebra::DVector::from_column_slice(qd))
        .fixed_rows::<3>(0)
        .into();
        let depth = normal.dot(&(x - x_contact));
        wall_force = if depth > 0.0 {
            (stiffness * depth + damping * normal.dot(&xd)).max(0.0)
        } else {
            0.0
        };
        add_transpose_force(jacobian, &(-wall_force * normal), tau).unwrap();
        Ok::<(), hand_control::ControlError>(())
    })
    .unwrap();
    wall_force
}

#[test]
fn steady_contact_force_equals_the_set_point() {
    let push = 1.5;
    let soft = steady_wall_force(1e4, push, 1e-4);
    let stiff = steady_wall_force(1e5, push, 3e-5);
    let (soft_error, stiff_error) = ((soft - push).abs() / push, (stiff - push).abs() / push);
    assert!(soft_error < 0.02, "1e4 N/m: {soft} N for {push} N");
    assert!(stiff_error < 0.002, "1e5 N/m: {stiff} N for {push} N");
    assert!(
        stiff_error < 0.3 * soft_error,
        "{stiff_error} vs {soft_error}"
    );
}
