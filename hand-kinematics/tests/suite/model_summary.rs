//! The model summary of `dexhand info` against the model it describes.

use hand_kinematics::{builtin, total_mass, JointTable, ModelSummary};

#[test]
fn the_summary_lists_every_part_of_the_model() {
    for name in ["seed_hand", "seed_finger_coupled", "modular_hand"] {
        let model = builtin::by_name(name).unwrap();
        let text = ModelSummary(&model).to_string();
        let header = format!(
            "model {}: {} joints, {} coordinates, {} frames, {} fingers",
            model.name,
            model.nj(),
            model.nq(),
            model.frames().len(),
            model.fingers().len()
        );
        assert!(text.starts_with(&header), "{name}: {text}");
        for joint in model.joints() {
            assert!(text.contains(&joint.name), "{name}: joint {}", joint.name);
        }
        for frame in model.frames() {
            assert!(text.contains(&frame.name), "{name}: frame {}", frame.name);
        }
        // One table line per joint; a follower names its leader.
        let table = JointTable(&model).to_string();
        assert_eq!(table.lines().count(), model.nj() + 1, "{name}");
        let followers = model.joints().len() - model.nq();
        assert_eq!(table.matches("(follows ").count(), followers, "{name}");
        assert!(text.contains(&table), "{name}");
        // The printed mass is the base's plus every link's.
        let mass: f64 =
            model.base_inertia().mass + model.joints().iter().map(|j| j.inertia.mass).sum::<f64>();
        assert!((total_mass(&model) - mass).abs() <= 1e-15 * mass.max(1.0));
        assert!(
            text.contains(&format!("total mass: {:.4} kg", mass)),
            "{name}"
        );
    }
}
