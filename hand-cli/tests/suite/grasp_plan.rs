//! `dexhand grasp-plan`, `dexhand grasp --plan` and `grasp-bench --plan`:
//! planned grasps as JSON, the errors naming the item, and planned starts
//! holding objects that the default start does not.

use crate::common::{fails, ok};
use serde_json::Value;

#[test]
fn grasp_plan_prints_k_force_closure_plans_as_json() {
    let text = ok(&[
        "grasp-plan",
        "modular_hand",
        "--object",
        "cylinder:r=20mm,h=60mm,m=50g",
        "--n",
        "2",
        "--json",
    ]);
    let value: Value = serde_json::from_str(&text).unwrap();
    let plans = value["plans"].as_array().unwrap();
    assert!(!plans.is_empty() && plans.len() <= 2, "{text}");
    for plan in plans {
        assert_eq!(plan["force_closure"], Value::Bool(true));
        assert!(plan["epsilon"].as_f64().unwrap() > 0.0);
        assert_eq!(plan["q"].as_array().unwrap().len(), 11);
        assert_eq!(plan["coordinates"].as_array().unwrap().len(), 11);
        let quaternion: Vec<f64> = plan["palm_quaternion_wxyz"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let norm: f64 = quaternion.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-9);
        let contacts = plan["contacts"].as_array().unwrap();
        assert!(contacts.len() >= 3);
        for c in contacts {
            // On the cylinder's surface (r = 20 mm, half height 30 mm).
            let p: Vec<f64> = c["point"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            let off = f64::max(p[0].hypot(p[1]) - 0.02, p[2].abs() - 0.03);
            assert!(off.abs() < 1e-6, "{c}");
        }
    }
    let summary = ok(&[
        "grasp-plan",
        "modular_hand",
        "--object",
        "rubber-ball",
        "--n",
        "1",
    ]);
    assert!(
        summary.contains("modular_hand grasping rubber-ball: 1 plan(s)"),
        "{summary}"
    );
    assert!(summary.contains("ε = "), "{summary}");
}

#[test]
fn grasp_plan_errors_name_the_item() {
    let plan = |object: &'static str| ["grasp-plan", "modular_hand", "--object", object];
    fails(
        &plan("box:x=400mm,y=400mm,z=400mm,m=100g"),
        &["no grasp found", "best ε"],
    );
    fails(&plan("box:x=40mm,y=-4mm,z=40mm,m=100g"), &["size y"]);
    fails(
        &[
            "grasp-plan",
            "modular_hand",
            "--object",
            "rubber-ball",
            "--n",
            "0",
        ],
        &["--n"],
    );
}

/// `grasp-plan --verify K --perturb P` rolls the K best plans out, each
/// once nominally and P times perturbed: the rubber ball, held by every
/// plan of the modular hand, puts one that held first.
#[test]
fn grasp_plan_verify_rolls_out_the_k_best_plans() {
    let text = ok(&[
        "grasp-plan",
        "modular_hand",
        "--object",
        "rubber-ball",
        "--n",
        "1",
        "--verify",
        "2",
        "--perturb",
        "1",
        "--duration",
        "0.5",
        "--json",
    ]);
    let value: Value = serde_json::from_str(&text).unwrap();
    let rollouts = value["rollouts"].as_array().unwrap();
    // Each of the 2 best plans at two squeezes: the modular hand's PD runs
    // at a halved K_p (for the 1 ms step), so the verifier rolls each plan
    // out at the stiffness-matched squeeze and at the default one.
    assert_eq!(rollouts.len(), 4, "{text}");
    for rank in 0..2 {
        let squeezes: Vec<f64> = rollouts
            .iter()
            .filter(|r| r["rank"] == rank)
            .map(|r| r["squeeze"].as_f64().unwrap())
            .collect();
        assert_eq!(squeezes.len(), 2, "{text}");
        assert!((squeezes[0] - squeezes[1]).abs() > 1e-6, "{text}");
    }
    assert!(
        rollouts
            .iter()
            .all(|r| r["squeeze"].as_f64().is_some_and(|s| s > 0.0)),
        "{text}"
    );
    assert!(
        rollouts.iter().all(|r| r["held"] == Value::Bool(true)),
        "{text}"
    );
    assert!(
        rollouts
            .iter()
            .all(|r| r["perturbed_held"].as_u64() <= Some(1)
                && r["mean_displacement"].as_f64().is_some_and(|d| d >= 0.0)),
        "{text}"
    );
    assert_eq!(value["plans"].as_array().unwrap().len(), 1);
    let verify = |k: &'static str| {
        [
            "grasp-plan",
            "modular_hand",
            "--object",
            "rubber-ball",
            "--verify",
            k,
        ]
    };
    fails(&verify("0"), &["--verify"]);
    fails(
        &[
            "grasp-plan",
            "modular_hand",
            "--object",
            "rubber-ball",
            "--perturb",
            "1",
        ],
        &["--verify"],
    );
    fails(
        &["grasp-bench", "modular_hand", "--verify", "2"],
        &["--plan"],
    );
}

#[test]
fn a_planned_start_holds_the_card_that_the_default_start_does_not() {
    let held = |plan: bool| {
        let mut args = vec![
            "grasp",
            "seed_hand",
            "--object",
            "card",
            "--duration",
            "0.5",
            "--json",
        ];
        if plan {
            args.push("--plan");
        }
        let outcome: Value = serde_json::from_str(&ok(&args)).unwrap();
        outcome["held"].as_bool().unwrap()
    };
    assert!(held(true), "the planned start drops the card");
    assert!(!held(false), "the default start holds the card");
}

/// `grasp-bench --plan` starts every randomised trial from the best plan:
/// the seed hand's default start buries its links more than 1 cm into the
/// rubber ball in every trial, the planned one holds it.
#[test]
fn grasp_bench_from_planned_starts_holds_the_ball_the_default_start_buries() {
    let bench = |plan: bool| -> Value {
        let mut args = vec![
            "grasp-bench",
            "seed_hand",
            "--trials",
            "3",
            "--objects",
            "rubber-ball",
            "--json",
        ];
        if plan {
            args.push("--plan");
        }
        let rows: Value = serde_json::from_str(&ok(&args)).unwrap();
        rows[0].clone()
    };
    let (default, planned) = (bench(false), bench(true));
    eprintln!("default: {default}\nplanned: {planned}");
    assert_eq!(default["trials"], 3);
    assert_eq!(default["held"], 0);
    let failures = default["failures"].as_array().unwrap();
    assert!(failures.iter().all(|f| f == "penetration"), "{failures:?}");
    assert_eq!(planned["errors"], 0);
    assert!(planned["held"].as_u64().unwrap() >= 2, "{planned}");
}

#[test]
fn the_pick_protocol_lifts_the_ball_off_the_table() {
    let text = ok(&[
        "grasp",
        "seed_hand",
        "--object",
        "rubber-ball",
        "--protocol",
        "pick",
        "--json",
    ]);
    let outcome: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        outcome["held"],
        Value::Bool(true),
        "{}",
        outcome["failed_push"]
    );
    let samples = outcome["samples"].as_array().unwrap();
    let phases: Vec<&str> = samples
        .iter()
        .map(|s| s["phase"].as_str().unwrap())
        .collect();
    for phase in ["approach", "close", "lift", "hold", "push"] {
        assert!(phases.contains(&phase), "no {phase} sample");
    }
    // The palm ends 10 cm up, with the ball in it: its world height (the
    // recorded one, relative to the palm, plus the palm's offset) rose too.
    let z = |s: &Value| {
        s["object_position"][2].as_f64().unwrap() + s["palm_offset"][2].as_f64().unwrap()
    };
    let last = samples.last().unwrap();
    assert!((last["palm_offset"][2].as_f64().unwrap() - 0.1).abs() < 1e-9);
    assert!(
        z(last) - z(&samples[0]) > 0.05,
        "{} → {}",
        z(&samples[0]),
        z(last)
    );
    let summary = ok(&[
        "grasp",
        "seed_hand",
        "--object",
        "rubber-ball",
        "--protocol",
        "pick",
    ]);
    assert!(
        summary.contains("resists its weight and the pushes at s ≥ "),
        "{summary}"
    );
    assert!(summary.contains(": held"), "{summary}");
    // A flat card on the table: the seed hand finds no pick.
    fails(
        &[
            "grasp",
            "seed_hand",
            "--object",
            "card",
            "--protocol",
            "pick",
        ],
        &["no grasp found", "card", "best ε"],
    );
}
