//! Paper 000's hybrid posture/force law (hand-control's
//! `HybridPostureForce`) in rapier. Against a closed form: a prismatic
//! fingertip whose posture reference sits at the contact presses with the
//! commanded force, up to the posture spring over the penetration of
//! rapier's soft contact, which grows with the force (static equilibrium
//! along the joint, Jᵀ = the joint axis: N = F_d + K_p (q_d − q)),
//! measured by rapier's contact solver. And in
//! the grasp protocol: the hybrid squeeze adds to the PD posture's.

use hand_control::{Controller, HybridPostureForce, Reference, State};
use hand_dynamics::DynamicsData;
use hand_sim::grasp::{run_grasp_trial, GraspConfig, GraspController, GraspPlacement};

use crate::common::{pinch_hand, TIP_RADIUS};
use hand_sim::{builtin_objects, ObjectContacts, SimObject, SimWorld};
use nalgebra::{Isometry3, Vector3};

const STIFFNESS: f64 = 10.0;
const TOUCH: f64 = 5e-4;

/// Mean normal force per fingertip (N) and mean travel q (m) over the last
/// 0.1 s of 0.5 s, two fingertips pressing a 40 mm box from ±x without
/// gravity, each with the hybrid law: posture reference q_d at first touch,
/// tip force `force` (N) towards the box.
fn pinch_force(force: f64) -> (f64, f64) {
    let object: SimObject = "box:x=40mm,y=40mm,z=40mm,m=100g,mu=0.5,e=0"
        .parse()
        .unwrap();
    let reach = 0.02 + TIP_RADIUS + TOUCH;
    let hand = pinch_hand(reach);
    let mut world = SimWorld::new(Vector3::zeros(), 1e-3).unwrap();
    let box_handle = world.add_object(&object, &Isometry3::identity()).unwrap();
    let fingers = world
        .add_hand(&hand, &Isometry3::identity(), &[0.0, 0.0])
        .unwrap();
    let mut law = HybridPostureForce::new(&hand, &[STIFFNESS; 2], &[0.2, 0.2], false).unwrap();
    let mut reference = Reference::hold(&hand, &[TOUCH, TOUCH]).unwrap();
    reference.tips[0].force = Vector3::new(force, 0.0, 0.0);
    reference.tips[1].force = Vector3::new(-force, 0.0, 0.0);
    let mut data = DynamicsData::new(&hand);
    let (mut q, mut qd, mut tau) = (vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]);
    let mut contacts = ObjectContacts::new();
    let (mut sum, mut travel, mut samples) = (0.0, 0.0, 0);
    for k in 0..500 {
        world.hand_state(fingers, &mut q, &mut qd).unwrap();
        let state = State::new(world.time(), &q, &qd);
        law.torque(&hand, &mut data, &state, &reference, &mut tau)
            .unwrap();
        world.set_hand_torques(fingers, &tau).unwrap();
        world.step().unwrap();
        if k >= 400 {
            world.object_contacts(box_handle, &mut contacts);
            sum += contacts.links().iter().map(|l| l.normal_force).sum::<f64>() / 2.0;
            travel += 0.5 * (q[0] + q[1]);
            samples += 1;
        }
    }
    (sum / samples as f64, travel / samples as f64)
}

#[test]
fn a_fingertip_held_at_the_contact_presses_with_the_commanded_force() {
    for force in [0.5, 1.0, 2.0] {
        let (measured, q) = pinch_force(force);
        let expected = force + STIFFNESS * (TOUCH - q);
        eprintln!(
            "F_d = {force} N: contact normal force {measured:.4} N, F_d + K_p (q_d − q) = {expected:.4} N (q − q_d = {:.3} mm)",
            1e3 * (q - TOUCH)
        );
        assert!(
            (measured - expected).abs() < 0.01 * force,
            "F_d = {force} N: rapier's normal force {measured} N, the law's {expected} N"
        );
        assert!((measured - force).abs() < 0.03 * force);
    }
}

/// Total normal force (N) of the fingers on the object at the end of the hold.
fn squeeze_after_hold(controller: GraspController, target_force: f64) -> (f64, usize, bool) {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("plastic-cylinder").unwrap();
    let placement = GraspPlacement::new(&model, &object).unwrap();
    let config = {
        let mut c = GraspConfig::default();
        c.controller = controller;
        c.target_force = target_force;
        c.push_duration = 0.3;
        c
    };
    let outcome = run_grasp_trial(&model, &object, &placement, &config).unwrap();
    let end_of_hold = config.close_duration + config.hold_duration;
    let sample = outcome
        .samples
        .iter()
        .rfind(|s| s.time <= end_of_hold + 1e-9)
        .unwrap();
    let touching = sample.finger_forces.iter().filter(|f| **f > 0.01).count();
    (sample.finger_forces.iter().sum(), touching, outcome.held)
}

#[test]
fn the_hybrid_squeeze_adds_to_the_posture_s_and_holds_the_cylinder() {
    let (pd, _, pd_held) = squeeze_after_hold(GraspController::Pd, 1.0);
    let force = 2.0;
    let (hybrid, touching, held) = squeeze_after_hold(GraspController::Hybrid, force);
    eprintln!(
        "fingers' normal force at the end of the hold: PD {pd:.3} N, hybrid (F_d = {force} N, {touching} fingers) {hybrid:.3} N"
    );
    assert!(pd_held && held, "both laws hold the cylinder");
    assert!(touching >= 3);
    // Each touching finger adds up to F_d at its tip; where the cylinder
    // wedges against the proximal links the added normal force differs,
    // but at least half of it shows.
    assert!(
        hybrid - pd > 0.5 * touching as f64 * force,
        "the hybrid squeeze adds {} N over PD",
        hybrid - pd
    );
}
