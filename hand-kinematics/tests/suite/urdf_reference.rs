//! The URDF loader against Pinocchio 4.1 (fixtures written by
//! `scripts/reference/urdf_references.py`): joint names, tree, limits, link
//! poses at seeded random postures and merged body inertias of the real
//! Allegro and LEAP hands; the seed hand's D-H fingertips (textbook product
//! of the hand file's rows) against Pinocchio reading `hand-kinematics/models/seed_hand.urdf`;
//! the coupled seed finger against Pinocchio applying the `<mimic>` itself.

use hand_kinematics::Pose;
use std::path::{Path, PathBuf};

use hand_kinematics::dh_chain_transform;
use hand_kinematics::{builtin, forward_kinematics, Data, FrameKind, Model};
use nalgebra::{Matrix3, Vector3};
use serde_json::Value;

/// Pose tolerance against the fixtures (m and rotation-matrix entries); the
/// agreement measured is ≈ 2e-15.
const POSE_TOL: f64 = 1e-12;

/// `shared/models` beside the repository: the first ancestor of this crate
/// that holds `shared/models` (both /work/<checkout>/.. and CI have it).
fn shared_models() -> PathBuf {
    dexhand_tests::shared_path("models").unwrap_or_else(|e| panic!("{e}"))
}

fn fixture(name: &str) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(format!("{name}_reference.json"));
    let text = std::fs::read_to_string(&path).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

fn vec3(v: &Value) -> Vector3<f64> {
    Vector3::new(f(&v[0]), f(&v[1]), f(&v[2]))
}

fn mat3(v: &Value) -> Matrix3<f64> {
    Matrix3::from_row_iterator((0..9).map(|k| f(&v[k])))
}

/// The posture q (in the model's coordinate order) of a fixture sample.
fn posture(model: &Model, sample: &Value) -> Vec<f64> {
    model
        .coordinates()
        .iter()
        .map(|c| f(&sample["q"][&c.name]))
        .collect()
}

/// Largest deviation of position and rotation of a pose from a fixture frame.
fn pose_error(pose: &Pose, reference: &Value) -> f64 {
    let dp = (pose.translation.vector - vec3(&reference["p"])).amax();
    let dr = (pose.rotation.matrix() - mat3(&reference["R"])).amax();
    dp.max(dr)
}

/// Compares every link frame of every fixture posture; returns the largest
/// error. Frames missing from `model` are allowed only for `allow_missing`.
fn compare_poses(model: &Model, fixture: &Value, allow_missing: &[&str]) -> f64 {
    let mut data = Data::new(model);
    let mut worst: f64 = 0.0;
    let samples = fixture["postures"].as_array().unwrap();
    assert!(!samples.is_empty());
    for sample in samples {
        forward_kinematics(model, &mut data, &posture(model, sample)).unwrap();
        let frames = sample["frames"].as_object().unwrap();
        for (name, reference) in frames {
            match model.frame_index(name) {
                Ok(i) => worst = worst.max(pose_error(&data.frame_poses[i], reference)),
                Err(_) => assert!(allow_missing.contains(&name.as_str()), "no frame {name}"),
            }
        }
    }
    worst
}

/// Compares the body inertias (fixed links merged) with Pinocchio's.
fn compare_inertias(model: &Model, fixture: &Value) -> f64 {
    let mut worst: f64 = 0.0;
    for body in fixture["bodies"].as_array().unwrap() {
        let j = model.joint_index(body["joint"].as_str().unwrap()).unwrap();
        let ours = &model.joints()[j].inertia;
        let mass = f(&body["mass"]);
        assert!((ours.mass - mass).abs() <= 1e-15 * mass.max(1.0), "{body}");
        let dc = (ours.com - vec3(&body["com"])).amax();
        let di = (ours.inertia - mat3(&body["inertia"])).amax();
        worst = worst.max(dc).max(di);
    }
    worst
}

fn check_real_hand(name: &str, file: &str, tips: &[&str]) -> Model {
    let reference = fixture(name);
    let model = Model::from_urdf_file(&shared_models().join(file)).unwrap();
    let joints = reference["joints"].as_array().unwrap();
    assert_eq!((model.nj(), model.nq()), (16, 16));
    assert_eq!(joints.len(), 16);
    for joint in joints {
        let j = model
            .joint_index(joint["name"].as_str().unwrap())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let ours = &model.joints()[j];
        let parent = ours
            .parent
            .map_or("universe", |p| model.joints()[p].name.as_str());
        assert_eq!(
            parent,
            joint["parent"].as_str().unwrap(),
            "{name}: {}",
            ours.name
        );
        let l = &ours.limits;
        assert_eq!(
            [l.lower, l.upper, l.velocity, l.effort],
            [
                f(&joint["lower"]),
                f(&joint["upper"]),
                f(&joint["velocity"]),
                f(&joint["effort"])
            ],
            "{name}: limits of {}",
            ours.name
        );
    }
    let pose_err = compare_poses(&model, &reference, &[]);
    let inertia_err = compare_inertias(&model, &reference);
    println!("{name}: pose error {pose_err:.1e}, inertia/com error {inertia_err:.1e}");
    assert!(pose_err <= POSE_TOL, "{name}: pose error {pose_err}");
    assert!(inertia_err <= 1e-15, "{name}: inertia error {inertia_err}");
    let tip_names: Vec<&str> = model
        .fingers()
        .iter()
        .map(|finger| model.frames()[finger.tip_frame].name.as_str())
        .collect();
    assert_eq!(tip_names, tips, "{name}: fingertips");
    for finger in model.fingers() {
        assert_eq!(model.frames()[finger.tip_frame].kind, FrameKind::Fingertip);
        assert_eq!(finger.joints.len(), 4, "{name}: finger {}", finger.name);
    }
    model
}

#[test]
fn allegro_matches_pinocchio() {
    let model = check_real_hand(
        "allegro",
        "allegro_hand/allegro_hand_right.urdf",
        &[
            "link_3.0_tip",
            "link_7.0_tip",
            "link_11.0_tip",
            "link_15.0_tip",
        ],
    );
    // The tips' OBJ fingertip meshes are loaded as hulls on the distal bodies.
    let hulls = model
        .geometries()
        .iter()
        .filter(|g| matches!(&g.shape, hand_kinematics::Shape::ConvexHull { vertices } if vertices.len() == 701))
        .count();
    assert_eq!(hulls, 4);
}

#[test]
fn leap_matches_pinocchio() {
    let model = check_real_hand(
        "leap",
        "leap_hand/leap_hand_right.urdf",
        &[
            "index_tip_head",
            "middle_tip_head",
            "ring_tip_head",
            "thumb_tip_head",
        ],
    );
    let names: Vec<&str> = model.fingers().iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["index", "middle", "ring", "thumb"]);
}

#[test]
fn seed_hand_dh_fingertips_match_pinocchio_on_the_written_urdf() {
    let reference = fixture("seed_hand");
    let file = builtin::hand_file("seed_hand").unwrap();
    let model = file.to_model().unwrap();
    let mut worst: f64 = 0.0;
    for sample in reference["postures"].as_array().unwrap() {
        for (k, finger) in file.fingers.iter().enumerate() {
            // Textbook product origin · A_1(q_1) ⋯ A_n(q_n) · tip, no tree code.
            let rows = file.dh_rows(k).unwrap();
            let q: Vec<f64> = finger
                .joints
                .iter()
                .map(|row| f(&sample["q"][row.name.as_deref().unwrap()]))
                .collect();
            let tip = file.finger_origin(k).unwrap()
                * dh_chain_transform(file.convention, &rows, &q)
                * file.finger_tip(k).unwrap();
            let pin = &sample["frames"][format!("{}_tip", finger.name)];
            worst = worst.max(pose_error(&tip, pin));
        }
    }
    // And the tree FK of the D-H model at every link frame.
    let tree = compare_poses(&model, &reference, &["palm"]);
    println!("seed_hand: D-H product error {worst:.1e}, tree FK error {tree:.1e}");
    assert!(worst <= POSE_TOL && tree <= POSE_TOL, "{worst} {tree}");
    assert!(compare_inertias(&model, &reference) <= 1e-15);
}

#[test]
fn seed_finger_coupled_urdf_matches_pinocchio_mimic() {
    let reference = fixture("seed_finger_coupled");
    assert_eq!(reference["coordinates"].as_array().unwrap().len(), 3);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/seed_finger_coupled.urdf");
    let model = Model::from_urdf_file(&path).unwrap();
    assert_eq!(model.nq(), 3);
    let err = compare_poses(&model, &reference, &[]);
    println!("seed_finger_coupled: pose error {err:.1e}");
    assert!(err <= POSE_TOL, "{err}");
}
