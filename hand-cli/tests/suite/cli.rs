//! End-to-end tests of the `dexhand` binary: each runs the built command and
//! checks its output against the `hand-kinematics` library.

use crate::common;

use crate::common::{fails, ok, scratch};
use std::path::PathBuf;

use approx::assert_relative_eq;
use hand_kinematics::{
    builtin, finger_dexterity, forward_kinematics, frame_jacobian, Data, JacobianPart, Model,
};
use nalgebra::{DMatrix, Matrix6xX, Rotation3, Vector3};
use serde_json::Value;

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
                &pose.to_homogeneous().fixed_view::<3, 3>(0, 0).into_owned(),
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

/// Parses a JSON matrix given as a list of rows.
fn rows(v: &Value) -> Vec<Vec<f64>> {
    serde_json::from_value(v.clone()).expect("list of rows")
}

#[test]
fn eval_writes_frames_jacobians_and_dexterity_per_state_equal_to_the_library() {
    let dir = scratch("eval");
    let model = builtin::biomimetic_hand().unwrap();
    let nq = model.nq();
    let q0 = model.neutral().as_slice().to_vec();
    let q1 = inner_posture(&model);
    let states = serde_json::json!([
        {"q": q0},
        {"q": q1, "qd": vec![0.1; nq], "qdd": vec![0.0; nq], "tau": vec![0.0; nq]},
    ]);
    let states_path = dir.join("states.json");
    std::fs::write(&states_path, states.to_string()).unwrap();
    let out_path = dir.join("out.json");
    ok(&[
        "eval",
        "biomimetic_hand",
        "--states",
        states_path.to_str().unwrap(),
        "-o",
        out_path.to_str().unwrap(),
    ]);
    let out: Value = serde_json::from_str(&std::fs::read_to_string(&out_path).unwrap()).unwrap();
    // Each finger once, with the tip frame its results are keyed by.
    let fingers = out["fingers"].as_array().unwrap();
    assert_eq!(fingers.len(), model.fingers().len());
    for (listed, finger) in fingers.iter().zip(model.fingers()) {
        assert_eq!(listed["name"], finger.name.as_str());
        assert_eq!(
            listed["tip_frame"],
            model.frames()[finger.tip_frame].name.as_str()
        );
        assert_eq!(listed["tip_estimated"], false);
    }
    let out = out["states"].as_array().unwrap();
    assert_eq!(out.len(), 2);
    let mut data = Data::new(&model);
    let mut jacobian = Matrix6xX::zeros(nq);
    for (state, q) in out.iter().zip([&q0, &q1]) {
        forward_kinematics(&model, &mut data, q).unwrap();
        let frames = state["frames"].as_object().unwrap();
        assert_eq!(frames.len(), model.frames().len());
        for (frame, pose) in model.frames().iter().zip(&data.frame_poses) {
            let m = rows(&frames[&frame.name]);
            assert_eq!((m.len(), m[0].len()), (4, 4), "{}", frame.name);
            let h = pose.to_homogeneous();
            for (i, row) in m.iter().enumerate() {
                for (j, value) in row.iter().enumerate() {
                    assert_relative_eq!(*value, h[(i, j)], epsilon = 1e-12);
                }
            }
        }
        let jacobians = state["fingertip_jacobians"].as_object().unwrap();
        assert_eq!(jacobians.len(), model.fingers().len());
        for finger in model.fingers() {
            frame_jacobian(&model, &data, finger.tip_frame, &mut jacobian).unwrap();
            let tip = &model.frames()[finger.tip_frame].name;
            let m = rows(&jacobians[tip]);
            assert_eq!(m.len(), 6);
            for (i, row) in m.iter().enumerate() {
                assert_eq!(row.len(), nq);
                for (j, value) in row.iter().enumerate() {
                    assert_relative_eq!(*value, jacobian[(i, j)], epsilon = 1e-12);
                }
            }
        }
        let dexterity = state["dexterity"].as_object().unwrap();
        assert_eq!(dexterity.len(), model.fingers().len());
        for (f, finger) in model.fingers().iter().enumerate() {
            let tip = &model.frames()[finger.tip_frame].name;
            let got = &dexterity[tip];
            let eta = got["inverse_condition"].as_f64().unwrap();
            let w = got["manipulability"].as_f64().unwrap();
            // The library's measure...
            let expected = finger_dexterity(&model, &data, f, JacobianPart::Translational).unwrap();
            assert_relative_eq!(eta, expected.inverse_condition, epsilon = 1e-12);
            assert_relative_eq!(w, expected.manipulability, epsilon = 1e-15);
            // ...and the singular values of the printed Jacobian's linear
            // rows on the finger's own columns.
            let m = rows(&jacobians[tip]);
            let j = DMatrix::from_fn(3, finger.coordinates.len(), |r, c| {
                m[r][finger.coordinates[c]]
            });
            let sv = j.singular_values();
            assert_relative_eq!(eta, sv.min() / sv.max(), epsilon = 1e-9);
            assert_relative_eq!(w, sv.iter().product::<f64>(), epsilon = 1e-15);
        }
    }
    // Without -o the same document goes to standard output.
    let printed: Value = serde_json::from_str(&ok(&[
        "eval",
        "biomimetic_hand",
        "--states",
        states_path.to_str().unwrap(),
    ]))
    .unwrap();
    assert_eq!(printed["states"].as_array().unwrap().len(), 2);
}

#[test]
fn bad_states_files_fail_with_a_message_naming_the_file_or_state() {
    let dir = scratch("eval_bad");
    let write = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    let missing = dir.join("missing.json");
    fails(
        &["eval", "seed_finger", "--states", missing.to_str().unwrap()],
        &["states file", "missing.json"],
    );
    let malformed = write("malformed.json", "[{\"q\": [0, 0, 0, 0]");
    fails(
        &["eval", "seed_finger", "--states", &malformed],
        &["cannot parse states file", "malformed.json", "line 1"],
    );
    let object = write("object.json", "{\"q\": [0, 0, 0, 0]}");
    fails(
        &["eval", "seed_finger", "--states", &object],
        &["object.json", "expected a sequence"],
    );
    let good = write("good.json", "[{\"q\": [0, 0, 0, 0]}]");
    let unwritable = dir.join("no_such_dir").join("out.json");
    fails(
        &[
            "eval",
            "seed_finger",
            "--states",
            &good,
            "-o",
            unwritable.to_str().unwrap(),
        ],
        &["output file", "no_such_dir"],
    );
    let not_a_number = write("nan.json", "[{\"q\": [0, NaN, 0, 0]}]");
    fails(
        &["eval", "seed_finger", "--states", &not_a_number],
        &["nan.json"],
    );
    let short = write("short.json", "[{\"q\": [0, 0, 0, 0]}, {\"q\": [0, 0]}]");
    fails(
        &["eval", "seed_finger", "--states", &short],
        &["state 1", "q has length 2, expected 4"],
    );
    let bad_qd = write("qd.json", "[{\"q\": [0, 0, 0, 0], \"qd\": [1]}]");
    fails(
        &["eval", "seed_finger", "--states", &bad_qd],
        &["state 0", "qd has length 1"],
    );
    fails(
        &["eval", "nowhere_hand", "--states", &short],
        &["nowhere_hand"],
    );
}

fn collide_json(args: &[&str]) -> Value {
    let mut all = vec!["collide"];
    all.extend_from_slice(args);
    all.push("--json");
    serde_json::from_str(&ok(&all)).unwrap()
}

#[test]
fn collide_finds_crossed_fingers_with_consistent_witness_points() {
    // Index abducted −20° towards the middle finger, middle +20° towards the
    // index: their proximal phalanges cross.
    let mut q = vec![0.0; 20];
    q[4] = -20.0;
    q[8] = 20.0;
    let report = collide_json(&["seed_hand", "--deg", "--q", &csv(&q), "--top", "400"]);
    assert_eq!(report["collision"], true);
    assert_eq!(report["tolerance_mm"], 0.5);
    let colliding = report["colliding"].as_array().unwrap();
    let crossed = colliding
        .iter()
        .find(|p| p["first_finger"] == "index" && p["second_finger"] == "middle")
        .expect("an index–middle pair collides");
    let d = crossed["distance_mm"].as_f64().unwrap();
    assert!(d < 0.0, "the phalanges overlap: d = {d}");
    for p in colliding {
        let d = p["distance_mm"].as_f64().unwrap();
        assert!(d < 0.5);
        let gap = (vec3(&p["witness_second_mm"]) - vec3(&p["witness_first_mm"])).norm();
        assert_relative_eq!(gap, d.abs(), epsilon = 1e-6);
    }
    // The closest list is sorted and starts with the minimum distance.
    let closest: Vec<f64> = report["closest"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["distance_mm"].as_f64().unwrap())
        .collect();
    assert!(closest.windows(2).all(|w| w[0] <= w[1]));
    assert_eq!(closest[0], report["min_distance_mm"].as_f64().unwrap());
    assert_eq!(
        closest.len(),
        report["self_pairs_checked"].as_u64().unwrap() as usize
    );
    // The text report says so and names the pair.
    let text = ok(&["collide", "seed_hand", "--deg", "--q", &csv(&q)]);
    assert!(text.contains("result: COLLISION"), "{text}");
    assert!(text.contains("witness points"), "{text}");
}

#[test]
fn collide_reports_no_collision_at_neutral_and_honours_tolerance_and_objects() {
    for name in ["modular_hand", "seed_finger", "seed_finger_coupled"] {
        let report = collide_json(&[name]);
        assert_eq!(report["collision"], false, "{name}");
        assert!(report["colliding"].as_array().unwrap().is_empty());
        assert!(report["min_distance_mm"].as_f64().unwrap() >= 0.5, "{name}");
        assert!(ok(&["collide", name]).contains("result: no collision"));
    }
    // modular_hand's closest pair at neutral is 5.5 mm apart: a 6 mm
    // tolerance turns it into a collision.
    let min = collide_json(&["modular_hand"])["min_distance_mm"]
        .as_f64()
        .unwrap();
    assert!(min < 6.0);
    assert_eq!(
        collide_json(&["modular_hand", "--tolerance-mm", "6"])["collision"],
        true
    );
    // A 5 mm ball on the index fingertip touches the index finger only.
    let model = builtin::modular_hand().unwrap();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, model.neutral().as_slice()).unwrap();
    let index = model.fingers().iter().find(|f| f.name == "index").unwrap();
    let tip = data.frame_poses[index.tip_frame].translation.vector * 1e3;
    let ball = format!("sphere:r=5mm,px={}mm,py={}mm,pz={}mm", tip.x, tip.y, tip.z);
    let report = collide_json(&[
        "modular_hand",
        "--object",
        &ball,
        "--object",
        "box:x=20mm,y=20mm,z=20mm,px=0.5",
    ]);
    assert_eq!(report["object_pairs_checked"], 2 * model.geometries().len());
    let colliding = report["colliding"].as_array().unwrap();
    assert!(!colliding.is_empty());
    for p in colliding {
        assert_eq!(p["second"], "sphere1");
        assert_eq!(p["first_finger"], "index");
    }
    // The older millimetre form gives the same report, with a warning
    // naming the form to write instead.
    let old_ball = format!("sphere:{},{},{},5", tip.x, tip.y, tip.z);
    let output = common::dexhand(&[
        "collide",
        "modular_hand",
        "--object",
        &old_ball,
        "--object",
        "box:500,0,0,10,10,10",
        "--json",
    ]);
    assert!(output.status.success());
    let warning = common::stderr(&output);
    assert!(
        warning.contains("deprecated") && warning.contains("box:x=20mm,y=20mm,z=20mm,px=500mm"),
        "{warning}"
    );
    let old_report: Value = serde_json::from_str(&common::stdout(&output)).unwrap();
    assert_eq!(old_report["colliding"], report["colliding"]);
}

#[test]
fn bad_collide_arguments_fail_with_a_message_naming_the_item() {
    fails(
        &["collide", "seed_hand", "--object", "cube:1,2,3,4"],
        &["--object", "cube"],
    );
    fails(
        &[
            "collide",
            "seed_hand",
            "--object",
            "sphere:r=5mm,px=2 inches",
        ],
        &["--object", "px=2 inches", "not a number"],
    );
    fails(
        &["collide", "seed_hand", "--object", "cylinder:r=5mm"],
        &["--object", "needs `h`"],
    );
    fails(
        &["collide", "seed_hand", "--object", "sphere:1,2,3"],
        &["--object", "4 numbers"],
    );
    fails(
        &["collide", "seed_hand", "--object", "sphere:1,2,3,-4"],
        &["--object", "positive"],
    );
    fails(
        &["collide", "seed_hand", "--tolerance-mm", "-1"],
        &["--tolerance-mm"],
    );
    fails(
        &["collide", "seed_hand", "--ignore-pair", "palm,ghost"],
        &["ghost"],
    );
    fails(
        &["collide", "seed_hand", "--q", "0,0"],
        &["--q", "expected 20"],
    );
}

/// Checks the PNG signature and returns the IHDR width and height.
fn png_size(path: &std::path::Path) -> (u32, u32) {
    let bytes = std::fs::read(path).expect("the PNG exists");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |k: usize| u32::from_be_bytes([bytes[k], bytes[k + 1], bytes[k + 2], bytes[k + 3]]);
    // A plot with text and thousands of points is far from a blank image.
    assert!(bytes.len() > 50_000, "PNG of {} bytes", bytes.len());
    (be(16), be(20))
}

#[test]
fn workspace_writes_a_png_and_summarises_every_finger() {
    let dir = scratch("workspace");
    let png = dir.join("ws.png");
    let text = ok(&[
        "workspace",
        "biomimetic_hand",
        "--out",
        png.to_str().unwrap(),
        "--samples",
        "500",
        "--seed",
        "7",
    ]);
    assert_eq!(png_size(&png), (1800, 720));
    let model = builtin::biomimetic_hand().unwrap();
    for finger in model.fingers() {
        let line = text
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{} ", finger.name)))
            .unwrap_or_else(|| panic!("no line for {}: {text}", finger.name));
        assert!(line.contains(" 500 "), "{line}");
    }
    // Same seed, same summary; another seed, another sample.
    let again = ok(&[
        "workspace",
        "biomimetic_hand",
        "--out",
        png.to_str().unwrap(),
        "--samples",
        "500",
        "--seed",
        "7",
    ]);
    assert_eq!(text, again);
    let other = ok(&[
        "workspace",
        "biomimetic_hand",
        "--out",
        png.to_str().unwrap(),
        "--samples",
        "500",
        "--seed",
        "8",
    ]);
    assert_ne!(text, other);
    fails(
        &[
            "workspace",
            "seed_hand",
            "--out",
            png.to_str().unwrap(),
            "--samples",
            "0",
        ],
        &["--samples"],
    );
    let nowhere = dir.join("no_such_dir").join("ws.png");
    fails(
        &[
            "workspace",
            "seed_hand",
            "--out",
            nowhere.to_str().unwrap(),
            "--samples",
            "10",
        ],
        &["no_such_dir"],
    );
}

#[test]
fn demo_runs_and_writes_its_workspace_png_fmus_and_views() {
    let dir = scratch("demo").join("out");
    let text = ok(&[
        "demo",
        "--out-dir",
        dir.to_str().unwrap(),
        "--samples",
        "400",
    ]);
    assert_eq!(png_size(&dir.join("seed_hand_workspace.png")), (1800, 720));
    let view = std::fs::read_to_string(dir.join("seed_hand_view.html")).unwrap();
    assert!(
        view.contains("https://cdn.jsdelivr.net/npm/three@"),
        "the demo's view loads three.js from its CDN"
    );
    for fmu in ["seed_finger_pd.fmu", "seed_hand_pd.fmu"] {
        let bytes = std::fs::read(dir.join(fmu)).unwrap();
        assert_eq!(&bytes[..4], b"PK\x03\x04", "{fmu} is not a zip archive");
        assert!(
            text.contains(&format!("{fmu}\n")),
            "demo output lacks {fmu}"
        );
    }
    for needle in [
        "dexhand demo: seed_hand",
        "thumb_j1",
        "fingertip poses, open posture",
        "fingertip poses, half-closed posture",
        "fingertip poses, pinch posture",
        "thumb and index tips driven by IK",
        "== dexterity",
        "== workspace",
        "result: no collision",
        "result: COLLISION",
        "FMI 2.0 co-simulation, controller Pd",
        "modular_hand grasping plastic-cylinder (pd",
    ] {
        assert!(text.contains(needle), "demo output lacks `{needle}`");
    }
    // The grasp holds through the pushes, and its view embeds the recording.
    let grasp: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("modular_hand_grasp.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(grasp["held"], true);
    let page = std::fs::read_to_string(dir.join("modular_hand_grasp_view.html")).unwrap();
    assert!(page.contains("\"name\":\"plastic-cylinder\""));
}

/// `shared/models` beside the repository (the first ancestor that has it).
fn shared_models() -> PathBuf {
    dexhand_tests::shared_path("models").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn urdf_models_load_from_a_path_and_match_the_library() {
    // The repository's URDF of the seed hand puts the tips where the D-H
    // hand file does.
    let urdf =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../hand-kinematics/models/seed_hand.urdf");
    let urdf = urdf.to_str().unwrap();
    assert!(ok(&["info", urdf]).contains("20 joints"));
    let model = builtin::seed_hand().unwrap();
    let q = csv(&inner_posture(&model));
    let from_urdf: Value = serde_json::from_str(&ok(&["fk", urdf, "--json", "--q", &q])).unwrap();
    let from_toml: Value =
        serde_json::from_str(&ok(&["fk", "seed_hand", "--json", "--q", &q])).unwrap();
    for (a, b) in from_urdf["fingertips"]
        .as_array()
        .unwrap()
        .iter()
        .zip(from_toml["fingertips"].as_array().unwrap())
    {
        assert_eq!(a["finger"], b["finger"]);
        assert_relative_eq!(
            vec3(&a["position_mm"]),
            vec3(&b["position_mm"]),
            epsilon = 1e-9
        );
    }
    // A real hand: Allegro (mesh collision hulls), fk equals the library's.
    let allegro = shared_models().join("allegro_hand/allegro_hand_right.urdf");
    let model = Model::from_urdf_file(&allegro).unwrap();
    let allegro = allegro.to_str().unwrap();
    let q = inner_posture(&model);
    let json: Value =
        serde_json::from_str(&ok(&["fk", allegro, "--json", "--q", &csv(&q)])).unwrap();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q).unwrap();
    for (tip, finger) in json["fingertips"]
        .as_array()
        .unwrap()
        .iter()
        .zip(model.fingers())
    {
        assert_relative_eq!(
            vec3(&tip["position_mm"]),
            data.frame_poses[finger.tip_frame].translation.vector * 1e3,
            epsilon = 1e-9
        );
    }
    assert!(ok(&["collide", allegro]).contains("result:"));
    fails(
        &["info", "no_such_dir/hand.urdf"],
        &["no_such_dir/hand.urdf"],
    );
}
