//! The committed `hand-kinematics/models/seed_*.urdf` files are exactly what the URDF writer
//! produces from the built-in D-H models now, and they load back with their
//! mimic coupling.
//!
//! Regenerate them after a deliberate change with
//! `DEXHAND_WRITE_URDF=1 cargo test -p hand-kinematics --test suite urdf_seed_files`.

use std::path::PathBuf;

use approx::assert_relative_eq;
use hand_kinematics::{builtin, forward_kinematics, Data, Model};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn model_file(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("models")
        .join(format!("{name}.urdf"))
}

#[test]
fn committed_seed_urdfs_equal_the_writer_output() {
    let regenerate = std::env::var_os("DEXHAND_WRITE_URDF").is_some();
    for name in ["seed_finger", "seed_finger_coupled", "seed_hand"] {
        let text = builtin::by_name(name).unwrap().to_urdf_string().unwrap();
        let path = model_file(name);
        if regenerate {
            std::fs::write(&path, &text).unwrap();
        }
        let committed =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            committed == text,
            "{} is stale: rerun with DEXHAND_WRITE_URDF=1",
            path.display()
        );
    }
}

#[test]
fn seed_finger_coupled_keeps_its_mimic_through_urdf() {
    let model = Model::from_urdf_file(&model_file("seed_finger_coupled")).unwrap();
    let dh = builtin::seed_finger_coupled().unwrap();
    assert_eq!((model.nj(), model.nq()), (4, 3));
    let j3 = model.joint_index("j3").unwrap();
    let j4 = model.joint_index("j4").unwrap();
    let c4 = model.joints()[j4].coupling;
    assert_eq!(c4.coordinate, model.joints()[j3].coupling.coordinate);
    assert_eq!(c4.offset, 0.0);
    assert_relative_eq!(c4.ratio, 2.0 / 3.0, epsilon = 1e-16);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (mut data, mut dh_data) = (Data::new(&model), Data::new(&dh));
    for _ in 0..16 {
        let q = dh.random_configuration(&mut rng);
        forward_kinematics(&model, &mut data, q.as_slice()).unwrap();
        forward_kinematics(&dh, &mut dh_data, q.as_slice()).unwrap();
        // θ4 = (2/3) θ3 in the loaded model.
        assert_relative_eq!(
            data.joint_positions[j4],
            data.joint_positions[j3] * 2.0 / 3.0,
            epsilon = 1e-15
        );
        let tip = model.frame_index("finger_tip").unwrap();
        let dh_tip = dh.frame_index("finger_tip").unwrap();
        assert_relative_eq!(
            data.frame_poses[tip].to_homogeneous(),
            dh_data.frame_poses[dh_tip].to_homogeneous(),
            epsilon = 1e-14
        );
    }
    assert_eq!(model.fingers().len(), 1);
    assert_eq!(model.fingers()[0].name, "finger");
}

#[test]
fn builtin_load_reads_urdf_paths() {
    let path = model_file("seed_hand");
    let model = builtin::load(path.to_str().unwrap()).unwrap();
    assert_eq!((model.nj(), model.nq(), model.fingers().len()), (20, 20, 5));
    let names: Vec<&str> = model.fingers().iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["thumb", "index", "middle", "ring", "little"]);
}
