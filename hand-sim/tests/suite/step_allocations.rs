//! Allocations of a held grasp step: hand-sim's contact report (the
//! links' wrenches and the exact deepest penetration) allocates nothing
//! once its buffers have grown; rapier's part allocates
//! at every step (its multibodies rebuild their mass matrices' LU
//! factorisations, among others), which the test measures and prints.

use dexhand_tests::allocation_count;
use hand_sim::grasp::{GraspConfig, GraspPlacement};
use hand_sim::{builtin_objects, GraspTrial, ObjectContacts};
use nalgebra::Vector3;

/// Steps measured after the close and hold.
const MEASURED: usize = 200;

/// Holds `object` with `model` for 1 s, then returns the allocations of
/// the contact report and of the whole step, summed over
/// [`MEASURED`] steps.
fn step_allocations(model: &hand_kinematics::Model, object: &str) -> (usize, usize) {
    let object = builtin_objects::by_name(object).unwrap();
    let placement = GraspPlacement::new(model, &object).unwrap();
    let mut trial = GraspTrial::new(model, &object, &placement, &GraspConfig::default()).unwrap();
    for _ in 0..1000 {
        trial.step(&Vector3::zeros()).unwrap();
    }
    assert!(
        trial.contacts().fingers_touching() >= 2,
        "the hand holds it"
    );
    let mut contacts = ObjectContacts::new();
    // First calls grow the report's buffers.
    trial.world().object_contacts(trial.object(), &mut contacts);
    let (mut own, mut whole) = (0, 0);
    for _ in 0..MEASURED {
        let before = allocation_count();
        trial.step(&Vector3::zeros()).unwrap();
        whole += allocation_count() - before;
        let before = allocation_count();
        trial.world().object_contacts(trial.object(), &mut contacts);
        own += allocation_count() - before;
        assert_eq!(
            contacts.max_penetration(),
            trial.contacts().max_penetration()
        );
    }
    (own, whole)
}

#[test]
fn the_contact_report_of_a_held_step_allocates_nothing() {
    let mut scenes = vec![
        (
            hand_kinematics::builtin::seed_hand().unwrap(),
            "rubber-ball",
        ),
        (
            hand_kinematics::builtin::modular_hand().unwrap(),
            "plastic-cylinder",
        ),
    ];
    if let Ok(path) = dexhand_tests::shared_path("models/allegro_hand/allegro_hand_right.urdf") {
        let allegro = hand_kinematics::builtin::load(path.to_str().unwrap()).unwrap();
        scenes.push((allegro, "plastic-cylinder"));
    }
    for (model, object) in &scenes {
        let (own, whole) = step_allocations(model, object);
        eprintln!(
            "{} + {object}: contact report {own} allocations in {MEASURED} steps, the whole step {:.1} per step",
            model.name,
            whole as f64 / MEASURED as f64
        );
        assert_eq!(own, 0, "{} + {object}: {own} allocations", model.name);
    }
}
