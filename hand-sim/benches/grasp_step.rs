//! One 1 ms step of a hand holding an object, contacts active: the
//! 20-joint seed hand holding the rubber ball, and Allegro holding the
//! plastic cylinder (the scene `bench/grasp_step.sh` also times in MuJoCo).
//! Each trial first closes and holds for 1 s; a timed step is the law's
//! torques, rapier's step and the contact report.

use criterion::{criterion_group, criterion_main, Criterion};
use hand_sim::grasp::{GraspConfig, GraspPlacement};
use hand_sim::{builtin_objects, GraspTrial};
use nalgebra::Vector3;

fn holding(model: &hand_kinematics::Model, object: &str) -> GraspTrial {
    let object = builtin_objects::by_name(object).expect("a built-in object");
    let placement = GraspPlacement::new(model, &object).expect("a placement");
    let mut trial =
        GraspTrial::new(model, &object, &placement, &GraspConfig::default()).expect("a trial");
    for _ in 0..1000 {
        trial.step(&Vector3::zeros()).expect("a stable step");
    }
    assert!(
        trial.contacts().fingers_touching() >= 2,
        "the hand holds it"
    );
    trial
}

fn bench(c: &mut Criterion) {
    let seed = hand_kinematics::builtin::seed_hand().expect("the seed hand");
    let mut trial = holding(&seed, "rubber-ball");
    c.bench_function("grasp_step/seed_hand+rubber-ball", |b| {
        b.iter(|| trial.step(&Vector3::zeros()).expect("a stable step"))
    });
    if let Ok(path) = dexhand_tests::shared_path("models/allegro_hand/allegro_hand_right.urdf") {
        let allegro =
            hand_kinematics::builtin::load(path.to_str().expect("a UTF-8 path")).expect("Allegro");
        let mut trial = holding(&allegro, "plastic-cylinder");
        c.bench_function("grasp_step/allegro+plastic-cylinder", |b| {
            b.iter(|| trial.step(&Vector3::zeros()).expect("a stable step"))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
