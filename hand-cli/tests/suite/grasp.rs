//! `dexhand grasp` and `dexhand grasp-bench`: the JSON, PNG and trajectory
//! they write, and errors naming the item.

use crate::common::{fails, ok, scratch};
use serde_json::Value;

#[test]
fn a_grasp_writes_its_outcome_plot_and_trajectory() {
    let dir = scratch("grasp");
    let (png, run) = (dir.join("grasp.png"), dir.join("run.json"));
    let text = ok(&[
        "grasp",
        "modular_hand",
        "--object",
        "cylinder:r=20mm,h=60mm,m=50g,mu=0.5",
        "--duration",
        "0.5",
        "--json",
        "--png",
        png.to_str().unwrap(),
        "--out",
        run.to_str().unwrap(),
    ]);
    let outcome: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        outcome["held"],
        Value::Bool(true),
        "{}",
        outcome["failed_push"]
    );
    assert_eq!(outcome["fingers"].as_array().unwrap().len(), 5);
    let samples = outcome["samples"].as_array().unwrap();
    // Samples every 10 ms over 0.5 s close + 0.5 s hold + 6 × 0.5 s pushes.
    assert_eq!(samples.len(), 401);
    assert_eq!(samples[0]["status"], "none");
    assert_eq!(samples[400]["status"], "several-fingers");
    let forces = samples[400]["finger_forces"].as_array().unwrap();
    assert!(forces.iter().filter(|f| f.as_f64().unwrap() > 0.1).count() >= 3);

    let full: Value = serde_json::from_str(&std::fs::read_to_string(&run).unwrap()).unwrap();
    let every_step = full["samples"].as_array().unwrap();
    assert_eq!(every_step.len(), 4000);
    assert_eq!(every_step[1]["q"].as_array().unwrap().len(), 11);
    assert!(every_step.iter().all(|s| s["object_position"]
        .as_array()
        .unwrap()
        .iter()
        .all(|v| v.is_f64())));

    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let width = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let height = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!((width, height), (1400, 900));
}

#[test]
fn the_summary_names_the_fingers_and_the_outcome() {
    let text = ok(&[
        "grasp",
        "modular_hand",
        "--object",
        "rubber-ball",
        "--duration",
        "0.2",
    ]);
    assert!(text.contains("modular_hand grasping rubber-ball"), "{text}");
    assert!(text.contains("thumb") && text.contains("palm"), "{text}");
}

#[test]
fn grasp_bench_reports_a_rate_beside_the_papers() {
    let text = ok(&[
        "grasp-bench",
        "modular_hand",
        "--trials",
        "2",
        "--objects",
        "rubber-ball,box:x=40mm,y=40mm,z=40mm,m=0.1",
        "--duration",
        "0.2",
        "--json",
    ]);
    let rows: Value = serde_json::from_str(&text).unwrap();
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0]["object"], "rubber-ball");
    assert_eq!(rows[0]["paper_rate"].as_f64(), Some(0.95));
    assert_eq!(rows[1]["paper_rate"], Value::Null);
    for row in rows {
        let (held, trials) = (
            row["held"].as_u64().unwrap(),
            row["trials"].as_u64().unwrap(),
        );
        assert_eq!(trials, 2);
        assert_eq!(row["rate"].as_f64().unwrap(), held as f64 / 2.0);
    }
}

#[test]
fn hybrid_squeezes_harder_than_pd_and_holds_the_cylinder() {
    let run = |controller: &str| -> Value {
        let text = ok(&[
            "grasp",
            "modular_hand",
            "--object",
            "plastic-cylinder",
            "--controller",
            controller,
            "--target-force",
            "2",
            "--duration",
            "0.2",
            "--json",
        ]);
        serde_json::from_str(&text).unwrap()
    };
    let (pd, hybrid) = (run("pd"), run("hybrid"));
    assert_eq!(hybrid["controller"], "hybrid");
    assert_eq!(
        hybrid["held"],
        Value::Bool(true),
        "{}",
        hybrid["failed_push"]
    );
    // At the end of the hold (0.5 s close + 0.5 s hold, a sample every 10 ms).
    let squeeze = |o: &Value| -> f64 {
        o["samples"][99]["finger_forces"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f.as_f64().unwrap())
            .sum()
    };
    assert!(
        squeeze(&hybrid) > squeeze(&pd) + 2.0,
        "hybrid {} N, pd {} N",
        squeeze(&hybrid),
        squeeze(&pd)
    );
}

#[test]
fn current_feedback_closes_detects_contact_and_holds_the_cylinder() {
    let text = ok(&[
        "grasp",
        "modular_hand",
        "--object",
        "plastic-cylinder",
        "--controller",
        "current-feedback",
        "--target-force",
        "1.5",
        "--duration",
        "0.3",
        "--json",
    ]);
    let outcome: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(outcome["controller"], "current-feedback");
    assert_eq!(
        outcome["held"],
        Value::Bool(true),
        "{}",
        outcome["failed_push"]
    );
    let samples = outcome["samples"].as_array().unwrap();
    // 1.5 s close (the motors' default) + 0.5 s hold + 6 × 0.3 s pushes.
    assert_eq!(samples.len(), 381);
    // The fingers are open and touch nothing at first, and squeeze the
    // cylinder with several fingers at the end of the hold.
    assert_eq!(samples[0]["status"], "none");
    assert_eq!(samples[199]["status"], "several-fingers");
    let text = ok(&[
        "grasp-bench",
        "modular_hand",
        "--controller",
        "current-feedback",
        "--trials",
        "1",
        "--objects",
        "plastic-cylinder",
        "--duration",
        "0.2",
    ]);
    assert!(text.contains("modular_hand (current-feedback)"), "{text}");
    assert!(text.contains("plastic-cylinder"), "{text}");
}

#[test]
fn a_mesh_object_from_an_obj_file_is_grasped() {
    let dir = scratch("grasp_mesh");
    let path = dir.join("block.obj");
    // A 30 × 30 × 30 mm cube, faces counter-clockwise seen from outside.
    let mut text = String::new();
    for k in 0..8 {
        let c = |bit: usize| 0.03 * ((k >> bit) & 1) as f64;
        text += &format!("v {} {} {}\n", c(0), c(1), c(2));
    }
    text += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    std::fs::write(&path, text).unwrap();
    let spec = format!("mesh:{},m=80g,mu=0.6", path.display());
    let (run, page) = (dir.join("mesh.json"), dir.join("mesh.html"));
    let text = ok(&[
        "grasp",
        "modular_hand",
        "--object",
        &spec,
        "--duration",
        "0.2",
        "--json",
        "--out",
        run.to_str().unwrap(),
        "--record-every",
        "50",
    ]);
    let outcome: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(outcome["object"], Value::String(spec.clone()));
    let last = outcome["samples"].as_array().unwrap().last().unwrap();
    assert_eq!(
        last["status"], "several-fingers",
        "{}",
        outcome["failed_push"]
    );
    // The 3D view draws each convex part of the decomposition as a hull.
    ok(&[
        "view",
        "modular_hand",
        "--grasp",
        run.to_str().unwrap(),
        "-o",
        page.to_str().unwrap(),
    ]);
    let recorded: Value = serde_json::from_str(&std::fs::read_to_string(&run).unwrap()).unwrap();
    let parts = recorded["object_parts"].as_array().unwrap().len();
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(parts >= 1);
    assert_eq!(html.matches(r#"{"kind":"mesh""#).count(), parts);
    // One triangle encloses nothing even as a hull; an open tetrahedron
    // (three faces) loads as its hull, except under --strict-meshes.
    std::fs::write(&path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    fails(
        &["grasp", "modular_hand", "--object", &spec],
        &["block.obj", "no volume"],
    );
    std::fs::write(
        &path,
        "v 0 0 0\nv 0.03 0 0\nv 0 0.03 0\nv 0 0 0.03\nf 1 3 2\nf 1 2 4\nf 1 4 3\n",
    )
    .unwrap();
    fails(
        &[
            "grasp",
            "modular_hand",
            "--object",
            &spec,
            "--strict-meshes",
        ],
        &["block.obj", "not closed"],
    );
}

#[test]
fn bad_grasps_fail_naming_the_item() {
    for force in ["0", "-2", "NaN"] {
        fails(
            &[
                "grasp",
                "modular_hand",
                "--object",
                "rubber-ball",
                "--controller",
                "current-feedback",
                "--target-force",
                force,
            ],
            &["target force"],
        );
    }
    for force in ["0", "100"] {
        fails(
            &[
                "grasp-bench",
                "modular_hand",
                "--controller",
                "current-feedback",
                "--target-force",
                force,
                "--trials",
                "1",
            ],
            &[if force == "0" {
                "target force"
            } else {
                "current-feedback finger `thumb`"
            }],
        );
    }
    let grasp = |object: &'static str| ["grasp", "modular_hand", "--object", object];
    fails(&grasp("sphere:r=0,m=10g"), &["radius"]);
    fails(&grasp("sphere:r=20mm,m=-1"), &["mass"]);
    fails(&grasp("pyramid:h=20mm"), &["pyramid"]);
    fails(
        &[
            "grasp",
            "modular_hand",
            "--object",
            "rubber-ball",
            "--controller",
            "squeeze",
        ],
        &["`squeeze`", "pd, current-feedback, hybrid"],
    );
    fails(
        &[
            "grasp",
            "modular_hand",
            "--object",
            "rubber-ball",
            "--dt",
            "0",
        ],
        &["time step"],
    );
    fails(
        &["grasp-bench", "modular_hand", "--trials", "0"],
        &["--trials"],
    );
}
