//! The grasp protocol on the seed hand.

use hand_sim::grasp::{run_grasp, GraspConfig, GraspPlacement};
use hand_sim::builtin_objects;

#[test]
fn seed_hand_grasps() {
    let model = hand_kinematics::builtin::load(&std::env::var("MODEL").unwrap_or("seed_hand".into())).unwrap();
    for name in builtin_objects::NAMES {
        let object = builtin_objects::by_name(name).unwrap();
        let placement = GraspPlacement::new(&model, &object).unwrap();
        let t0 = std::time::Instant::now();
        let outcome = run_grasp(&model, &object, &placement, &GraspConfig::default());
        match outcome {
            Ok(o) => {
                let last = o.samples.last().unwrap();
                eprintln!("{name}: held {} disp {:.4} rot {:.2} pen {:.4} failed {:?} status {:?} forces {:?} palm {:.3} ({:.2?}) pose {:?} normal {:?}", o.held, o.displacement, o.rotation_deg, o.max_penetration, o.failed_push, last.status, last.finger_forces, last.palm_force, t0.elapsed(), placement.object_pose.translation.vector.as_slice(), placement.normal.as_slice());
                let hold = o.samples.iter().find(|s| s.time > 0.99).unwrap();
                eprintln!("   at end of hold: status {:?} forces {:?} palm {:.3} pos {:?}", hold.status, hold.finger_forces, hold.palm_force, hold.object_position);
            }
            Err(e) => eprintln!("{name}: error {e}"),
        }
    }
}
