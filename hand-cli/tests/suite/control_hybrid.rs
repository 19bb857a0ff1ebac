//! `dexhand control hybrid`: structure of the report, the physics claims
//! (joint tracking, wall force against F_d during the hold), the debounce
//! count against an independent run of the library's map and debounce,
//! the PNG, a network from a file, and bad input.

use crate::common::{fails, ok, scratch};
use hand_control::glove::{Debounce, GloveMap, GloveSensorModel};
use hand_nn::{Architecture, MinMaxScaler, Mlp, ModelMetadata, TrainedMlp};
use nalgebra::{DMatrix, DVector};
use serde_json::Value;

/// The recording streamed by the saved-model test (subject 5) and another
/// recording of the same subject as its calibration.
const UNSEEN: &str = "13";
const UNSEEN_CALIBRATION: &str = "14";

fn json(args: &[&str]) -> Value {
    let text = ok(args);
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The number of joint targets the 5° debounce lets through on the default
/// glove trace, counted with the library directly.
fn independent_debounce_count() -> (usize, usize) {
    let model = hand_kinematics::builtin::seed_hand().unwrap();
    let map = GloveMap::seed_hand_glove22(&model).unwrap();
    let trace = hand_control::glove::GraspTrace {
        seed: 0,
        ..Default::default()
    };
    let recording = trace.record(&GloveSensorModel::generic22()).unwrap();
    let mut debounce = Debounce::new(model.nq(), Debounce::DEFAULT_THRESHOLD).unwrap();
    let mut mapped = vec![0.0; model.nq()];
    let mut changes = 0;
    for (k, reading) in recording.readings.iter().enumerate() {
        map.map(reading, &mut mapped).unwrap();
        let changed = debounce.apply(&mapped).unwrap();
        if k > 0 {
            changes += changed;
        }
    }
    (recording.readings.len(), changes)
}

#[test]
fn default_run_tracks_the_glove_and_the_emg_force() {
    let r = json(&["control", "hybrid", "--json"]);
    assert_eq!(r["model"], "seed_hand");
    assert_eq!(r["emg"], "synthetic");
    assert_eq!(f(&r["emg_rate_hz"]), 1000.0);
    assert!(r["network"]["origin"]
        .as_str()
        .unwrap()
        .contains("trained here"));
    assert_eq!(r["network"]["inputs"], 32);
    assert_eq!(r["network"]["hidden"], serde_json::json!([10]));
    // The network on the played session: near the paper's 88.7 %.
    let accuracy = f(&r["network"]["accuracy_percent"]);
    assert!(accuracy > 75.0 && accuracy <= 100.0, "accuracy {accuracy}");
    assert!(f(&r["network"]["mae"]) < 0.2);

    // Joint tracking: five fingers, then all; the PD + G law with the
    // glove's q̇_d follows the reference to well under a degree RMS.
    let joints = r["joint_tracking"].as_array().unwrap();
    let names: Vec<&str> = joints
        .iter()
        .map(|j| j["finger"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["thumb", "index", "middle", "ring", "little", "all"]);
    for j in joints {
        assert!(f(&j["rms_deg"]) <= f(&j["max_deg"]));
    }
    let all = &joints[5];
    assert!(f(&all["rms_deg"]) < 1.0, "{all}");
    assert!(f(&all["max_deg"]) < 10.0, "{all}");

    // Force during the hold: the thumb pushes with the estimate, each finger
    // with a quarter of it; the walls answer within a few %.
    let forces = r["force_tracking"].as_array().unwrap();
    assert_eq!(forces.len(), 6);
    let thumb = f(&forces[0]["mean_desired_n"]);
    assert!(thumb > 2.0 && thumb <= 10.0, "thumb F_d {thumb} N");
    for row in &forces[1..5] {
        let share = f(&row["mean_desired_n"]) / thumb;
        assert!((share - 0.25).abs() < 1e-9, "{row}");
    }
    for row in forces {
        let percent = f(&row["rms_error_percent"]);
        assert!(percent < 6.0, "{row}");
        let (d, c) = (f(&row["mean_desired_n"]), f(&row["mean_contact_n"]));
        assert!((c - d).abs() < 0.05 * d, "{row}");
    }

    // The debounce count equals the library's own count on the same trace.
    let (samples, changes) = independent_debounce_count();
    let d = &r["debounce"];
    assert_eq!(d["glove_samples"], samples);
    assert_eq!(d["raw_joint_values"], (samples - 1) * 20);
    assert_eq!(d["debounced_changes"], changes);
    assert!(changes < (samples - 1) * 20 / 4);
    assert!((f(&d["threshold_deg"]) - 5.0).abs() < 1e-12);

    // The paper's figures are beside ours.
    let paper = serde_json::to_string(&r["paper"]).unwrap();
    for figure in [
        "88.7", "0.11", "0.15", "5 deg", "30 Hz", "1000 Hz", "0–10 N",
    ] {
        assert!(paper.contains(figure), "{figure} missing: {paper}");
    }
}

#[test]
fn text_report_and_png() {
    let dir = scratch("text_png");
    let png = dir.join("hybrid.png");
    let text = ok(&[
        "control",
        "hybrid",
        "--duration",
        "3",
        "--png",
        png.to_str().unwrap(),
    ]);
    for heading in [
        "## Joint tracking",
        "## Fingertip force during the hold",
        "## Glove debounce",
        "## Paper 000 beside ours",
        "| 88.7 (mean of 4 grasps",
        "wrote plot",
    ] {
        assert!(text.contains(heading), "{heading} missing:\n{text}");
    }
    let bytes = std::fs::read(&png).expect("the PNG exists");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let be = |k: usize| u32::from_be_bytes([bytes[k], bytes[k + 1], bytes[k + 2], bytes[k + 3]]);
    assert_eq!((be(16), be(20)), (1400, 1000));
    assert!(bytes.len() > 50_000, "PNG of {} bytes", bytes.len());
}

/// An untrained network's metadata, seven epochs.
fn metadata() -> ModelMetadata {
    ModelMetadata {
        epochs: 7,
        ..dexhand_tests::nn_fixtures::untrained_metadata()
    }
}

/// A linear network y = w · features (weights by hand) on `inputs` inputs,
/// scalers the identity.
fn linear_network(inputs: usize) -> TrainedMlp {
    let arch = Architecture::new(
        inputs,
        &[],
        hand_nn::LayerSpec::new(1, hand_nn::Activation::Linear),
    )
    .unwrap();
    let params = DVector::from_fn(inputs + 1, |i, _| if i < inputs { 1e-3 } else { 0.0 });
    let unit = |n| MinMaxScaler::fit(&DMatrix::from_fn(2, n, |i, _| i as f64)).unwrap();
    TrainedMlp::new(
        Mlp::new(arch, params).unwrap(),
        unit(inputs),
        unit(1),
        metadata(),
    )
    .unwrap()
}

#[test]
fn a_network_file_is_used_and_checked() {
    let dir = scratch("network");
    let good = dir.join("linear.json");
    hand_nn::save_json(&linear_network(32), &good).unwrap();
    let r = json(&[
        "control",
        "hybrid",
        "--duration",
        "2",
        "--json",
        "--network",
        good.to_str().unwrap(),
    ]);
    assert!(r["network"]["origin"]
        .as_str()
        .unwrap()
        .starts_with("file "));
    assert_eq!(r["network"]["epochs"], 7);
    assert_eq!(r["network"]["hidden"], serde_json::json!([]));

    let small = dir.join("small.json");
    hand_nn::save_json(&linear_network(16), &small).unwrap();
    fails(
        &["control", "hybrid", "--network", small.to_str().unwrap()],
        &["--network", "EMG force network inputs", "16", "32"],
    );
    let garbage = dir.join("garbage.json");
    std::fs::write(&garbage, "not json").unwrap();
    fails(
        &["control", "hybrid", "--network", garbage.to_str().unwrap()],
        &["--network", "garbage.json"],
    );
    fails(
        &["control", "hybrid", "--network", "/nonexistent/model.json"],
        &["--network", "/nonexistent/model.json"],
    );
}

#[test]
fn recorded_emg_runs_on_the_shared_recordings() {
    let Ok(path) = dexhand_tests::shared_path("data/emg_grip_force/raw/01.csv") else {
        eprintln!("shared recordings not found: skipped");
        return;
    };
    let r = json(&[
        "control",
        "hybrid",
        "--emg",
        "recorded",
        "--recording",
        path.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(r["emg"], "recorded");
    assert_eq!(f(&r["emg_rate_hz"]), 200.0);
    assert!(r["emg_description"]
        .as_str()
        .unwrap()
        .contains("recording 01"));
    let accuracy = f(&r["network"]["accuracy_percent"]);
    assert!(accuracy > 60.0, "accuracy {accuracy}");
    // The walls answer the (unsynchronised) recorded force within a few %.
    let all = &r["force_tracking"][5];
    let (d, c) = (f(&all["mean_desired_n"]), f(&all["mean_contact_n"]));
    assert!(d > 0.05 && (c - d).abs() < 0.1 * d, "{all}");
}

/// A folder of symbolic links to the shared recordings `names` (the data
/// stay in `shared/`).
fn recordings_folder(name: &str, names: &[&str]) -> Option<std::path::PathBuf> {
    let raw = dexhand_tests::shared_path("data/emg_grip_force/raw").ok()?;
    let dir = scratch(name);
    for n in names {
        let file = format!("{n}.csv");
        std::os::unix::fs::symlink(raw.join(&file), dir.join(&file)).unwrap();
    }
    Some(dir)
}

#[test]
fn a_saved_model_streams_a_person_it_never_saw() {
    // Fitted on subjects 1–3 (recordings 01–09), streamed on subject 5.
    let train: Vec<String> = (1..=9).map(|k| format!("{k:02}")).collect();
    let names: Vec<&str> = train.iter().map(String::as_str).collect();
    let Some(dir) = recordings_folder("stream_train", &names) else {
        eprintln!("shared recordings not found: skipped");
        return;
    };
    let model = dir.join("model.json");
    ok(&[
        "emg-force",
        "fit",
        "--data",
        dir.to_str().unwrap(),
        "-o",
        model.to_str().unwrap(),
    ]);
    let raw = dexhand_tests::shared_path("data/emg_grip_force/raw").unwrap();
    let test = raw.join(format!("{UNSEEN}.csv"));
    let r = json(&[
        "control",
        "hybrid",
        "--emg",
        "recorded",
        "--model",
        model.to_str().unwrap(),
        "--recording",
        test.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(f(&r["emg_rate_hz"]), 200.0);
    let st = &r["streaming"];
    // 30 s calibrate: 6000 rows, 297 windows of 80 rows every 20.
    assert_eq!(st["calibration_rows"], 6000);
    // Every window after them is estimated (≈ 30 s of the recording).
    let estimated = f(&st["estimated_windows"]);
    assert!(estimated > 280.0, "{estimated} windows");
    assert!(f(&st["scored_windows"]) <= estimated);
    // The target on a person the model never saw.
    let mae = f(&st["mae"]);
    assert!(mae <= 0.15, "streamed MAE {mae} on recording {UNSEEN}");
    assert_eq!(f(&r["network"]["mae"]), mae);
    // The stream is the batch predict on the same calibration EMG.
    let d = f(&st["max_stream_batch_difference"]);
    assert!(d <= 1e-12, "stream − batch {d:e}");
    // Latency: window centre 39.5 rows at 200 Hz.
    assert!((f(&st["latency"]["window_ms"]) - 197.5).abs() < 1e-9);
    // The walls still answer F_d during the hold within a few %.
    let all = &r["force_tracking"][5];
    let (d, c) = (f(&all["mean_desired_n"]), f(&all["mean_contact_n"]));
    assert!((c - d).abs() < 0.1 * d.max(0.5), "{all}");

    // A separate calibration recording of the same person.
    let cal = raw.join(format!("{UNSEEN_CALIBRATION}.csv"));
    let r = json(&[
        "control",
        "hybrid",
        "--emg",
        "recorded",
        "--model",
        model.to_str().unwrap(),
        "--recording",
        test.to_str().unwrap(),
        "--calibration",
        cal.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(r["streaming"]["calibration_rows"], 0);
    assert!(f(&r["streaming"]["max_stream_batch_difference"]) <= 1e-12);

    // Bad input is named.
    fails(
        &["control", "hybrid", "--model", model.to_str().unwrap()],
        &["--model", "--emg recorded"],
    );
    let m = model.to_str().unwrap();
    let t = test.to_str().unwrap();
    let base = [
        "control",
        "hybrid",
        "--emg",
        "recorded",
        "--model",
        m,
        "--recording",
        t,
    ];
    fails(
        &[&base[..], &["--calibration-s", "0.1"]].concat(),
        &["--calibration-s", "windows"],
    );
    fails(
        &[&base[..], &["--calibration-s", "nan"]].concat(),
        &["--calibration-s"],
    );
    fails(
        &[&base[..], &["--duration", "60"]].concat(),
        &["--duration"],
    );
    fails(
        &[
            "control",
            "hybrid",
            "--emg",
            "recorded",
            "--calibration-s",
            "30",
        ],
        &["--model"],
    );
    fails(
        &[
            "control",
            "hybrid",
            "--emg",
            "recorded",
            "--model",
            "/nonexistent/m.json",
        ],
        &["--model", "/nonexistent/m.json"],
    );
    let header_only = dir.join("bad.csv");
    std::fs::write(&header_only, "Fz,emg0,emg1,emg2,emg3\n1,2,3,4,5\n").unwrap();
    let h = header_only.to_str().unwrap();
    fails(
        &[
            "control",
            "hybrid",
            "--emg",
            "recorded",
            "--model",
            m,
            "--recording",
            h,
        ],
        &["--recording", "bad.csv", "header"],
    );
    fails(
        &[&base[..], &["--calibration", h]].concat(),
        &["--calibration", "bad.csv", "header"],
    );
    fails(
        &[
            "control",
            "hybrid",
            "--emg",
            "recorded",
            "--model",
            m,
            "--network",
            m,
        ],
        &["--network"],
    );
}

#[test]
fn bad_input_is_named() {
    fails(
        &["control", "hybrid", "seed_finger"],
        &["MODEL", "seed_finger", "glove"],
    );
    fails(&["control", "hybrid", "no_such_hand"], &["no_such_hand"]);
    fails(&["control", "hybrid", "--duration", "0"], &["--duration"]);
    fails(&["control", "hybrid", "--duration", "nan"], &["--duration"]);
    fails(
        &["control", "hybrid", "--max-force=-1"],
        &["--max-force", "F_max"],
    );
    fails(
        &[
            "control",
            "hybrid",
            "--emg",
            "recorded",
            "--recording",
            "/nonexistent/07.csv",
        ],
        &["--recording", "/nonexistent/07.csv"],
    );
}
