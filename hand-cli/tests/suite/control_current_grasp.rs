//! End-to-end tests of `dexhand control current-grasp`: the JSON report's
//! structure and physics (contact lag, held force vs F_d, the paper's
//! figures beside ours), the PNG, and bad input.

use crate::common::{fails, ok, scratch};
use serde_json::Value;

fn report(args: &[&str]) -> Value {
    let mut all = vec!["control", "current-grasp", "--json"];
    all.extend_from_slice(args);
    serde_json::from_str(&ok(&all)).expect("JSON report")
}

#[test]
fn default_run_detects_contact_and_holds_the_force() {
    let r = report(&[]);
    assert_eq!(r["model"], "modular_hand");
    assert_eq!(r["coordinate"], "index_proximal");
    let t_true = r["true_contact_time"].as_f64().unwrap();
    let onset = r["detected_onset_time"].as_f64().unwrap();
    let detected = r["detected_time"].as_f64().unwrap();
    assert!(
        onset >= t_true && detected - t_true < 0.008,
        "{t_true} {onset} {detected}"
    );
    // 40 mm of fingertip arc at the 76 mm lever arm.
    let angle = r["object_angle_deg"].as_f64().unwrap();
    assert!(
        (angle - (0.040f64 / 0.076).to_degrees()).abs() < 0.05,
        "{angle}"
    );
    assert!((r["true_contact_angle_deg"].as_f64().unwrap() - angle).abs() < 0.2);
    // Gravity loads the approach: ω(C)·T_d reads 10–20 % long.
    let angle_error = r["angle_error"].as_f64().unwrap();
    assert!((0.10..0.20).contains(&angle_error), "{angle_error}");
    assert!(r["force_error"].as_f64().unwrap().abs() < 0.01);
    let phases = &r["phase_times"];
    assert!(phases["holding"].as_f64().unwrap() > phases["contact"].as_f64().unwrap());
    assert!((phases["releasing"].as_f64().unwrap() - 2.5).abs() < 1e-9);
    // The paper's figures beside ours.
    let paper = &r["paper"];
    assert_eq!(paper["no_contact_below_ma"], 120.0);
    assert_eq!(paper["initial_contact_ma"][1], 182.0);
    assert_eq!(paper["tightening_above_ma"], 431.0);
    assert_eq!(paper["table_2"][2][1], 242.0);
    let ours = &r["table_2"][2];
    assert!((ours["current_ma"].as_f64().unwrap() - 240.0).abs() < 1.0);
    assert!((ours["speed_deg_s"].as_f64().unwrap() - 57.3).abs() < 0.1);
}

#[test]
fn force_and_stiffness_options_reach_their_targets() {
    for (force, stiffness) in [("2", "20000"), ("0.5", "500")] {
        let r = report(&[
            "--force",
            force,
            "--stiffness",
            stiffness,
            "--duration",
            "1.6",
            "--release-at",
            "1.5",
        ]);
        let target: f64 = force.parse().unwrap();
        let held = r["held_force"].as_f64().unwrap();
        assert!(
            (held - target).abs() < 0.01 * target,
            "{force} N, {stiffness} N/m: {held}"
        );
    }
    // Without gravity the ω(C)·T_d estimate is within 1.5 %.
    let r = report(&["--no-gravity", "--duration", "1.0", "--release-at", "0.9"]);
    assert!(r["angle_error"].as_f64().unwrap().abs() < 0.015);
    // The published law on our motor holds another force.
    let r = report(&[
        "--calibration",
        "published",
        "--force",
        "1.5",
        "--duration",
        "1.6",
        "--release-at",
        "1.5",
    ]);
    assert!(r["force_error"].as_f64().unwrap().abs() > 0.05);
}

#[test]
fn text_report_and_png() {
    let dir = scratch("png");
    let png = dir.join("grasp.png");
    let text = ok(&["control", "current-grasp", "--png", png.to_str().unwrap()]);
    for needle in [
        "contact",
        "grasp force",
        "Table 2",
        "120 mA",
        "121–182 mA",
        "> 431 mA",
        "error",
    ] {
        assert!(text.contains(needle), "missing `{needle}`:\n{text}");
    }
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let reader = decoder.read_info().unwrap();
    assert_eq!((reader.info().width, reader.info().height), (1400, 1200));
}

#[test]
fn no_object_in_reach_gives_no_contact() {
    // 100 mm of arc is 75°; the run stops after 1 s at ≈ 58°.
    let r = report(&[
        "--object-distance",
        "100",
        "--duration",
        "1.0",
        "--release-at",
        "2",
    ]);
    assert!(r["true_contact_time"].is_null());
    assert!(r["detected_time"].is_null());
    assert!(r["held_force"].is_null());
}

#[test]
fn bad_input_is_named() {
    let base = ["control", "current-grasp"];
    let with = |extra: &[&'static str]| {
        let mut v: Vec<&str> = base.to_vec();
        v.extend_from_slice(extra);
        v
    };
    fails(&with(&["--force", "-1"]), &["--force"]);
    fails(
        &with(&["--force", "100"]),
        &["--force", "desired fingertip force"],
    );
    fails(&with(&["--stiffness", "0"]), &["--stiffness"]);
    fails(&with(&["--object-distance", "200"]), &["object distance"]);
    fails(&with(&["--finger", "pinky"]), &["finger `pinky`"]);
    fails(&with(&["--noise", "nan"]), &["--noise"]);
    fails(&with(&["--duration", "0"]), &["--duration"]);
    fails(
        &["control", "current-grasp", "no_such_model"],
        &["no_such_model"],
    );
}
