//! `--tip FINGER=FRAME`, estimated tips in `info`, mesh warnings on standard
//! error and `--strict-meshes`, across the commands that load a model.

use crate::common::{dexhand, fails, ok, scratch, stderr};
use hand_kinematics::{forward_kinematics, frame_jacobian, Data, Model};
use nalgebra::{Matrix6xX, Vector3};
use serde_json::Value;

/// A one-finger URDF without tip link whose distal link has a box (tip
/// estimated at its far end) and a missing STL mesh.
fn write_hand(name: &str) -> std::path::PathBuf {
    let dir = scratch(name);
    let path = dir.join("hand.urdf");
    std::fs::write(
        &path,
        "<robot name=\"t\"><link name=\"palm\"/><link name=\"p1\"/>\
         <link name=\"distal\"><collision><origin xyz=\"0 0 0.02\"/>\
           <geometry><box size=\"0.01 0.01 0.04\"/></geometry></collision>\
           <collision><geometry><mesh filename=\"meshes/gone.stl\"/></geometry></collision></link>\
         <joint name=\"j1\" type=\"revolute\"><parent link=\"palm\"/><child link=\"p1\"/>\
           <origin xyz=\"0 0 0.05\"/><axis xyz=\"0 1 0\"/>\
           <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\
         <joint name=\"j2\" type=\"revolute\"><parent link=\"p1\"/><child link=\"distal\"/>\
           <origin xyz=\"0 0 0.04\"/><axis xyz=\"0 1 0\"/>\
           <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>",
    )
    .unwrap();
    path
}

#[test]
fn info_marks_estimated_tips_and_warns_about_missing_meshes() {
    let path = write_hand("cli_tips_info");
    let path = path.to_str().unwrap();
    let output = dexhand(&["info", path]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(text.contains("distal_tip (estimated)"), "{text}");
    let err = stderr(&output);
    assert!(
        err.starts_with("warning:") && err.contains("gone.stl") && err.contains("`distal`"),
        "{err}"
    );
    fails(&["info", path, "--strict-meshes"], &["gone.stl"]);
    // --tip names a frame; the estimated mark goes.
    let text = ok(&["info", path, "--tip", "distal=p1"]);
    assert!(
        text.contains("tip p1") && !text.contains("(estimated)"),
        "{text}"
    );
    fails(
        &["info", path, "--tip", "distal"],
        &["--tip", "FINGER=FRAME"],
    );
    // (after the mesh warning, the error line)
    let output = dexhand(&["info", path, "--tip", "thumb=p1"]);
    let err = stderr(&output);
    assert!(!output.status.success());
    assert!(
        err.lines()
            .any(|l| l.starts_with("error:") && l.contains("--tip") && l.contains("`thumb`")),
        "{err}"
    );
}

/// `eval --tip` keys the Jacobian by the new tip frame, and it is that
/// frame's Jacobian; `fk --tip` prints that frame's position.
#[test]
fn eval_and_fk_follow_the_tip_override() {
    let path = write_hand("cli_tips_eval");
    let dir = path.parent().unwrap().to_path_buf();
    let states = dir.join("states.json");
    let q = [0.3, -0.4];
    std::fs::write(&states, serde_json::json!([{ "q": q }]).to_string()).unwrap();
    let text = ok(&[
        "eval",
        path.to_str().unwrap(),
        "--states",
        states.to_str().unwrap(),
        "--tip",
        "distal_tip=p1",
    ]);
    let out: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(out["fingers"][0]["name"], "distal");
    assert_eq!(out["fingers"][0]["tip_frame"], "p1");
    let state = &out["states"][0];
    let keys: Vec<&String> = state["fingertip_jacobians"]
        .as_object()
        .unwrap()
        .keys()
        .collect();
    assert_eq!(keys, ["p1"]);
    let mut model = Model::from_urdf_file(&path).unwrap();
    model
        .set_fingertip("distal", "p1", Vector3::zeros())
        .unwrap();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q).unwrap();
    let mut j = Matrix6xX::zeros(model.nq());
    frame_jacobian(&model, &data, model.frame_index("p1").unwrap(), &mut j).unwrap();
    let rows = state["fingertip_jacobians"]["p1"].as_array().unwrap();
    for (r, row) in rows.iter().enumerate() {
        for (c, value) in row.as_array().unwrap().iter().enumerate() {
            assert!((value.as_f64().unwrap() - j[(r, c)]).abs() < 1e-12);
        }
    }
    // The second column is zero: j2 does not move p1.
    assert!(j.column(1).norm() == 0.0 && j.column(0).norm() > 0.0);
    let fk: Value = serde_json::from_str(&ok(&[
        "fk",
        path.to_str().unwrap(),
        "--q",
        "0.3,-0.4",
        "--json",
        "--tip",
        "distal=p1",
    ]))
    .unwrap();
    let p = &fk["fingertips"][0]["position_mm"];
    let expected = data.frame_poses[model.frame_index("p1").unwrap()]
        .translation
        .vector
        * 1e3;
    for k in 0..3 {
        assert!((p[k].as_f64().unwrap() - expected[k]).abs() < 1e-9, "{fk}");
    }
}

/// `fmu build --tip` packages the overridden tip: the FMU's fingertip
/// outputs are those of the new tip frame.
#[test]
fn fmu_build_packages_the_tip_override() {
    let path = write_hand("cli_tips_fmu");
    let fmu = path.parent().unwrap().join("tip.fmu");
    ok(&[
        "fmu",
        "build",
        path.to_str().unwrap(),
        "--tip",
        "distal=p1",
        "-o",
        fmu.to_str().unwrap(),
    ]);
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
    let mut json = String::new();
    std::io::Read::read_to_string(&mut zip.by_name("resources/model.json").unwrap(), &mut json)
        .unwrap();
    let package = hand_fmu::Package::from_json(&json, "model.json").unwrap();
    let model = &package.model;
    assert_eq!(
        model.fingers()[0].tip_frame,
        model.frame_index("p1").unwrap()
    );
}

/// Allegro's URDF loads with one `warning:` naming the links whose
/// inertias break the triangle inequality; `--strict-inertias` refuses it
/// naming a link.
#[test]
fn inertias_no_rigid_body_has_warn_and_strict_inertias_refuse_them() {
    let allegro = dexhand_tests::shared_path("models/allegro_hand/allegro_hand_right.urdf")
        .unwrap_or_else(|e| panic!("{e}"));
    let allegro = allegro.to_str().unwrap();
    let output = dexhand(&["info", allegro]);
    assert!(output.status.success(), "{}", stderr(&output));
    let err = stderr(&output);
    assert!(
        err.lines().filter(|l| l.starts_with("warning:")).count() == 1
            && err.contains("triangle inequality")
            && err.contains("`link_1.0`"),
        "{err}"
    );
    fails(
        &["info", allegro, "--strict-inertias"],
        &["triangle inequality", "link `link_1.0`"],
    );
}
