//! `dexhand eval` writes the dynamics of each state: the values equal the
//! `hand-dynamics` library's, obey M q̈ + C q̇ + G = τ, and the forward
//! dynamics of τ = RNEA(q, q̇, q̈) gives q̈ back (coupled models included).

use crate::common::{dexhand, scratch};

use approx::assert_relative_eq;
use hand_dynamics::{
    add_passive_torques, coriolis_matrix, crba, gravity, kinetic_energy, nonlinear_effects,
    potential_energy, rnea, DynamicsData,
};
use hand_kinematics::{builtin, Model};
use serde_json::{json, Value};

/// Runs `dexhand eval MODEL --states <states>` and returns the parsed list
/// of states.
fn eval(model: &str, states: &Value, dir: &str) -> Vec<Value> {
    let path = scratch(dir).join("states.json");
    std::fs::write(&path, states.to_string()).unwrap();
    let output = dexhand(&["eval", model, "--states", path.to_str().unwrap()]);
    assert!(
        output.status.success(),
        "eval failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice::<Value>(&output.stdout).unwrap()["states"]
        .as_array()
        .unwrap()
        .clone()
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(vector).collect()
}

fn assert_close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol * (1.0 + y.abs()),
            "{what}[{i}]: {x} vs {y}"
        );
    }
}

/// A deterministic state strictly inside the limits, with nonzero q̇ and q̈.
fn state(model: &Model, k: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = model.nq();
    let q = model
        .coordinates()
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let t = 0.15 + 0.7 * (((3 * i + 2 * k) % 7) as f64) / 6.0;
            c.limits.lower + t * (c.limits.upper - c.limits.lower)
        })
        .collect();
    let qd = (0..n).map(|i| 0.8 * ((i + k) as f64 * 1.3).sin()).collect();
    let qdd = (0..n)
        .map(|i| 2.0 * ((i + 2 * k) as f64 * 0.7).cos())
        .collect();
    (q, qd, qdd)
}

fn check_model(name: &str) {
    let model = builtin::load(name).unwrap();
    let n = model.nq();
    let mut data = DynamicsData::new(&model);
    let states: Vec<_> = (0..3).map(|k| state(&model, k)).collect();
    let input: Vec<Value> = states
        .iter()
        .map(|(q, qd, qdd)| json!({"q": q, "qd": qd, "qdd": qdd}))
        .collect();
    let output = eval(name, &Value::from(input), name);
    assert_eq!(output.len(), states.len());
    let mut round_trip = Vec::new();
    for ((q, qd, qdd), out) in states.iter().zip(&output) {
        // Values equal the library's.
        let m = crba(&model, &mut data, q).unwrap().clone();
        let m_out = matrix(&out["mass_matrix"]);
        assert_eq!(m_out.len(), n);
        for (i, row) in m_out.iter().enumerate() {
            let expected: Vec<f64> = m.row(i).iter().copied().collect();
            assert_close(row, &expected, 1e-14, "M");
        }
        let c = coriolis_matrix(&model, &mut data, q, qd).unwrap().clone();
        let c_out = matrix(&out["coriolis_matrix"]);
        for (i, row) in c_out.iter().enumerate() {
            let expected: Vec<f64> = c.row(i).iter().copied().collect();
            assert_close(row, &expected, 1e-14, "C");
        }
        let g = gravity(&model, &mut data, q).unwrap().to_vec();
        assert_close(&vector(&out["gravity"]), &g, 1e-14, "G");
        let nle = nonlinear_effects(&model, &mut data, q, qd)
            .unwrap()
            .to_vec();
        assert_close(&vector(&out["nonlinear_effects"]), &nle, 1e-14, "nle");
        let tau = rnea(&model, &mut data, q, qd, qdd).unwrap().to_vec();
        let tau_out = vector(&out["tau_rnea"]);
        assert_close(&tau_out, &tau, 1e-14, "tau_rnea");
        let t = kinetic_energy(&model, &mut data, q, qd).unwrap();
        let v = potential_energy(&model, &mut data, q).unwrap();
        assert_relative_eq!(
            out["kinetic_energy"].as_f64().unwrap(),
            t,
            max_relative = 1e-14
        );
        assert_relative_eq!(
            out["potential_energy"].as_f64().unwrap(),
            v,
            max_relative = 1e-14
        );
        assert!(out.get("qdd_forward_dynamics").is_none(), "no tau, no FD");
        // Internal consistency of the written numbers: M q̈ + C q̇ + G = τ,
        // C q̇ + G = nle, T = ½ q̇ᵀ M q̇.
        let g_out = vector(&out["gravity"]);
        let scale = tau_out.iter().fold(1e-12_f64, |a, x| a.max(x.abs()));
        for i in 0..n {
            let mqdd: f64 = (0..n).map(|j| m_out[i][j] * qdd[j]).sum();
            let cqd: f64 = (0..n).map(|j| c_out[i][j] * qd[j]).sum();
            assert!(
                (mqdd + cqd + g_out[i] - tau_out[i]).abs() < 1e-10 * scale,
                "row {i}"
            );
            assert!(
                (cqd + g_out[i] - nle[i]).abs() < 1e-10 * scale,
                "nle row {i}"
            );
        }
        let half_qmq: f64 = 0.5
            * (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|(i, j)| qd[i] * m_out[i][j] * qd[j])
                .sum::<f64>();
        assert_relative_eq!(half_qmq, t, max_relative = 1e-10);
        // τ for the round trip: RNEA minus the passive torques that the
        // forward dynamics adds back.
        let mut passive = vec![0.0; n];
        add_passive_torques(&model, qd, &mut passive).unwrap();
        let actuation: Vec<f64> = tau_out.iter().zip(&passive).map(|(a, p)| a - p).collect();
        round_trip.push(json!({"q": q, "qd": qd, "tau": actuation}));
    }
    let back = eval(name, &Value::from(round_trip), &format!("{name}_fd"));
    for ((_, _, qdd), out) in states.iter().zip(&back) {
        let fd = vector(&out["qdd_forward_dynamics"]);
        assert_close(&fd, qdd, 1e-7, "qdd_forward_dynamics round trip");
    }
}

#[test]
fn coupled_finger_dynamics_match_the_library_and_round_trip() {
    let model = builtin::load("seed_finger_coupled").unwrap();
    assert!(model.has_couplings(), "the test needs a coupled model");
    check_model("seed_finger_coupled");
}

#[test]
fn seed_hand_dynamics_match_the_library_and_round_trip() {
    check_model("seed_hand");
}

#[test]
fn missing_rates_default_to_zero_and_bad_vectors_are_named() {
    let model = builtin::load("seed_finger").unwrap();
    let (q, _, _) = state(&model, 1);
    let out = eval("seed_finger", &json!([{"q": q}]), "zeros");
    let mut data = DynamicsData::new(&model);
    let g = gravity(&model, &mut data, &q).unwrap().to_vec();
    // q̇ = q̈ = 0: τ = G, nonlinear effects = G, C = 0, T = 0.
    assert_close(&vector(&out[0]["tau_rnea"]), &g, 1e-14, "tau = G");
    assert_close(&vector(&out[0]["nonlinear_effects"]), &g, 1e-14, "nle = G");
    assert!(matrix(&out[0]["coriolis_matrix"])
        .iter()
        .flatten()
        .all(|c| *c == 0.0));
    assert_eq!(out[0]["kinetic_energy"].as_f64().unwrap(), 0.0);

    let path = scratch("bad").join("states.json");
    std::fs::write(
        &path,
        json!([{"q": q}, {"q": q, "tau": [1.0, 2.0]}]).to_string(),
    )
    .unwrap();
    let output = dexhand(&["eval", "seed_finger", "--states", path.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(
        err.starts_with("error:") && err.contains("state 1") && err.contains("tau"),
        "{err}"
    );
}
