//! The grasp protocol and the grasp world's checks: physics one can write
//! down (a box on the palm carries m g; an object pushed up by 10 m g with
//! no squeeze leaves the palm), the hold of paper 003's modular hand on its
//! cylinder, and errors that name the item.

use hand_sim::grasp::{run_grasp_trial, GraspConfig, GraspPlacement};
use hand_sim::{builtin_objects, ContactStatus, ObjectContacts, SimError, SimObject, SimWorld};
use nalgebra::{Isometry3, Vector3};

const G: f64 = 9.81;

#[test]
fn a_box_resting_on_the_palm_carries_its_weight() {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    let object: SimObject = "box:x=40mm,y=40mm,z=20mm,m=150g".parse().unwrap();
    let placement = GraspPlacement::new(&model, &object).unwrap();
    let palm = placement.palm_pose(&Vector3::new(0.0, 0.0, -G));
    let mut world = SimWorld::new(Vector3::new(0.0, 0.0, -G), 1e-3).unwrap();
    // On the palm's centre, clear of the fingers.
    let top = palm * Isometry3::translation(0.0, 0.0, 0.012 + 0.010 + 1e-4);
    let handle = world.add_object(&object, &top).unwrap();
    let hand = world.add_hand(&model, &palm, &placement.open).unwrap();
    let mut contacts = ObjectContacts::new();
    let tau = vec![0.0; model.nq()];
    for _ in 0..500 {
        world.set_hand_torques(hand, &tau).unwrap();
        world.step().unwrap();
    }
    world.object_contacts(handle, &mut contacts);
    let palm_force: Vector3<f64> = contacts
        .links()
        .iter()
        .filter(|l| l.part.joint.is_none())
        .map(|l| l.force)
        .sum();
    let weight = object.mass() * G;
    eprintln!("palm force {palm_force:?} N, m g = {weight} N");
    assert!(
        (palm_force.z - weight).abs() < 0.01 * weight,
        "{palm_force:?}"
    );
    assert_eq!(
        contacts.status(),
        ContactStatus::None,
        "no finger touches it"
    );
}

#[test]
fn the_modular_hand_holds_its_cylinder_with_several_fingers() {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("plastic-cylinder").unwrap();
    let placement = GraspPlacement::new(&model, &object).unwrap();
    let outcome = run_grasp_trial(&model, &object, &placement, &GraspConfig::default()).unwrap();
    let last = outcome.samples.last().unwrap();
    eprintln!(
        "held {} displacement {:.2} mm rotation {:.2}° penetration {:.2} mm finger forces {:?} N",
        outcome.held,
        outcome.displacement * 1e3,
        outcome.rotation_deg,
        outcome.max_penetration * 1e3,
        last.finger_forces
    );
    assert!(outcome.held, "{:?}", outcome.failed_push);
    assert_eq!(last.status, ContactStatus::SeveralFingers);
    assert!(last.finger_forces.iter().filter(|&&f| f > 0.1).count() >= 3);
    // The status goes from white to green while closing.
    assert_eq!(outcome.samples[0].status, ContactStatus::None);
    // Every sample's contact forces are finite.
    assert!(outcome
        .samples
        .iter()
        .all(|s| s.finger_forces.iter().all(|f| f.is_finite())));
}

#[test]
fn without_squeeze_an_upward_push_of_ten_m_g_lifts_the_object_off() {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("rubber-ball").unwrap();
    let placement = GraspPlacement::new(&model, &object).unwrap();
    let config = {
        let mut c = GraspConfig::default();
        c.stiffness = 1e-9;
        c.damping = 1e-9;
        c
    };
    let outcome = run_grasp_trial(&model, &object, &placement, &config).unwrap();
    assert!(!outcome.held);
    // The ±x, ±y pushes roll it away first, or the +z push lifts it.
    assert!(outcome.failed_push.is_some());
    assert!(outcome.displacement >= 0.05);
}

#[test]
fn bad_grasps_are_errors_naming_the_item() {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("rubber-ball").unwrap();
    let mut placement = GraspPlacement::new(&model, &object).unwrap();
    // Into the palm: no shift clears it.
    placement.object_pose = Isometry3::translation(0.0, 0.0, 0.0);
    let err = run_grasp_trial(&model, &object, &placement, &GraspConfig::default()).unwrap_err();
    assert!(
        matches!(err, SimError::InvalidGrasp { .. })
            && err.to_string().contains("interpenetrates link `palm`"),
        "{err}"
    );
    let placement = GraspPlacement::new(&model, &object).unwrap();
    for config in [
        {
            let mut c = GraspConfig::default();
            c.dt = 0.0;
            c
        },
        {
            let mut c = GraspConfig::default();
            c.push_duration = f64::NAN;
            c
        },
        {
            let mut c = GraspConfig::default();
            c.record_every = 0;
            c
        },
    ] {
        let err = run_grasp_trial(&model, &object, &placement, &config).unwrap_err();
        assert!(err.to_string().starts_with("grasp: "), "{err}");
    }
    assert!("squeeze"
        .parse::<hand_sim::grasp::GraspController>()
        .unwrap_err()
        .to_string()
        .contains("`squeeze`"));
}

#[test]
fn a_blow_up_stops_with_the_time_and_the_body() {
    let mut world = SimWorld::new(Vector3::new(0.0, 0.0, -1e5), 1e-3).unwrap();
    let ball = builtin_objects::by_name("rubber-ball").unwrap();
    world.add_object(&ball, &Isometry3::identity()).unwrap();
    let err = loop {
        if let Err(e) = world.step() {
            break e;
        }
    };
    let text = err.to_string();
    assert!(matches!(err, SimError::BlewUp { .. }), "{text}");
    assert!(
        text.contains("object `rubber-ball`") && text.contains("t = 0.00"),
        "{text}"
    );
}
