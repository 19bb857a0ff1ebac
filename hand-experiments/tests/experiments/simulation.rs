//! `run_simulation`: set-point regulation of PD + G(q) (the closed form:
//! with gravity compensated the PD law's only equilibrium is the target),
//! the default gains of `model_pd_gains`, the explicit scheme's sub-steps
//! (k = ⌈dt / h*⌉), the report against its own trajectory, paper 001's
//! fingertip RMSE against a direct sum, and errors naming the field.

use hand_control::trajectory::JointTrajectory;
use hand_control::{model_pd_gains, GainDesign, DEFAULT_DAMPING_RATIO};
use hand_dynamics::{IntegratorKind, Trajectory};
use hand_experiments::simulation::{
    fingertip_rmse, run_simulation, SimulationConfig, SimulationLaw, StepSplit,
};
use hand_experiments::ExperimentError;
use hand_kinematics::{builtin, forward_kinematics, Data};

const TARGET: [f64; 4] = [0.05, 0.5, 0.4, 0.2];

fn pd_to_target() -> SimulationConfig {
    let mut config = SimulationConfig::default();
    config.duration = 1.5;
    config.dt = 1e-4;
    config.target = Some(TARGET.to_vec());
    config.kp = Some(0.05);
    config.kd = Some(0.001);
    config.gravity_compensation = true;
    config
}

#[test]
fn pd_with_gravity_compensation_settles_on_the_target() {
    let model = builtin::seed_finger().unwrap();
    let run = run_simulation(&model, &pd_to_target()).unwrap();
    let r = &run.report;
    for (c, target) in r.final_state.iter().zip(TARGET) {
        assert!(
            (c.q - target).abs() < 2e-3,
            "{}: {} vs {target}",
            c.name,
            c.q
        );
        assert!(c.qd.abs() < 2e-2, "{}: qd {}", c.name, c.qd);
        assert!(c.revolute);
    }
    // The report summarises its trajectory: 1.5 s / 0.1 ms steps, the
    // last sample's state and energies.
    assert_eq!(r.steps, 15_000);
    assert_eq!(run.trajectory.len(), r.steps + 1);
    assert!((r.time - 1.5).abs() < 1e-9);
    let last = run.trajectory.len() - 1;
    assert_eq!(r.final_state[1].q, run.trajectory.q[last][1]);
    assert_eq!(
        r.final_energy,
        [run.trajectory.kinetic[last], run.trajectory.potential[last]]
    );
    assert_eq!(r.law, Some(SimulationLaw::Pd));
    // Both gains given: no default gains, implicit: no step check.
    assert_eq!(r.default_gains, None);
    assert_eq!(r.step_split, StepSplit::Implicit);
    assert!(r.fingertip_rmse.is_none());
    // The text form: the run, then one line per coordinate in degrees.
    let text = r.to_string();
    assert!(
        text.starts_with("model seed_finger: 15000 steps of 0.0001 s (ImplicitVelocity)"),
        "{text}"
    );
    let line = format!("q = {:>10.4} deg", r.final_state[1].q.to_degrees());
    assert!(text.contains(&line), "{text}");
    assert!(!text.contains("fingertip RMSE"), "{text}");
}

#[test]
fn default_gains_are_the_models_at_omega() {
    let model = builtin::seed_finger().unwrap();
    let mut config = pd_to_target();
    config.kp = None;
    config.kd = None;
    config.duration = 0.01;
    let run = run_simulation(&model, &config).unwrap();
    let expected = model_pd_gains(
        &model,
        GainDesign {
            omega: config.omega,
            zeta: DEFAULT_DAMPING_RATIO,
        },
    )
    .unwrap();
    let said = run.report.default_gains.expect("default gains");
    assert_eq!(said.summary, expected.summary());
    assert_eq!(said.warnings, expected.warnings);
}

#[test]
fn an_explicit_step_above_the_bound_is_split_below_it() {
    let model = builtin::seed_finger().unwrap();
    let mut config = pd_to_target();
    config.integrator = IntegratorKind::Rk4;
    config.kp = Some(50.0);
    config.kd = Some(0.5);
    config.dt = 0.01;
    config.duration = 0.05;
    let run = run_simulation(&model, &config).unwrap();
    let StepSplit::Split { bound, substeps } = run.report.step_split else {
        panic!("{:?}", run.report.step_split)
    };
    assert!(bound < config.dt, "{bound}");
    assert_eq!(substeps, (config.dt / bound).ceil() as usize);
    // Recorded every dt all the same.
    assert_eq!(run.report.steps, 5);
    assert!(run.trajectory.q.iter().flatten().all(|q| q.is_finite()));
}

#[test]
fn fingertip_rmse_is_the_root_mean_square_tip_distance() {
    let model = builtin::seed_finger().unwrap();
    let q0 = model.neutral().as_slice().to_vec();
    let path = JointTrajectory::rest_to_rest(&model, &q0, &TARGET, 0.0, 0.1).unwrap();
    // A run that stays at q0 while the reference moves away.
    let mut run = Trajectory::with_capacity(&model, 11);
    for k in 0..=10 {
        run.time.push(0.01 * k as f64);
        run.q.push(q0.clone());
    }
    let rmse = fingertip_rmse(&model, &run, &path).unwrap();
    let tip = model.fingers()[0].tip_frame;
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q0).unwrap();
    let p0 = data.frame_poses[tip].translation.vector;
    let n = model.nq();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut sum = 0.0;
    for &t in &run.time {
        path.trajectory()
            .sample(t, &mut q, &mut qd, &mut qdd)
            .unwrap();
        forward_kinematics(&model, &mut data, &q).unwrap();
        sum += (data.frame_poses[tip].translation.vector - p0).norm_squared();
    }
    let expected = (sum / 11.0).sqrt();
    assert!(expected > 1e-3, "{expected}");
    assert!(
        (rmse[0] - expected).abs() < 1e-12,
        "{} vs {expected}",
        rmse[0]
    );
    // Following the reference exactly: zero.
    let mut exact = run.clone();
    for (t, q_k) in exact.time.iter().zip(&mut exact.q) {
        path.trajectory()
            .sample(*t, q_k, &mut qd, &mut qdd)
            .unwrap();
    }
    assert!(fingertip_rmse(&model, &exact, &path).unwrap()[0] < 1e-12);
}

#[test]
fn a_min_jerk_run_tracks_its_path_within_a_millimetre() {
    let model = builtin::seed_finger().unwrap();
    let mut config = pd_to_target();
    config.law = SimulationLaw::ComputedTorque;
    config.min_jerk = Some(0.5);
    config.duration = 0.6;
    let run = run_simulation(&model, &config).unwrap();
    let rmse = run.report.fingertip_rmse.expect("rmse");
    assert_eq!(rmse.len(), model.fingers().len());
    assert!(rmse.iter().all(|r| r.rmse < 1e-3), "{rmse:?}");
}

#[test]
fn bad_fields_are_errors_naming_them() {
    let model = builtin::seed_finger().unwrap();
    let fails = |edit: &dyn Fn(&mut SimulationConfig)| {
        let mut config = pd_to_target();
        edit(&mut config);
        run_simulation(&model, &config).unwrap_err()
    };
    for (e, field) in [
        (fails(&|c| c.dt = 0.0), "dt"),
        (fails(&|c| c.duration = f64::NAN), "duration"),
        (fails(&|c| c.kp = Some(-1.0)), "kp"),
        (
            fails(&|c| c.constant_torque = Some(vec![0.0; 3])),
            "constant_torque",
        ),
        (fails(&|c| c.target = Some(vec![0.0; 2])), "target"),
        (fails(&|c| c.q0 = Some(vec![0.0, 3.0, 0.0, 0.0])), "q0"),
        (
            fails(&|c| {
                c.target = None;
                c.min_jerk = Some(0.1)
            }),
            "min_jerk",
        ),
        (
            fails(&|c| {
                c.law = SimulationLaw::Pid;
                c.ki = -1.0
            }),
            "pid gains",
        ),
    ] {
        assert_eq!(e.input(), field, "{e}");
    }
    assert!(matches!(
        fails(&|c| c.dt = -1.0),
        ExperimentError::Input { input: "dt", .. }
    ));
}
