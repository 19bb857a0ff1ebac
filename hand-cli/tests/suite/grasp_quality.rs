//! End-to-end tests of `dexhand grasp-quality`: the command on the contact
//! sets of the scipy reference fixture of hand-control, and its errors.

use crate::common::{fails, ok, scratch};
use serde_json::Value;

fn fixture() -> Value {
    let text = include_str!("../../../hand-control/tests/fixtures/grasp_quality.json");
    serde_json::from_str(text).expect("the fixture is JSON")
}

fn relative_close(a: f64, b: f64, tolerance: f64) -> bool {
    a == b || (a - b).abs() <= tolerance * a.abs().max(b.abs())
}

#[test]
fn json_output_matches_the_scipy_fixture_on_every_contact_set() {
    let dir = scratch("fixture_sets");
    let fixture = fixture();
    let cases = fixture["cases"].as_array().expect("cases");
    for case in cases {
        let name = case["name"].as_str().expect("name");
        let contacts = case["contacts"].as_array().expect("contacts");
        // The command takes one γ for every contact.
        let gammas: Vec<Option<f64>> = contacts
            .iter()
            .map(|c| c.get("torsional_friction").and_then(Value::as_f64))
            .collect();
        let plain: Vec<Value> = contacts
            .iter()
            .map(|c| serde_json::json!({"position": c["position"], "normal": c["normal"]}))
            .collect();
        let path = dir.join(format!("{name}.json"));
        std::fs::write(&path, serde_json::to_string(&plain).unwrap()).unwrap();
        let mu = case["mu"].as_f64().unwrap().to_string();
        let edges = case["edges"].as_u64().unwrap().to_string();
        let mut args = vec![
            "grasp-quality".to_string(),
            "--contacts".into(),
            path.display().to_string(),
            "--mu".into(),
            mu,
            "--edges".into(),
            edges,
            "--json".into(),
        ];
        if let Some(scale) = case["torque_scale_given"].as_f64() {
            args.extend(["--torque-scale".into(), scale.to_string()]);
        }
        if let Some(gamma) = gammas[0] {
            assert!(gammas.iter().all(|g| *g == Some(gamma)), "{name}");
            args.extend(["--soft-finger".into(), gamma.to_string()]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let report: Value = serde_json::from_str(&ok(&args)).expect("JSON report");
        assert_eq!(report["force_closure"], case["force_closure"], "{name}");
        assert_eq!(report["wrench_count"], case["wrench_count"], "{name}");
        assert_eq!(report["contacts"].as_u64(), Some(contacts.len() as u64));
        for key in ["epsilon", "volume", "torque_scale"] {
            let ours = report[key].as_f64().unwrap();
            let theirs = case[key].as_f64().unwrap();
            assert!(
                relative_close(ours, theirs, 1e-9),
                "{name}: {key} {ours} vs scipy {theirs}"
            );
        }
    }
}

#[test]
fn the_table_reports_closure_and_the_help_documents_the_conventions() {
    let dir = scratch("table");
    let path = dir.join("antipodal.json");
    std::fs::write(
        &path,
        r#"[{"position": [0.05, 0, 0], "normal": [-1, 0, 0]},
            {"position": [-0.05, 0, 0], "normal": [1, 0, 0]}]"#,
    )
    .unwrap();
    let p = path.display().to_string();
    let point = ok(&["grasp-quality", "--contacts", &p, "--mu", "0.5"]);
    assert!(point.contains("force closure         no"), "{point}");
    assert!(point.contains("16 (rank 5)"), "{point}");
    let soft = ok(&["grasp-quality", "--contacts", &p, "--soft-finger", "0.01"]);
    assert!(soft.contains("force closure         yes"), "{soft}");
    let help = ok(&["grasp-quality", "--help"]);
    for convention in [
        "t1 = normalise(n × e)",
        "t2 = n × t1",
        "θ_j = 2πj/m",
        "[f; λ (p × f)]",
        "1 / max‖p_i‖",
    ] {
        assert!(help.contains(convention), "help lacks `{convention}`");
    }
}

#[test]
fn bad_inputs_name_the_item_and_exit_non_zero() {
    let dir = scratch("bad_inputs");
    let write = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path.display().to_string()
    };
    let good = write(
        "good.json",
        r#"[{"position": [0.05, 0, 0], "normal": [-1, 0, 0]}]"#,
    );
    let missing = dir.join("missing.json").display().to_string();
    fails(
        &["grasp-quality", "--contacts", &missing],
        &["contacts file", "missing.json"],
    );
    let short = write(
        "short.json",
        r#"[{"position": [0, 0], "normal": [1, 0, 0]}]"#,
    );
    fails(
        &["grasp-quality", "--contacts", &short],
        &["contacts file", "short.json", "line 1"],
    );
    let broken = write("broken.json", "[{");
    fails(&["grasp-quality", "--contacts", &broken], &["broken.json"]);
    let zero = write(
        "zero.json",
        r#"[{"position": [0, 0, 0], "normal": [1, 0, 0]},
            {"position": [0, 0, 0], "normal": [0, 0, 0]}]"#,
    );
    fails(
        &["grasp-quality", "--contacts", &zero],
        &["contact 1 normal"],
    );
    let empty = write("empty.json", "[]");
    fails(&["grasp-quality", "--contacts", &empty], &["empty"]);
    fails(
        &["grasp-quality", "--contacts", &good, "--mu", "-0.5"],
        &["--mu"],
    );
    fails(
        &["grasp-quality", "--contacts", &good, "--mu", "nan"],
        &["--mu"],
    );
    fails(
        &["grasp-quality", "--contacts", &good, "--edges", "2"],
        &["--edges"],
    );
    fails(
        &["grasp-quality", "--contacts", &good, "--torque-scale", "0"],
        &["--torque-scale"],
    );
    fails(
        &["grasp-quality", "--contacts", &good, "--soft-finger", "-1"],
        &["--soft-finger"],
    );
}
