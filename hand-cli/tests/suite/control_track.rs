//! End-to-end tests of `dexhand control track` (paper 002 finger tests).

use crate::common::{fails, ok, scratch};
use serde_json::Value;

#[test]
fn json_has_every_table_and_the_adaptive_law_beats_the_fixed_models_under_load() {
    let text = ok(&["control", "track", "--json", "--payload-g", "0,150"]);
    let report: Value = serde_json::from_str(&text).expect("JSON");
    let rows = report["point_to_point"].as_array().unwrap();
    assert_eq!(rows.len(), 6, "3 controllers × 2 payloads");
    let get = |controller: &str, payload: f64, key: &str| {
        rows.iter()
            .find(|r| r["controller"] == controller && r["payload_g"].as_f64() == Some(payload))
            .unwrap()[key]
            .as_f64()
            .unwrap()
    };
    // Unloaded, every law ends within 1 % of the 10 000-pulse stroke.
    for c in ["rbf-adaptive", "pd", "computed-torque"] {
        assert!(get(c, 0.0, "position_error_pulses") < 100.0, "{c}");
    }
    // 150 g on the nominal-model laws is an unmodelled load: the adaptive
    // law's end error is several times smaller than either's.
    let rbf = get("rbf-adaptive", 150.0, "position_error_pulses");
    for c in ["pd", "computed-torque"] {
        assert!(
            rbf * 3.0 < get(c, 150.0, "position_error_pulses"),
            "{c}: rbf {rbf}"
        );
    }
    assert!(get("rbf-adaptive", 150.0, "overshoot_percent") < 5.0);
    assert_eq!(report["speed_steps"].as_array().unwrap().len(), 24);
    assert_eq!(report["constant_speed"].as_array().unwrap().len(), 12);
    assert_eq!(report["paper"]["payload"][3][2].as_f64(), Some(20.0));
    assert!(report["assumptions"]["counts_per_rad"].as_f64().unwrap() > 20_000.0);
}

#[test]
fn tables_and_png() {
    let dir = scratch("control_track");
    let png = dir.join("track.png");
    let text = ok(&[
        "control",
        "track",
        "--controller",
        "rbf-adaptive",
        "--payload-g",
        "0",
        "--png",
        png.to_str().unwrap(),
    ]);
    assert!(
        text.contains("point-to-point") && text.contains("paper"),
        "{text}"
    );
    assert!(text.contains("speed steps") && text.contains("constant speed"));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
}

#[test]
fn bad_input_is_named() {
    for (args, needle) in [
        (
            vec!["control", "track", "--controller", "lqr"],
            "--controller",
        ),
        (
            vec!["control", "track", "--payload-g", "0,-5"],
            "--payload-g",
        ),
        (vec!["control", "track", "--payload-g", "x"], "--payload-g"),
        (
            vec!["control", "track", "--rotor-inertia", "-1e-8"],
            "--rotor-inertia",
        ),
        (vec!["control", "track", "--finger", "pinky"], "pinky"),
        (
            vec![
                "control",
                "track",
                "seed_finger_coupled",
                "--finger",
                "finger",
            ],
            "one motor",
        ),
    ] {
        fails(&args, &[needle]);
    }
}

/// The payload rows hang on the motor's rotor inertia, reflected through
/// the 64:1 gear (J_m N²), which paper 002 does not state: with the default
/// J_m N² = 1e-5 kg·m² a 150 g fingertip payload (m l² ≈ 1e-3 kg·m²) is
/// about fifty times the finger's own inertia and the adaptive law ends
/// 57 pulses off; with a 1.2 g·cm² rotor (J_m N² = 4.9e-4 kg·m²) it ends
/// within the paper's 20 pulses and its speed deviation within its 3.5 %.
#[test]
fn the_payload_rows_hang_on_the_reflected_rotor_inertia() {
    let row = |rotor: &str| {
        let text = ok(&[
            "control",
            "track",
            "--json",
            "--controller",
            "rbf-adaptive",
            "--payload-g",
            "150",
            "--rotor-inertia",
            rotor,
        ]);
        let report: Value = serde_json::from_str(&text).expect("JSON");
        let armature = report["assumptions"]["reflected_armature_kg_m2"]
            .as_f64()
            .unwrap();
        let r = &report["point_to_point"][0];
        (
            armature,
            r["position_error_pulses"].as_f64().unwrap(),
            r["speed_deviation_percent"].as_f64().unwrap(),
        )
    };
    let (light_armature, light_error, _) = row("2.44140625e-9");
    let (heavy_armature, heavy_error, heavy_speed) = row("1.2e-7");
    assert!((light_armature - 1e-5).abs() < 1e-12);
    assert!((heavy_armature - 1.2e-7 * 4096.0).abs() < 1e-12);
    assert!(light_error > 20.0, "default rotor: {light_error} pulses");
    assert!(heavy_error < 20.0, "1.2 g·cm² rotor: {heavy_error} pulses");
    assert!(heavy_speed < 3.5, "1.2 g·cm² rotor: {heavy_speed} %");
}
