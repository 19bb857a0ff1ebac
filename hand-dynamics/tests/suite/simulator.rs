//! The simulator: what it records, its CSV and JSON export, the grasp energy
//! of a run against a hand computation, and its errors.

use hand_dynamics::{IntegratorKind, Simulator, Trajectory};
use hand_kinematics::Pose;
use hand_kinematics::{builtin, JointSpec, LinkInertia, Model, ModelBuilder};
use nalgebra::{Matrix3, Vector3};

/// One hinge about the vertical z axis (gravity does no work), a body of
/// mass m with its centre r off the axis and I_zz about its centre:
/// I = I_zz + m r².
fn turntable() -> (Model, f64) {
    let (mass, r, izz) = (0.3, 0.04, 2e-4);
    let mut b = ModelBuilder::new("turntable");
    let mut spec = JointSpec::revolute("spin", None, Pose::identity(), Vector3::z(), -100.0, 100.0);
    spec.inertia = LinkInertia {
        mass,
        com: Vector3::new(r, 0.0, 0.0),
        inertia: Matrix3::from_diagonal(&Vector3::new(1e-4, 1e-4, izz)),
    };
    b.add_joint(spec).unwrap();
    (b.build().unwrap(), izz + mass * r * r)
}

#[test]
fn constant_torque_grasp_energy_matches_the_hand_computation() {
    // q̈ = τ / I, q̇ = τ t / I, so E = ∫₀ᵀ τ q̇ dt = τ² T² / (2 I), which is
    // also the kinetic energy at T (work–energy theorem).
    let (model, inertia) = turntable();
    let (tau, duration) = (0.02, 0.5);
    for kind in [IntegratorKind::Rk4, IntegratorKind::SemiImplicitEuler] {
        let mut sim = Simulator::new(model.clone(), kind, 1e-3).unwrap();
        let traj = sim.run(duration, |_, _, _, t| t[0] = tau).unwrap();
        let by_hand = tau * tau * duration * duration / (2.0 * inertia);
        let energy = traj.grasp_energy(&model).unwrap();
        assert!(
            (energy - by_hand).abs() < 1e-10 * by_hand,
            "{kind:?}: {energy} vs {by_hand}"
        );
        let kinetic = *traj.kinetic.last().unwrap();
        assert!(
            (kinetic - by_hand).abs() < 1e-10 * by_hand,
            "{kind:?}: T = {kinetic}"
        );
        assert!(traj.potential.iter().all(|v| v.abs() < 1e-15));
        // The velocity is exact for both schemes under a constant q̈.
        assert!((sim.qd()[0] - tau * duration / inertia).abs() < 1e-10);
    }
}

#[test]
fn recorded_trajectory_has_one_sample_per_step_plus_the_start() {
    let model = builtin::seed_finger().unwrap();
    let nq = model.nq();
    let mut sim = Simulator::new(model, IntegratorKind::Rk4, 2e-3).unwrap();
    let mut calls = Vec::new();
    let traj = sim
        .run(0.1, |t, q, qd, tau| {
            calls.push((t, q.len(), qd.len()));
            tau[1] = 0.05;
        })
        .unwrap();
    assert_eq!(traj.len(), 51);
    assert_eq!(calls.len(), 51);
    for (k, t) in traj.time.iter().enumerate() {
        assert!((t - k as f64 * 2e-3).abs() < 1e-12);
        assert!((calls[k].0 - t).abs() < 1e-15 && calls[k].1 == nq && calls[k].2 == nq);
    }
    for series in [&traj.q, &traj.qd, &traj.tau] {
        assert_eq!(series.len(), 51);
        assert!(series.iter().all(|row| row.len() == nq));
    }
    assert_eq!(traj.kinetic.len(), 51);
    assert_eq!(traj.potential.len(), 51);
    assert_eq!(traj.tau[7], vec![0.0, 0.05, 0.0, 0.0]);
    assert_eq!(traj.q[50], sim.q());
    assert!((sim.time() - 0.1).abs() < 1e-12);
    // The run started from rest: T = 0 at sample 0, then it moves (by 0.1 s
    // the finger has reached its stops and rests there again).
    assert_eq!(traj.kinetic[0], 0.0);
    assert!(traj.kinetic[10] > 1e-6, "T = {}", traj.kinetic[10]);
    // A second run continues from where the first stopped.
    let more = sim.run(0.01, |_, _, _, _| {}).unwrap();
    assert!((more.time[0] - 0.1).abs() < 1e-12);
    assert_eq!(more.q[0], traj.q[50]);
}

#[test]
fn csv_has_the_header_and_one_row_per_sample() {
    let model = builtin::seed_finger().unwrap();
    let mut sim = Simulator::new(model.clone(), IntegratorKind::SemiImplicitEuler, 1e-3).unwrap();
    let traj = sim.run(0.02, |_, q, _, tau| tau[2] = -0.5 * q[2]).unwrap();
    let mut out = Vec::new();
    traj.to_csv(&mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + traj.len());
    let header: Vec<&str> = lines[0].split(',').collect();
    let names: Vec<&str> = model
        .coordinates()
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    let mut expected = vec!["time".to_string()];
    for prefix in ["q", "qd", "tau"] {
        expected.extend(names.iter().map(|n| format!("{prefix}_{n}")));
    }
    expected.push("kinetic".into());
    expected.push("potential".into());
    assert_eq!(header, expected);
    for (k, line) in lines[1..].iter().enumerate() {
        let values: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(values.len(), header.len());
        assert_eq!(values[0], traj.time[k]);
        assert_eq!(values[1..5], traj.q[k][..]);
        assert_eq!(values[5..9], traj.qd[k][..]);
        assert_eq!(values[9..13], traj.tau[k][..]);
        assert_eq!(values[13], traj.kinetic[k]);
        assert_eq!(values[14], traj.potential[k]);
    }
}

#[test]
fn json_round_trip() {
    let model = builtin::seed_finger_coupled().unwrap();
    let mut sim = Simulator::new(model, IntegratorKind::Rk4, 1e-3).unwrap();
    let traj = sim.run(0.03, |t, _, _, tau| tau[0] = 0.1 * t).unwrap();
    let back = Trajectory::from_json(&traj.to_json().unwrap()).unwrap();
    assert_eq!(back.coordinates, traj.coordinates);
    assert_eq!(back.len(), traj.len());
    let close = |a: &[f64], b: &[f64]| {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| (x - y).abs() <= 1e-15 * x.abs().max(1e-300))
    };
    assert!(close(&back.time, &traj.time));
    assert!(close(&back.kinetic, &traj.kinetic));
    assert!(close(&back.potential, &traj.potential));
    for k in 0..traj.len() {
        assert!(close(&back.q[k], &traj.q[k]));
        assert!(close(&back.qd[k], &traj.qd[k]));
        assert!(close(&back.tau[k], &traj.tau[k]));
    }
    // A JSON whose rows do not match its coordinates is refused.
    let mut broken = traj.clone();
    broken.q[3].pop();
    let err = Trajectory::from_json(&broken.to_json().unwrap())
        .unwrap_err()
        .to_string();
    assert!(err.contains("trajectory q[3]"), "{err}");
    assert!(Trajectory::from_json("{")
        .unwrap_err()
        .to_string()
        .contains("trajectory JSON"));
}

#[test]
fn csv_round_trip_is_exact_and_bad_lines_are_named() {
    let model = builtin::seed_finger_coupled().unwrap();
    let mut sim = Simulator::new(model, IntegratorKind::Rk4, 1e-3).unwrap();
    let traj = sim.run(0.03, |t, _, _, tau| tau[0] = 0.1 * t).unwrap();
    let mut bytes = Vec::new();
    traj.to_csv(&mut bytes).unwrap();
    let text = String::from_utf8(bytes).unwrap();
    assert_eq!(Trajectory::from_csv(&text, "run.csv").unwrap(), traj);
    let mut lines: Vec<&str> = text.lines().collect();
    lines[4] = "0.003,1,2";
    let err = Trajectory::from_csv(&lines.join("\n"), "run.csv")
        .unwrap_err()
        .to_string();
    assert!(err.contains("run.csv") && err.contains("line 5"), "{err}");
    let err = Trajectory::from_csv("time,q_a,qd_b,tau_a,kinetic,potential\n", "run.csv")
        .unwrap_err()
        .to_string();
    assert!(err.contains("line 1"), "{err}");
    let err = Trajectory::from_csv(&text.replacen("0.001,", "x,", 1), "run.csv")
        .unwrap_err()
        .to_string();
    assert!(err.contains("column 1 `x`"), "{err}");
}

#[test]
fn bad_simulator_input_is_named() {
    let model = builtin::seed_finger().unwrap();
    let msg = |e: hand_dynamics::DynamicsError| e.to_string();
    assert!(
        msg(Simulator::new(model.clone(), IntegratorKind::Rk4, 0.0).unwrap_err()).contains("dt")
    );
    assert!(
        msg(Simulator::new(model.clone(), IntegratorKind::Rk4, f64::NAN).unwrap_err())
            .contains("dt")
    );
    let mut sim = Simulator::new(model, IntegratorKind::Rk4, 1e-3).unwrap();
    assert!(msg(sim.step(&[0.0; 3]).unwrap_err()).contains("tau"));
    assert!(msg(sim.step(&[f64::NAN, 0.0, 0.0, 0.0]).unwrap_err()).contains("tau"));
    assert_eq!(sim.time(), 0.0);
    let err = msg(sim.run(0.01, |_, _, _, tau| tau[1] = f64::NAN).unwrap_err());
    assert!(err.contains("controller torque tau"), "{err}");
    assert!(msg(sim.run(0.0, |_, _, _, _| {}).unwrap_err()).contains("duration"));
    assert!(msg(sim.run(1e-4, |_, _, _, _| {}).unwrap_err()).contains("duration"));
    let err = msg(sim
        .set_state(&[0.0, -0.5, 0.0, 0.0], &[0.0; 4])
        .unwrap_err());
    assert!(err.contains("coordinate `j2`"), "{err}");
    assert!(msg(sim.set_state(&[0.0; 4], &[0.0; 2]).unwrap_err()).contains("qd"));
}

/// Work–energy balance of a recorded run on the seed finger (no passive
/// damping, stops not reached): T + V changes by the work of the held
/// torques Σ τₖ·(qₖ₊₁ − qₖ) up to RK4's O(dt⁴) error, and by the trapezoidal
/// grasp energy ∫ τ q̇ dt up to an O(dt) error (the held torque changes at
/// every step).
#[test]
fn applied_work_and_grasp_energy_match_the_change_of_mechanical_energy() {
    let model = builtin::seed_finger().unwrap();
    let lo = model.lower_limits();
    let up = model.upper_limits();
    let mid: Vec<f64> = (0..4).map(|i| 0.5 * (lo[i] + up[i])).collect();
    let (mut exact_gaps, mut trapezoid_gaps) = (Vec::new(), Vec::new());
    for dt in [2e-3, 1e-3, 5e-4] {
        let mut sim = Simulator::new(model.clone(), IntegratorKind::Rk4, dt).unwrap();
        sim.set_state(&mid, &[0.0; 4]).unwrap();
        // Gravity compensation, a soft PD about the middle and a small
        // excitation, scaled per joint by the diagonal of M (the distal link
        // weighs 5 g): q̈ᵢ ≈ −25 (qᵢ − midᵢ) − 2 q̇ᵢ + 3 sin(10 t + i).
        let mut gdata = hand_dynamics::DynamicsData::new(&model);
        let traj = sim
            .run(0.2, |t, q, qd, tau| {
                let inertia: Vec<f64> = {
                    let m = hand_dynamics::crba(&model, &mut gdata, q).unwrap();
                    (0..4).map(|i| m[(i, i)]).collect()
                };
                let g = hand_dynamics::gravity(&model, &mut gdata, q).unwrap();
                for i in 0..4 {
                    let wanted =
                        -25.0 * (q[i] - mid[i]) - 2.0 * qd[i] + 3.0 * (10.0 * t + i as f64).sin();
                    tau[i] = g[i] + inertia[i] * wanted;
                }
            })
            .unwrap();
        for (k, q) in traj.q.iter().enumerate() {
            for i in 0..4 {
                assert!(q[i] > lo[i] && q[i] < up[i], "stop reached at sample {k}");
            }
        }
        let n = traj.len() - 1;
        let mechanical = traj.kinetic[n] + traj.potential[n] - traj.kinetic[0] - traj.potential[0];
        let work = traj.applied_work().unwrap();
        let trapezoid = traj.grasp_energy(&model).unwrap();
        assert!(work.abs() > 1e-5, "the torques did work: {work}");
        assert!(
            (work - mechanical).abs() < 1e-6 * work.abs(),
            "dt {dt}: {work} vs {mechanical}"
        );
        assert!((trapezoid - mechanical).abs() < 1e-2 * work.abs());
        exact_gaps.push((work - mechanical).abs());
        trapezoid_gaps.push((trapezoid - mechanical).abs());
    }
    for w in exact_gaps.windows(2) {
        assert!(
            w[0] / w[1] > 10.0,
            "held-torque work gaps {exact_gaps:?} {trapezoid_gaps:?}"
        );
    }
    for w in trapezoid_gaps.windows(2) {
        assert!(
            (1.6..2.4).contains(&(w[0] / w[1])),
            "trapezoid gaps {trapezoid_gaps:?}"
        );
    }
}

#[test]
fn substeps_equal_a_finer_step_sampled_every_dt() {
    // Four sub-steps of 0.25 ms with the controller at each of them are the
    // run at 0.25 ms, recorded every fourth sample.
    let model = builtin::seed_finger().unwrap();
    let pd = |_t: f64, q: &[f64], qd: &[f64], tau: &mut [f64]| {
        for i in 0..q.len() {
            tau[i] = 0.5 * (0.4 - q[i]) - 0.01 * qd[i];
        }
    };
    let mut coarse = Simulator::new(model.clone(), IntegratorKind::Rk4, 1e-3).unwrap();
    coarse.set_substeps(4).unwrap();
    assert!(coarse.set_substeps(0).is_err());
    assert_eq!(coarse.substeps(), 4);
    let a = coarse.run(0.05, pd).unwrap();
    let mut fine = Simulator::new(model, IntegratorKind::Rk4, 2.5e-4).unwrap();
    let b = fine.run(0.05, pd).unwrap();
    assert_eq!(a.len(), 51);
    for (j, q) in a.q.iter().enumerate() {
        assert_eq!(q, &b.q[4 * j], "sample {j}");
    }
}
