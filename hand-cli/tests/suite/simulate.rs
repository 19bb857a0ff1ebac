//! `dexhand simulate`: the CSV, JSON and PNG it writes, PD convergence on
//! seed_finger, and clean failures on bad input.

use crate::common::{fails, ok, scratch};

use hand_dynamics::Trajectory;
use hand_kinematics::builtin;

fn rows(csv: &str) -> Vec<Vec<f64>> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

#[test]
fn csv_and_json_have_one_row_per_sample_and_the_constant_torque() {
    let dir = scratch("csv");
    let (csv, json) = (dir.join("t.csv"), dir.join("t.json"));
    let out = ok(&[
        "simulate",
        "seed_finger",
        "--duration",
        "0.01",
        "--dt",
        "0.001",
        "--integrator",
        "euler",
        "--torque",
        "j2=0.1, j3=-0.001",
        "--csv",
        csv.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(
        out.contains("10 steps") && out.contains("grasp energy"),
        "{out}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let names = ["j1", "j2", "j3", "j4"];
    let mut header = vec!["time".to_string()];
    for prefix in ["q", "qd", "tau"] {
        header.extend(names.iter().map(|n| format!("{prefix}_{n}")));
    }
    header.extend(["kinetic".into(), "potential".into()]);
    assert_eq!(text.lines().next().unwrap(), header.join(","));
    let rows = rows(&text);
    assert_eq!(rows.len(), 11);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), header.len());
        assert!((row[0] - 0.001 * k as f64).abs() < 1e-12, "time of row {k}");
        assert_eq!(&row[9..13], &[0.0, 0.1, -0.001, 0.0], "tau of row {k}");
    }
    // The JSON is the same trajectory.
    let trajectory = Trajectory::from_json(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(trajectory.len(), 11);
    assert_eq!(trajectory.coordinates, names);
    // (serde_json's default float parser may be one ulp off.)
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-15 * a.abs().max(b.abs());
    for (k, row) in rows.iter().enumerate() {
        for i in 0..4 {
            assert!(same(trajectory.q[k][i], row[1 + i]), "q[{k}][{i}]");
        }
        assert!(same(trajectory.potential[k], row[14]), "V[{k}]");
    }
    // The torque on j2 moves it (gravity alone would too, so compare with
    // an unforced run).
    let free = dir.join("free.csv");
    ok(&[
        "simulate",
        "seed_finger",
        "--duration",
        "0.01",
        "--dt",
        "0.001",
        "--integrator",
        "euler",
        "--csv",
        free.to_str().unwrap(),
    ]);
    let free = self::rows(&std::fs::read_to_string(&free).unwrap());
    assert!(
        (rows[10][2] - free[10][2]).abs() > 1e-6,
        "the torque had no effect"
    );
}

#[test]
fn pd_with_gravity_compensation_converges_to_the_target_on_seed_finger() {
    let dir = scratch("pd");
    let csv = dir.join("pd.csv");
    let target = [0.05, 0.5, 0.4, 0.2];
    let target_text = "0.05,0.5,0.4,0.2";
    let out = ok(&[
        "simulate",
        "seed_finger",
        "--duration",
        "1.5",
        "--dt",
        "1e-4",
        "--target",
        target_text,
        "--kp",
        "0.05",
        "--kd",
        "0.001",
        "--gravity-compensation",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let rows = rows(&std::fs::read_to_string(&csv).unwrap());
    let last = rows.last().unwrap();
    for i in 0..4 {
        assert!(
            (last[1 + i] - target[i]).abs() < 2e-3,
            "q[{i}] = {} not near {}",
            last[1 + i],
            target[i]
        );
        assert!(last[5 + i].abs() < 2e-2, "qd[{i}] = {}", last[5 + i]);
    }
    // It started at the neutral posture, far from the target.
    assert!((rows[0][2] - target[1]).abs() > 0.4);
    assert!(out.contains("final posture"), "{out}");
    // Without gravity compensation the PD law settles with the offset G/K_p.
    let csv2 = dir.join("pd_nogc.csv");
    ok(&[
        "simulate",
        "seed_finger",
        "--duration",
        "1.5",
        "--dt",
        "1e-4",
        "--target",
        target_text,
        "--kp",
        "0.05",
        "--kd",
        "0.001",
        "--csv",
        csv2.to_str().unwrap(),
    ]);
    let rows2 = self::rows(&std::fs::read_to_string(&csv2).unwrap());
    let model = builtin::load("seed_finger").unwrap();
    let mut data = hand_dynamics::DynamicsData::new(&model);
    let last2 = rows2.last().unwrap();
    let g = hand_dynamics::gravity(&model, &mut data, &last2[1..5])
        .unwrap()
        .to_vec();
    for i in 0..4 {
        // Equilibrium K_p (q_ref − q) = G(q).
        assert!(
            (0.05 * (target[i] - last2[1 + i]) - g[i]).abs() < 1e-4,
            "coordinate {i}"
        );
    }
}

/// Every `--controller` brings seed_finger from a bent start (the straight
/// neutral finger is singular for a fingertip task) to the target:
/// the joint laws in q, the fingertip laws at the target's fingertip (the
/// finger is redundant for a 3-D tip task, so q itself may differ there).
#[test]
fn every_controller_reaches_the_target_on_seed_finger() {
    let dir = scratch("controllers");
    let model = builtin::load("seed_finger").unwrap();
    let target = [0.05, 0.5, 0.4, 0.2];
    let tip_of = |q: &[f64]| {
        let mut data = hand_kinematics::Data::new(&model);
        hand_kinematics::forward_kinematics(&model, &mut data, q).unwrap();
        data.frame_poses[model.fingers()[0].tip_frame]
            .translation
            .vector
    };
    for (law, extra, joint_space) in [
        (
            "pid",
            &[
                "--kp",
                "0.05",
                "--ki",
                "0.2",
                "--kd",
                "0.001",
                "--derivative-filter",
                "1e-3",
            ][..],
            true,
        ),
        ("computed-torque", &["--omega", "30"][..], true),
        (
            "impedance",
            &[
                "--stiffness",
                "300",
                "--tip-damping",
                "3",
                "--null-kd",
                "0.002",
            ][..],
            false,
        ),
        (
            "operational-space",
            &["--omega", "30", "--null-kd", "0.002"][..],
            false,
        ),
    ] {
        let csv = dir.join(format!("{law}.csv"));
        let mut args = vec![
            "simulate",
            "seed_finger",
            "--duration",
            "1.5",
            "--dt",
            "1e-4",
            "--q0",
            "-0.05,0.15,0.1,0.1",
            "--target",
            "0.05,0.5,0.4,0.2",
            "--controller",
            law,
            "--csv",
            csv.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        ok(&args);
        let rows = rows(&std::fs::read_to_string(&csv).unwrap());
        let last = &rows.last().unwrap()[1..5];
        if joint_space {
            for i in 0..4 {
                assert!(
                    (last[i] - target[i]).abs() < 2e-3,
                    "{law}: q[{i}] = {}",
                    last[i]
                );
            }
        } else {
            let miss = (tip_of(last) - tip_of(&target)).norm();
            assert!(
                miss < 5e-4,
                "{law}: the fingertip is {miss:e} m from the target's"
            );
        }
        assert!(
            (tip_of(&rows[0][1..5]) - tip_of(&target)).norm() > 0.02,
            "{law}: started there"
        );
    }
}

#[test]
fn png_is_a_valid_image_of_the_documented_size() {
    let dir = scratch("png");
    let png = dir.join("sim.png");
    ok(&[
        "simulate",
        "seed_hand",
        "--duration",
        "0.05",
        "--dt",
        "1e-4",
        "--png",
        png.to_str().unwrap(),
    ]);
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(&bytes[12..16], b"IHDR");
    let width = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let height = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!((width, height), (1400, 1000));
    assert_eq!(&bytes[bytes.len() - 8..bytes.len() - 4], b"IEND");
    assert!(
        bytes.len() > 20_000,
        "suspiciously small plot: {} bytes",
        bytes.len()
    );
}

#[test]
fn bad_input_fails_naming_the_item() {
    fn sim<'a>(extra: &[&'a str]) -> Vec<&'a str> {
        let mut args = vec!["simulate", "seed_finger", "--duration", "0.01"];
        args.extend_from_slice(extra);
        args
    }
    fails(&sim(&["--dt", "0"]), &["--dt"]);
    fails(&sim(&["--dt", "-0.001"]), &["--dt"]);
    fails(&sim(&["--dt", "nan"]), &["--dt", "NaN"]);
    fails(
        &["simulate", "seed_finger", "--duration", "nan"],
        &["--duration"],
    );
    fails(&sim(&["--torque", "bogus=1"]), &["--torque", "bogus"]);
    fails(&sim(&["--torque", "j2=abc"]), &["--torque", "abc"]);
    fails(&sim(&["--torque", "j2=nan"]), &["--torque", "j2"]);
    fails(&sim(&["--torque", "j2=1,j2=2"]), &["j2", "twice"]);
    fails(&sim(&["--q0", "0,0.1"]), &["--q0"]);
    fails(&sim(&["--q0", "0,0.1,nan,0"]), &["--q0"]);
    fails(&sim(&["--q0", "0,3,0,0"]), &["--q0", "j2", "limits"]);
    fails(&sim(&["--target", "0,0.5"]), &["--target"]);
    fails(&sim(&["--kp", "-1", "--target", "0,0,0,0"]), &["--kp"]);
    fails(&sim(&["--integrator", "leapfrog"]), &["leapfrog"]);
    let target = ["--target", "0,0.5,0.4,0.2"];
    let with_target = |extra: &[&'static str]| {
        let mut args = sim(&target);
        args.extend_from_slice(extra);
        args
    };
    fails(
        &with_target(&["--controller", "pid", "--ki", "-1"]),
        &["PID gain ki[0]"],
    );
    fails(
        &with_target(&["--controller", "impedance", "--stiffness", "nan"]),
        &["impedance stiffness"],
    );
    fails(
        &with_target(&["--controller", "computed-torque", "--omega", "-5"]),
        &["--omega"],
    );
    fails(&with_target(&["--controller", "bogus"]), &["bogus"]);
    fails(&["simulate", "no_such_hand"], &["no_such_hand"]);
    fails(
        &sim(&["--csv", "/nonexistent-dir/x.csv"]),
        &["trajectory CSV", "/nonexistent-dir/x.csv"],
    );
}

const STIFF_HAND: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../hand-kinematics/models/stiff_light_hand.urdf"
);

/// The last CSV row of `dexhand simulate STIFF_HAND … --csv` and the summary.
fn stiff_run(extra: &[&str], name: &str) -> (Vec<f64>, String) {
    let csv = scratch(name).join("t.csv");
    let mut args = vec![
        "simulate",
        STIFF_HAND,
        "--duration",
        "0.02",
        "--q0",
        "0.1,0.6,0.4,0.1,0.6,0.4,0.1,0.6,0.4",
        "--csv",
        csv.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let out = ok(&args);
    let rows = rows(&std::fs::read_to_string(&csv).unwrap());
    assert_eq!(rows.len(), 21, "one row per --dt");
    (rows.last().unwrap().clone(), out)
}

#[test]
fn the_stiff_light_hand_runs_implicit_by_default_and_rk4_sub_stepped() {
    // Distal links of ~1e-7 kg·m² with damping 0.1: RK4 at 1 ms diverges,
    // so `simulate` sub-steps it (and says so); the default implicit step
    // needs no sub-steps and agrees with the sub-stepped RK4 (its first-order
    // error on this creeping hand is ~1e-9 rad, hand-dynamics/tests/suite/implicit_integrator.rs).
    let (implicit, out) = stiff_run(&[], "stiff_implicit");
    assert!(
        out.contains("ImplicitVelocity") && !out.contains("sub-steps"),
        "{out}"
    );
    let (rk4, out) = stiff_run(&["--integrator", "rk4"], "stiff_rk4");
    assert!(out.contains("sub-steps") && out.contains("Rk4"), "{out}");
    assert!(implicit.iter().chain(&rk4).all(|v| v.is_finite()));
    for i in 1..10 {
        assert!(
            (implicit[i] - rk4[i]).abs() < 1e-6,
            "q column {i}: {} vs {}",
            implicit[i],
            rk4[i]
        );
    }
}

/// Every hand the project knows, as `dexhand` arguments: the built-in ones,
/// Allegro and LEAP from `../shared/models`, and the stiff light hand.
fn every_hand() -> Vec<String> {
    let mut hands: Vec<String> = builtin::BUILTIN_MODELS
        .iter()
        .map(|(name, _)| (*name).to_string())
        .collect();
    for urdf in [
        "models/allegro_hand/allegro_hand_right.urdf",
        "models/leap_hand/leap_hand_right.urdf",
    ] {
        let path = dexhand_tests::shared_path(urdf).unwrap_or_else(|e| panic!("{e}"));
        hands.push(path.to_str().unwrap().to_string());
    }
    hands.push(STIFF_HAND.to_string());
    hands
}

#[test]
fn every_hand_simulates_one_second_at_one_millisecond_passive_and_under_pd() {
    for (k, hand) in every_hand().iter().enumerate() {
        let model = hand_kinematics::builtin::load(hand).unwrap();
        // PD towards 30 % of each range, from the neutral posture.
        let target: Vec<String> = model
            .coordinates()
            .iter()
            .map(|c| {
                let l = c.limits;
                let (lo, hi) = if l.lower.is_finite() && l.upper.is_finite() {
                    (l.lower, l.upper)
                } else {
                    (-0.5, 0.5)
                };
                format!("{}", lo + 0.3 * (hi - lo))
            })
            .collect();
        let target = target.join(",");
        for (label, extra) in [("passive", vec![]), ("pd", vec!["--target", &target])] {
            let csv = scratch(&format!("every_hand_{k}_{label}")).join("t.csv");
            let mut args = vec![
                "simulate",
                hand,
                "--duration",
                "1",
                "--csv",
                csv.to_str().unwrap(),
            ];
            args.extend_from_slice(&extra);
            ok(&args);
            let rows = rows(&std::fs::read_to_string(&csv).unwrap());
            assert_eq!(rows.len(), 1001, "{hand} {label}: one row per ms");
            assert!(
                rows.iter().flatten().all(|v| v.is_finite()),
                "{hand} {label}: a value is not finite"
            );
        }
    }
}

/// Paper 001's accuracy claim (simulated against theoretical fingertip
/// positions, RMSE below 1 mm): the seed hand tracking a 0.5 s
/// minimum-jerk path under computed torque and under PD + gravity. The
/// printed RMSE is recomputed here from the JSON trajectory, the closed
/// form q_d(t) = q₀ + (q₁ − q₀)(10s³ − 15s⁴ + 6s⁵), s = min(t/T, 1), and
/// hand-kinematics' forward kinematics.
#[test]
fn min_jerk_tracking_reports_each_fingertips_rmse_below_a_millimetre() {
    let dir = scratch("min_jerk");
    let model = builtin::seed_hand().unwrap();
    let n = model.nq();
    let target = vec![0.3; n];
    let target_text = vec!["0.3"; n].join(",");
    let rmse = |controller: &str| -> (Vec<f64>, Vec<f64>) {
        let json = dir.join(format!("{controller}.json"));
        let out = ok(&[
            "simulate",
            "seed_hand",
            "--controller",
            controller,
            "--target",
            &target_text,
            "--min-jerk",
            "0.5",
            "--duration",
            "0.8",
            "--gravity-compensation",
            "--kp",
            "0.5",
            "--kd",
            "0.01",
            "--json",
            json.to_str().unwrap(),
        ]);
        let printed: Vec<f64> = out
            .split("minimum-jerk reference:")
            .nth(1)
            .expect("the RMSE lines")
            .lines()
            .filter_map(|l| l.trim().strip_suffix(" mm"))
            .map(|l| l.split_whitespace().last().unwrap().parse().unwrap())
            .collect();
        let run: Trajectory =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let start = run.q[0].clone();
        let mut sums = vec![0.0; model.fingers().len()];
        let (mut sim, mut des) = (
            hand_kinematics::Data::new(&model),
            hand_kinematics::Data::new(&model),
        );
        for (t, q) in run.time.iter().zip(&run.q) {
            let s = (t / 0.5).min(1.0);
            let shape = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
            let q_d: Vec<f64> = (0..n)
                .map(|i| start[i] + (target[i] - start[i]) * shape)
                .collect();
            hand_kinematics::forward_kinematics(&model, &mut sim, q).unwrap();
            hand_kinematics::forward_kinematics(&model, &mut des, &q_d).unwrap();
            for (sum, finger) in sums.iter_mut().zip(model.fingers()) {
                let f = finger.tip_frame;
                *sum += (sim.frame_poses[f].translation.vector
                    - des.frame_poses[f].translation.vector)
                    .norm_squared();
            }
        }
        let expected = sums
            .iter()
            .map(|s| 1e3 * (s / run.time.len() as f64).sqrt())
            .collect();
        (printed, expected)
    };
    let (computed_torque, ct_expected) = rmse("computed-torque");
    let (pd, pd_expected) = rmse("pd");
    eprintln!("RMSE (mm): computed torque {computed_torque:?}, PD + G {pd:?}");
    for (printed, expected) in [(&computed_torque, &ct_expected), (&pd, &pd_expected)] {
        assert_eq!(printed.len(), model.fingers().len());
        for (p, e) in printed.iter().zip(expected.iter()) {
            assert!(
                (p - e).abs() < 1e-6 + 1e-6 * e,
                "printed {p} mm, recomputed {e} mm"
            );
        }
    }
    for (ct, pd) in computed_torque.iter().zip(&pd) {
        assert!(*ct < 1.0 && *pd < 1.0, "{ct} mm, {pd} mm");
        assert!(ct < pd, "computed torque {ct} mm, PD {pd} mm");
    }
    fails(
        &["simulate", "seed_hand", "--min-jerk", "0.5"],
        &["--min-jerk", "--target"],
    );
    fails(
        &[
            "simulate",
            "seed_hand",
            "--target",
            &target_text,
            "--min-jerk",
            "0",
        ],
        &["--min-jerk"],
    );
}

/// Without --kp/--kd the PD gains are the model's
/// (`hand_control::model_pd_gains` at ω_n = --omega), said in the output;
/// with gravity compensated the seed finger reaches a set-point at 40 % of
/// every range within 1e-3 rad in 1 s.
#[test]
fn pd_default_gains_come_from_the_model() {
    let model = builtin::load("seed_finger").unwrap();
    let target: Vec<String> = model
        .coordinates()
        .iter()
        .map(|c| {
            format!(
                "{}",
                c.limits.lower + 0.4 * (c.limits.upper - c.limits.lower)
            )
        })
        .collect();
    let dir = scratch("simulate_model_gains");
    let csv = dir.join("pd.csv");
    let out = ok(&[
        "simulate",
        "seed_finger",
        "--duration",
        "1",
        "--dt",
        "1e-3",
        "--target",
        &target.join(","),
        "--gravity-compensation",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.contains("default PD gains from the model, k_p = M_ii ω_n²"),
        "{out}"
    );
    let rows = rows(&std::fs::read_to_string(&csv).unwrap());
    let last = rows.last().unwrap();
    for (i, c) in model.coordinates().iter().enumerate() {
        let goal = c.limits.lower + 0.4 * (c.limits.upper - c.limits.lower);
        assert!(
            (last[1 + i] - goal).abs() < 1e-3,
            "{}: {} vs {goal}",
            c.name,
            last[1 + i]
        );
    }
}
