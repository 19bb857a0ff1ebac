//! End-to-end tests of the `dexhand` binary: each runs the built command and
//! checks its output against the `hand-kinematics` library.

use std::path::PathBuf;
use std::process::{Command, Output};

use approx::assert_relative_eq;
use hand_kinematics::{builtin, forward_kinematics, frame_jacobian, Data, Model};
use nalgebra::{Matrix6xX, Rotation3, Vector3};
use serde_json::Value;

fn dexhand(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dexhand"))
        .args(args)
        .output()
        .expect("the dexhand binary runs")
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Runs a command that must succeed and returns its standard output.
fn ok(args: &[&str]) -> String {
    let output = dexhand(args);
    assert!(
        output.status.success(),
        "dexhand {args:?} failed: {}",
        stderr(&output)
    );
    stdout(&output)
}

/// Runs a command that must fail cleanly: non-zero exit, no panic, and an
/// `error:` line on stderr that mentions every one of `names`.
fn fails(args: &[&str], names: &[&str]) {
    let output = dexhand(args);
    let err = stderr(&output);
    assert!(!output.status.success(), "dexhand {args:?} succeeded");
    assert!(
        !err.contains("panicked"),
        "dexhand {args:?} panicked: {err}"
    );
    assert!(err.starts_with("error:"), "no error line: {err}");
    for name in names {
        assert!(
            err.contains(name),
            "error of {args:?} does not name `{name}`: {err}"
        );
    }
}

/// A fresh scratch directory under `target/tmp`.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("cli")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

fn csv(q: &[f64]) -> String {
    q.iter()
        .map(|v| format!("{v:.17}"))
        .collect::<Vec<_>>()
        .join(",")
}

/// A posture strictly inside the limits: q_i = lo + (0.2 + 0.6 (i mod 5)/4)(hi − lo).
fn inner_posture(model: &Model) -> Vec<f64> {
    model
        .coordinates()
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let t = 0.2 + 0.6 * ((i % 5) as f64) / 4.0;
            c.limits.lower + t * (c.limits.upper - c.limits.lower)
        })
        .collect()
}

fn vec3(v: &Value) -> Vector3<f64> {
    let a: Vec<f64> = serde_json::from_value(v.clone()).expect("3-vector");
    Vector3::new(a[0], a[1], a[2])
}

#[test]
fn info_lists_every_joint_frame_and_the_mass_of_each_builtin() {
    for (name, _) in builtin::BUILTIN_MODELS {
        let model = builtin::load(name).unwrap();
        let text = ok(&["info", name]);
        assert!(text.starts_with(&format!(
            "model {name}: {} joints, {} coordinates",
            model.nj(),
            model.nq()
        )));
        for joint in model.joints() {
            assert!(text.contains(&joint.name), "{name}: joint {}", joint.name);
        }
        for frame in model.frames() {
            assert!(text.contains(&frame.name), "{name}: frame {}", frame.name);
        }
        for geometry in model.geometries() {
            assert!(
                text.contains(&geometry.name),
                "{name}: geometry {}",
                geometry.name
            );
        }
        let mass =
            model.base_inertia().mass + model.joints().iter().map(|j| j.inertia.mass).sum::<f64>();
        assert!(
            text.contains(&format!("total mass: {mass:.4} kg")),
            "{name}: mass"
        );
        // One "follows" line per mimic joint.
        let followers = model
            .joints()
            .iter()
            .enumerate()
            .filter(|(j, joint)| model.coordinates()[joint.coupling.coordinate].joint != *j)
            .count();
        assert_eq!(text.matches("(follows ").count(), followers, "{name}");
    }
}

#[test]
fn info_shows_the_coupling_of_the_coupled_finger_and_limits_in_degrees() {
    let text = ok(&["info", "seed_finger_coupled"]);
    let j4 = text.lines().find(|l| l.contains(" j4 ")).unwrap();
    assert!(j4.contains("θ = 0.6667·q2 +0.0000 (follows j3)"), "{j4}");
    assert!(j4.contains("60.0] deg"), "{j4}");
}

#[test]
fn fk_json_matches_the_library_forward_kinematics() {
    for name in ["seed_hand", "biomimetic_hand", "seed_finger_coupled"] {
        let model = builtin::load(name).unwrap();
        let q = inner_posture(&model);
        let json: Value = serde_json::from_str(&ok(&[
            "fk",
            name,
            "--json",
            "--all-frames",
            "--q",
            &csv(&q),
        ]))
        .unwrap();
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &q).unwrap();
        let tips = json["fingertips"].as_array().unwrap();
        assert_eq!(tips.len(), model.fingers().len());
        for (tip, finger) in tips.iter().zip(model.fingers()) {
            assert_eq!(tip["finger"], finger.name.as_str());
            let pose = data.frame_poses[finger.tip_frame];
            let p = vec3(&tip["position_mm"]);
            assert_relative_eq!(p, pose.translation.vector * 1e3, epsilon = 1e-9);
            let r = vec3(&tip["rpy_rad"]);
            let rotation = Rotation3::from_euler_angles(r.x, r.y, r.z);
            assert_relative_eq!(
                rotation.matrix(),
                pose.rotation.to_rotation_matrix().matrix(),
                epsilon = 1e-9
            );
            assert_relative_eq!(
                vec3(&tip["rpy_deg"]),
                r.map(f64::to_degrees),
                epsilon = 1e-9
            );
        }
        let frames = json["frames"].as_array().unwrap();
        assert_eq!(frames.len(), model.frames().len());
        for ((record, frame), pose) in frames.iter().zip(model.frames()).zip(&data.frame_poses) {
            assert_eq!(record["frame"], frame.name.as_str());
            assert_relative_eq!(
                vec3(&record["position_mm"]),
                pose.translation.vector * 1e3,
                epsilon = 1e-9
            );
        }
    }
}

#[test]
fn fk_in_degrees_equals_fk_in_radians_and_the_default_is_neutral() {
    let model = builtin::seed_finger().unwrap();
    let q = [0.1f64, 0.5, 0.7, 0.3];
    let deg: Vec<f64> = q.iter().map(|v| v.to_degrees()).collect();
    let a: Value =
        serde_json::from_str(&ok(&["fk", "seed_finger", "--json", "--q", &csv(&q)])).unwrap();
    let b: Value = serde_json::from_str(&ok(&[
        "fk",
        "seed_finger",
        "--json",
        "--deg",
        "--q",
        &csv(&deg),
    ]))
    .unwrap();
    assert_relative_eq!(
        vec3(&a["fingertips"][0]["position_mm"]),
        vec3(&b["fingertips"][0]["position_mm"]),
        epsilon = 1e-9
    );
    // Without --q: the neutral posture q = 0, whose tip follows from the D-H
    // table (a2 + a3, −d4, d1) = (30 + 25, −5, 10) mm.
    let n: Value = serde_json::from_str(&ok(&["fk", "seed_finger", "--json"])).unwrap();
    let neutral = model.neutral();
    assert_eq!(n["q"].as_array().unwrap().len(), neutral.len());
    assert_relative_eq!(
        vec3(&n["fingertips"][0]["position_mm"]),
        Vector3::new(55.0, -5.0, 10.0),
        epsilon = 1e-9
    );
    // The table names the fingertip frame.
    assert!(ok(&["fk", "seed_finger", "--q", "0,0,0,0"]).contains("finger_tip"));
}

#[test]
fn bad_model_and_posture_inputs_fail_with_a_message_naming_the_item() {
    fails(&["info", "no_such_hand"], &["no_such_hand", "seed_hand"]);
    fails(&["info", "missing_file.toml"], &["missing_file.toml"]);
    fails(
        &["fk", "seed_finger", "--q", "0.1,0.2"],
        &["--q", "length 2", "expected 4"],
    );
    fails(
        &["fk", "seed_finger", "--q", "0,NaN,0,0"],
        &["--q", "not finite", "entry 1"],
    );
    fails(
        &["fk", "seed_finger", "--q", "0,abc,0,0"],
        &["--q", "`abc`"],
    );
}
