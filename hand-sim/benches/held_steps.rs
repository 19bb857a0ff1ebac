//! `held_steps N`: Allegro closes on the plastic cylinder and holds it for
//! 1 s (the scene of the `grasp_step` bench), then takes N more 1 ms steps
//! and prints their mean wall time. `bench/grasp_step_instructions.sh`
//! runs it under callgrind for N and for 0 steps: the difference over N
//! is the instructions of one held step, a figure the machine's load does
//! not move.

use hand_sim::grasp::{GraspConfig, GraspPlacement};
use hand_sim::{builtin_objects, GraspTrial};
use nalgebra::Vector3;

fn main() {
    let steps: usize = match std::env::args().nth(1).map(|a| a.parse()) {
        None => 0,
        Some(Ok(n)) => n,
        Some(Err(e)) => panic!("usage: held_steps N (a step count): {e}"),
    };
    let path = dexhand_tests::shared_path("models/allegro_hand/allegro_hand_right.urdf")
        .expect("the shared Allegro model");
    let model =
        hand_kinematics::builtin::load(path.to_str().expect("a UTF-8 path")).expect("Allegro");
    let object = builtin_objects::by_name("plastic-cylinder").expect("a built-in object");
    let placement = GraspPlacement::new(&model, &object).expect("a placement");
    let mut trial =
        GraspTrial::new(&model, &object, &placement, &GraspConfig::default()).expect("a trial");
    for _ in 0..1000 {
        trial.step(&Vector3::zeros()).expect("a stable step");
    }
    assert!(
        trial.contacts().fingers_touching() >= 2,
        "the hand holds it"
    );
    let start = std::time::Instant::now();
    for _ in 0..steps {
        trial.step(&Vector3::zeros()).expect("a stable step");
    }
    let per_step = start.elapsed().as_secs_f64() / steps.max(1) as f64;
    println!("{steps} held steps: {:.1} us/step wall", per_step * 1e6);
}
