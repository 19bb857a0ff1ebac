//! `dexhand view` and `collide --view`: the page of every test model, the
//! run of `dexhand simulate` from its JSON and its CSV, clean failures on
//! bad input. (The pages themselves are rendered by the browser tests of
//! hand-view/web.)

use crate::common;

use crate::common::{fails, ok, scratch};
use serde_json::Value;

/// The scene JSON embedded in a page.
fn scene_of(page: &str) -> Value {
    let start = page
        .find(r#"<script type="application/json" id="dexhand-scene">"#)
        .unwrap();
    let body = &page[start..];
    let body = &body[body.find('>').unwrap() + 1..body.find("</script>").unwrap()];
    serde_json::from_str(&body.replace("<\\/", "</")).unwrap()
}

fn view(args: &[&str], dir: &std::path::Path, name: &str) -> Value {
    let path = dir.join(name);
    let mut all = vec!["view"];
    all.extend_from_slice(args);
    all.extend(["-o", path.to_str().unwrap()]);
    ok(&all);
    scene_of(&std::fs::read_to_string(path).unwrap())
}

#[test]
fn every_test_model_gets_a_page_with_its_tree_and_geometry() {
    let dir = scratch("models");
    for entry in dexhand_tests::TEST_MODELS {
        let source = dexhand_tests::model_source(entry).unwrap();
        let model = hand_kinematics::builtin::load(&source).unwrap();
        let scene = view(&[&source], &dir, "page.html");
        let tree = &scene["tree"];
        assert_eq!(
            tree["bodies"].as_array().unwrap().len(),
            model.nj() + 1,
            "{entry}"
        );
        assert_eq!(
            tree["coordinates"].as_array().unwrap().len(),
            model.nq(),
            "{entry}"
        );
        assert_eq!(
            tree["frames"].as_array().unwrap().len(),
            model.frames().len(),
            "{entry}"
        );
        assert_eq!(
            scene["geometries"].as_array().unwrap().len(),
            model.geometries().len(),
            "{entry}"
        );
        assert_eq!(
            scene["fingers"].as_array().unwrap().len(),
            model.fingers().len(),
            "{entry}"
        );
        assert!(scene["motion"].is_null(), "{entry}");
    }
}

/// A one-joint URDF in `dir` whose palm has a box visual 50 mm along x and
/// a sphere collision at the origin, and whose tip has an OBJ visual.
fn urdf_with_visuals(dir: &std::path::Path) -> std::path::PathBuf {
    std::fs::write(
        dir.join("tip.obj"),
        "v 0 0 0\nv 0.01 0 0\nv 0 0.01 0\nv 0 0 0.01\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
    )
    .unwrap();
    let urdf = dir.join("visual_hand.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="visual_hand">
          <link name="palm">
            <visual><origin xyz="0.05 0 0"/><geometry><box size="0.03 0.03 0.03"/></geometry></visual>
            <collision><geometry><sphere radius="0.01"/></geometry></collision>
          </link>
          <link name="tip"><visual><origin xyz="0 0 0.02"/><geometry><mesh filename="tip.obj"/></geometry></visual></link>
          <joint name="j" type="revolute"><parent link="palm"/><child link="tip"/><origin xyz="0 0 0.02"/>
            <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
        </robot>"#,
    )
    .unwrap();
    urdf
}

#[test]
fn a_urdf_s_visuals_are_drawn_and_missing_ones_leave_the_collision_geometry() {
    let dir = scratch("visuals");
    let urdf = urdf_with_visuals(&dir);
    let scene = view(&[urdf.to_str().unwrap()], &dir, "v.html");
    let visuals = scene["visuals"].as_array().unwrap();
    assert_eq!(visuals.len(), 2);
    assert_eq!(
        (
            visuals[0]["body"].as_u64(),
            visuals[0]["placement"][3].as_f64()
        ),
        (Some(0), Some(0.05))
    );
    assert_eq!(visuals[1]["body"].as_u64(), Some(1));
    assert_eq!(
        visuals[1]["shape"]["triangles"].as_array().unwrap().len(),
        12
    );
    let allegro = dexhand_tests::model_source("allegro_hand/allegro_hand_right.urdf").unwrap();
    let page = dir.join("a.html");
    let output = common::dexhand(&["view", &allegro, "-o", page.to_str().unwrap()]);
    assert!(output.status.success());
    let warning = common::stderr(&output);
    assert!(
        warning.contains("21 of the 21 visuals") && warning.contains("base_link.obj"),
        "{warning}"
    );
    let scene = scene_of(&std::fs::read_to_string(page).unwrap());
    assert!(scene["visuals"].as_array().unwrap().is_empty());
}

#[test]
fn a_run_reads_the_same_from_json_and_csv_and_ends_at_its_last_posture() {
    let dir = scratch("run");
    let (json, csv) = (dir.join("run.json"), dir.join("run.csv"));
    ok(&[
        "simulate",
        "seed_hand",
        "--duration",
        "0.2",
        "--target",
        "0,0.6,0.4,0.3,0,0.8,0.6,0.4,0,0.8,0.6,0.4,0,0.8,0.6,0.4,0,0.8,0.6,0.4",
        "--kp",
        "0.5",
        "--kd",
        "0.01",
        "--json",
        json.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let from_json = view(
        &[
            "seed_hand",
            "--run",
            json.to_str().unwrap(),
            "--max-samples",
            "50",
        ],
        &dir,
        "j.html",
    );
    let from_csv = view(
        &[
            "seed_hand",
            "--run",
            csv.to_str().unwrap(),
            "--max-samples",
            "50",
        ],
        &dir,
        "c.html",
    );
    assert_eq!(from_json, from_csv);
    let run =
        hand_dynamics::Trajectory::from_json(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let motion = &from_json["motion"];
    let last: Vec<f64> = serde_json::from_value(motion["q"][49].clone()).unwrap();
    assert_eq!(last, run.q[run.len() - 1]);
    assert_eq!(
        motion["time"][49].as_f64().unwrap(),
        run.time[run.len() - 1]
    );
    let plotted = view(
        &[
            "seed_hand",
            "--run",
            json.to_str().unwrap(),
            "--plot",
            "index_j2,thumb_j1",
        ],
        &dir,
        "p.html",
    );
    assert_eq!(plotted["motion"]["plotted"], serde_json::json!([5, 0]));
}

#[test]
fn collide_view_shows_the_closest_pairs_and_colours_a_touched_object() {
    let dir = scratch("collide");
    let page = dir.join("v.html");
    // The index tip of seed_hand at neutral is at (x, y, z) mm; a ball on it.
    let fk: Value = serde_json::from_str(&ok(&["fk", "seed_hand", "--json"])).unwrap();
    let tip = &fk["fingertips"][1]["position_mm"];
    let ball = format!(
        "sphere:r=4mm,px={}mm,py={}mm,pz={}mm",
        tip[0], tip[1], tip[2]
    );
    ok(&[
        "collide",
        "seed_hand",
        "--top",
        "4",
        "--object",
        &ball,
        "--view",
        page.to_str().unwrap(),
    ]);
    let scene = scene_of(&std::fs::read_to_string(page).unwrap());
    assert_eq!(scene["witness_pairs"].as_array().unwrap().len(), 4);
    assert_eq!(
        scene["objects"][0]["contacts"][0]["fingers"],
        serde_json::json!(["index"])
    );
}

#[test]
fn bad_view_input_fails_naming_the_item() {
    let dir = scratch("bad");
    let out = dir.join("v.html");
    let out = out.to_str().unwrap();
    let other = dir.join("finger.json");
    ok(&[
        "simulate",
        "seed_finger",
        "--duration",
        "0.01",
        "--json",
        other.to_str().unwrap(),
    ]);
    fails(
        &[
            "view",
            "seed_hand",
            "--run",
            other.to_str().unwrap(),
            "-o",
            out,
        ],
        &["finger.json", "coordinates"],
    );
    fails(
        &["view", "seed_hand", "--run", "no_such_run.csv", "-o", out],
        &["no_such_run.csv"],
    );
    let broken = dir.join("broken.csv");
    std::fs::write(&broken, "time,q_a\n0,1\n").unwrap();
    fails(
        &[
            "view",
            "seed_finger",
            "--run",
            broken.to_str().unwrap(),
            "-o",
            out,
        ],
        &["broken.csv", "line 1"],
    );
    fails(
        &[
            "view",
            "seed_finger",
            "--run",
            other.to_str().unwrap(),
            "--plot",
            "nope",
            "-o",
            out,
        ],
        &["--plot", "nope"],
    );
    fails(
        &[
            "view",
            "seed_finger",
            "--inline-js",
            "--three-dir",
            "no_such_dir",
            "-o",
            out,
        ],
        &["no_such_dir", "npm ci"],
    );
    fails(
        &["view", "seed_finger", "--object", "cone:0,0,0,1", "-o", out],
        &["--object", "cone"],
    );
}

/// The 3 × 4 [R p] rows of a position and a unit quaternion (w, x, y, z).
fn pose_rows(position: &Value, wxyz: &Value) -> [f64; 12] {
    let p: [f64; 3] = serde_json::from_value(position.clone()).unwrap();
    let [w, x, y, z]: [f64; 4] = serde_json::from_value(wxyz.clone()).unwrap();
    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
    let r = q.to_rotation_matrix();
    std::array::from_fn(|k| {
        let (i, j) = (k / 4, k % 4);
        if j == 3 {
            p[i]
        } else {
            r[(i, j)]
        }
    })
}

fn close(a: &Value, b: &[f64; 12], tolerance: f64) -> bool {
    let a: Vec<f64> = serde_json::from_value(a.clone()).unwrap();
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < tolerance)
}

#[test]
fn a_grasp_plays_at_the_palm_pose_with_the_recorded_object_and_contacts() {
    let dir = scratch("grasp_view");
    let run = dir.join("grasp.json");
    let allegro = dexhand_tests::model_source("allegro_hand/allegro_hand_right.urdf").unwrap();
    ok(&[
        "grasp",
        &allegro,
        "--object",
        "cup",
        "--duration",
        "0.05",
        "--out",
        run.to_str().unwrap(),
        "--record-every",
        "4",
    ]);
    let outcome: Value = serde_json::from_str(&std::fs::read_to_string(&run).unwrap()).unwrap();
    let samples = outcome["samples"].as_array().unwrap();
    // 0.5 s close + 0.5 s hold + 6 × 0.05 s pushes at 1 ms: every 4th of
    // the 1300 steps and the last.
    assert_eq!(samples.len(), 326);
    let scene = view(
        &[
            &allegro,
            "--grasp",
            run.to_str().unwrap(),
            "--max-samples",
            "100",
        ],
        &dir,
        "grasp.html",
    );
    let motion = &scene["motion"];
    assert_eq!(motion["time"].as_array().unwrap().len(), 100);
    let palm = pose_rows(&outcome["palm_position"], &outcome["palm_orientation"]);
    assert!((palm[0] - 1.0).abs() > 0.1, "the Allegro palm is turned");
    let object = &scene["objects"][0];
    // The cup: a base cylinder and its staves, each part placed as recorded.
    let parts = object["parts"].as_array().unwrap();
    assert_eq!(
        parts.len(),
        outcome["object_parts"].as_array().unwrap().len()
    );
    assert_eq!(parts[0]["shape"]["kind"], "cylinder");
    assert_eq!(parts[1]["shape"]["kind"], "box");
    let staves = &outcome["object_parts"][3];
    assert!(close(
        &parts[3]["placement"],
        &pose_rows(&staves["position"], &staves["orientation"]),
        1e-15
    ));
    for k in 0..100 {
        let time = motion["time"][k].as_f64().unwrap();
        let sample = samples
            .iter()
            .find(|s| s["time"].as_f64().unwrap() == time)
            .unwrap();
        assert!(
            close(&motion["body_poses"][k][0], &palm, 1e-15),
            "sample {k}"
        );
        assert_eq!(motion["q"][k], sample["q"]);
        let recorded = pose_rows(&sample["object_position"], &sample["object_orientation"]);
        assert!(close(&object["poses"][k], &recorded, 1e-15), "sample {k}");
        let contacts = sample["contacts"].as_array().unwrap();
        let shown = &object["contacts"][k];
        assert_eq!(shown["points"].as_array().unwrap().len(), contacts.len());
        for (force, contact) in shown["forces"].as_array().unwrap().iter().zip(contacts) {
            assert_eq!(force, &contact["force"]);
        }
        let fingers = shown["fingers"].as_array().unwrap().len();
        let status = ["none", "one-finger", "several-fingers"][fingers.min(2)];
        assert_eq!(sample["status"], status, "sample {k}");
    }
    assert_eq!(scene["gravity"], outcome["gravity"]);
    assert_eq!(
        object["contacts"][99]["fingers"].as_array().unwrap().len() >= 2,
        samples[325]["status"] == "several-fingers"
    );
}

#[test]
fn a_bad_grasp_file_fails_naming_the_item() {
    let dir = scratch("grasp_view_bad");
    let run = dir.join("grasp.json");
    ok(&[
        "grasp",
        "modular_hand",
        "--object",
        "plastic-cylinder",
        "--duration",
        "0.02",
        "--out",
        run.to_str().unwrap(),
        "--record-every",
        "20",
    ]);
    let out = dir.join("v.html");
    let (run, out) = (run.to_str().unwrap(), out.to_str().unwrap());
    fails(
        &["view", "seed_hand", "--grasp", run, "-o", out],
        &["grasp.json", "modular_hand", "seed_hand"],
    );
    fails(
        &[
            "view",
            "modular_hand",
            "--grasp",
            run,
            "--q",
            "0",
            "-o",
            out,
        ],
        &["--q"],
    );
    let tampered = dir.join("tampered.json");
    let view_fails = |text: &str, expected: &[&str]| {
        std::fs::write(&tampered, text).unwrap();
        let path = tampered.to_str().unwrap();
        fails(
            &["view", "modular_hand", "--grasp", path, "-o", out],
            expected,
        );
    };
    let mut outcome: Value = serde_json::from_str(&std::fs::read_to_string(run).unwrap()).unwrap();
    let last = outcome["samples"].as_array().unwrap().len() - 1;
    outcome["samples"][last]["status"] = "none".into();
    let sample = format!("sample {last}");
    view_fails(&outcome.to_string(), &["--grasp", &sample, "status"]);
    outcome["samples"][last]["object_orientation"] = serde_json::json!([2.0, 0.0, 0.0, 0.0]);
    view_fails(&outcome.to_string(), &["unit length"]);
    view_fails(
        "{\"model\": \"modular_hand\"}",
        &["tampered.json", "missing field"],
    );
    fails(
        &[
            "grasp",
            "modular_hand",
            "--object",
            "plastic-cylinder",
            "--out",
            out,
            "--record-every",
            "0",
        ],
        &["record_every"],
    );
}

#[test]
fn a_copy_of_the_binary_alone_inlines_the_pinned_three_js() {
    // dexhand copied into an empty directory, its temp folder empty too and
    // no node_modules anywhere it could look (as after `cargo install`):
    // `--inline-js` takes the three.js files built into it.
    use base64::Engine;
    let dir = scratch("alone_inline_js");
    let alone = dir.join("dexhand");
    std::fs::copy(env!("CARGO_BIN_EXE_dexhand"), &alone).unwrap();
    let temp = dir.join("tmp");
    std::fs::create_dir_all(&temp).unwrap();
    let output = std::process::Command::new(&alone)
        .args(["view", "seed_finger", "--inline-js", "-o", "page.html"])
        .current_dir(&dir)
        .env("TMPDIR", &temp)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let page = std::fs::read_to_string(dir.join("page.html")).unwrap();
    let start = page.find(r#"<script type="importmap">"#).unwrap() + 25;
    let end = start + page[start..].find("</script>").unwrap();
    let map: Value = serde_json::from_str(&page[start..end]).unwrap();
    assert!(map.get("integrity").is_none(), "no CDN import: {map}");
    for file in hand_view::three_js::THREE_FILES {
        let url = map["imports"][file.specifier].as_str().unwrap();
        let encoded = url
            .strip_prefix("data:text/javascript;base64,")
            .unwrap_or_else(|| panic!("{} is not inlined: {url:.80}", file.specifier));
        let bytes = base64::engine::general_purpose::STANDARD
            .decode(encoded)
            .unwrap();
        // The pinned subresource-integrity hash of three.js 0.170.0.
        assert_eq!(
            hand_view::three_js::integrity_of(&bytes),
            file.integrity,
            "{}",
            file.path
        );
    }
}
