//! A caller's own law in the grasp protocol: any `hand_control::Controller`
//! with any reference schedule drives the simulated hand. Checked against
//! what the law must do, not against the trial's own code: computed torque
//! tracks the closed-form minimum-jerk close q(t) = q₀ + (q₁ − q₀)(10s³ −
//! 15s⁴ + 6s⁵), s = t/T, before a finger touches; a schedule that closes
//! one finger moves that finger only; a law that holds the object passes
//! the pushes where a limp one (τ = 0) does not.

use hand_control::{ComputedTorque, Controller, Reference, State};
use hand_dynamics::DynamicsData;
use hand_kinematics::Model;
use hand_sim::grasp::{run_grasp_trial_with_law, GraspConfig, GraspPlacement, TrialPhase};
use hand_sim::grasp_law::{ClosingSchedule, GraspLaw, ScheduleView};
use hand_sim::{builtin_objects, GraspTrial, SimError};
use nalgebra::Vector3;

fn computed_torque(model: &Model) -> ComputedTorque {
    ComputedTorque::critically_damped(model, 30.0).unwrap()
}

/// A law with no torque at all.
struct Limp;

impl Controller for Limp {
    fn torque(
        &mut self,
        _: &Model,
        _: &mut DynamicsData,
        _: &State<'_>,
        _: &Reference,
        tau: &mut [f64],
    ) -> hand_control::Result<()> {
        tau.fill(0.0);
        Ok(())
    }

    fn name(&self) -> &'static str {
        "limp"
    }
}

#[test]
fn computed_torque_tracks_the_minimum_jerk_close_until_contact() {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("rubber-ball").unwrap();
    let placement = GraspPlacement::new(&model, &object).unwrap();
    let config = GraspConfig::default();
    let duration = config.close_duration;
    let schedule = ClosingSchedule::new(&model, &placement, duration).unwrap();
    let law = GraspLaw::new(Box::new(computed_torque(&model)), Box::new(schedule));
    let mut trial = GraspTrial::with_law(&model, &object, &placement, &config, law).unwrap();
    assert_eq!(trial.law_name(), "computed-torque");
    let (open, closed) = (&placement.open, &placement.closed);
    let mut worst = 0.0_f64;
    let mut free_steps = 0;
    for _ in 0..(duration / config.dt) as usize {
        trial.step(&Vector3::zeros()).unwrap();
        let fingers = trial.contacts().links().iter();
        if fingers
            .filter(|l| l.part.finger.is_some())
            .any(|l| l.touching())
        {
            break;
        }
        free_steps += 1;
        let sample = trial.sample(TrialPhase::Close);
        let s = (sample.time / duration).min(1.0);
        let shape = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
        for i in 0..model.nq() {
            let expected = open[i] + (closed[i] - open[i]) * shape;
            worst = worst.max((sample.q[i] - expected).abs());
        }
    }
    eprintln!("free close: {free_steps} steps, largest tracking error {worst:.2e} rad");
    assert!(free_steps >= 100, "touched after {free_steps} steps");
    let travel = (0..model.nq())
        .map(|i| (closed[i] - open[i]).abs())
        .fold(0.0, f64::max);
    assert!(worst < 0.02 * travel, "error {worst} rad of {travel} rad");
}

#[test]
fn a_schedule_of_ones_own_closes_only_the_finger_it_names() {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("rubber-ball").unwrap();
    let mut placement = GraspPlacement::new(&model, &object).unwrap();
    // The ball 15 mm further proximal, on the palm proper: at the protocol's
    // place it straddles the palm's edge and the finger bases and rolls onto
    // the open fingers, whose deflection under it would hide a finger the
    // law closed by mistake.
    placement.object_pose.translation.vector -= 0.015 * placement.distal;
    let config = {
        let mut c = GraspConfig::default();
        c.push_duration = 0.1;
        c
    };
    let index = model
        .fingers()
        .iter()
        .position(|f| f.name == "index")
        .unwrap();
    let moved: Vec<usize> = model.fingers()[index].coordinates.clone();
    let targets: Vec<f64> = (0..model.nq())
        .map(|i| {
            if moved.contains(&i) {
                placement.open[i] + 0.3 * (placement.closed[i] - placement.open[i])
            } else {
                placement.open[i]
            }
        })
        .collect();
    let goal = targets.clone();
    let schedule = move |_: &ScheduleView<'_>, reference: &mut Reference| {
        reference.q.copy_from_slice(&goal);
        reference.qd.fill(0.0);
        reference.qdd.fill(0.0);
        Ok::<(), SimError>(())
    };
    let law =
        GraspLaw::new(Box::new(computed_torque(&model)), Box::new(schedule)).named("index-only");
    let outcome = run_grasp_trial_with_law(&model, &object, &placement, &config, law).unwrap();
    assert_eq!(outcome.controller, "index-only");
    assert_eq!(outcome.stiffness, None);
    let hold = outcome
        .samples
        .iter()
        .rfind(|s| s.phase == TrialPhase::Hold)
        .unwrap();
    // The index reaches its target; the others stay open but for the
    // ball's weight on them.
    for (i, (q, target)) in hold.q.iter().zip(&targets).enumerate() {
        let tolerance = if moved.contains(&i) { 0.01 } else { 0.1 };
        assert!(
            (q - target).abs() < tolerance,
            "coordinate {i}: q = {q}, target {target} (index moves: {})",
            moved.contains(&i)
        );
    }
    assert!(moved
        .iter()
        .any(|&i| (targets[i] - placement.open[i]).abs() > 0.1));
}

#[test]
fn a_law_that_grips_holds_where_a_limp_hand_drops_the_object() {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("rubber-ball").unwrap();
    let placement = GraspPlacement::new(&model, &object).unwrap();
    let config = {
        let mut c = GraspConfig::default();
        c.push_duration = 0.5;
        c
    };
    let run = |controller: Box<dyn Controller + Send>| {
        let schedule = ClosingSchedule::new(&model, &placement, config.close_duration).unwrap();
        let law = GraspLaw::new(controller, Box::new(schedule));
        run_grasp_trial_with_law(&model, &object, &placement, &config, law).unwrap()
    };
    let gripping = run(Box::new(computed_torque(&model)));
    let limp = run(Box::new(Limp));
    eprintln!(
        "computed torque: held {} ({:.1} mm); limp: held {} ({:.1} mm, {:?})",
        gripping.held,
        gripping.displacement * 1e3,
        limp.held,
        limp.displacement * 1e3,
        limp.failed_push
    );
    assert!(gripping.held, "{:?}", gripping.failed_push);
    assert!(!limp.held);
    assert!(limp.displacement >= 0.05);
}

/// A law that refuses every state as too short.
struct Refusing;

impl Controller for Refusing {
    fn torque(
        &mut self,
        _: &Model,
        _: &mut DynamicsData,
        _: &State<'_>,
        _: &Reference,
        _: &mut [f64],
    ) -> hand_control::Result<()> {
        Err(hand_control::InputError::LengthMismatch {
            what: "q".into(),
            unit: None,
            expected: 99,
            got: 11,
        }
        .into())
    }

    fn name(&self) -> &'static str {
        "refusing"
    }
}

#[test]
fn a_laws_length_mismatch_stops_the_trial_as_an_input_error() {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("rubber-ball").unwrap();
    let placement = GraspPlacement::new(&model, &object).unwrap();
    let schedule = ClosingSchedule::new(&model, &placement, 0.5).unwrap();
    let law = GraspLaw::new(Box::new(Refusing), Box::new(schedule));
    let error = run_grasp_trial_with_law(&model, &object, &placement, &GraspConfig::default(), law)
        .unwrap_err();
    // A length mismatch is matched as in hand-control, whichever law found
    // it, and is the error's source.
    assert!(
        matches!(
            error,
            SimError::Input(hand_control::InputError::LengthMismatch {
                expected: 99,
                got: 11,
                ..
            })
        ),
        "{error}"
    );
    let source = std::error::Error::source(&error)
        .and_then(|s| s.downcast_ref::<hand_control::InputError>())
        .expect("the input error is the source");
    assert!(matches!(
        source,
        hand_control::InputError::LengthMismatch { .. }
    ));
    assert!(
        error.to_string().contains("q has length 11, expected 99"),
        "{error}"
    );
}

#[test]
fn a_schedules_error_stops_the_trial_with_its_message() {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("rubber-ball").unwrap();
    let placement = GraspPlacement::new(&model, &object).unwrap();
    let failing = |view: &ScheduleView<'_>, _: &mut Reference| {
        if view.time > 0.01 {
            return Err(SimError::InvalidGrasp {
                what: "glove stream".into(),
                reason: "ended".into(),
            });
        }
        Ok(())
    };
    let law = GraspLaw::new(Box::new(computed_torque(&model)), Box::new(failing));
    let error = run_grasp_trial_with_law(&model, &object, &placement, &GraspConfig::default(), law)
        .unwrap_err()
        .to_string();
    assert!(error.contains("glove stream"), "{error}");
    assert!(ClosingSchedule::new(&model, &placement, 0.5)
        .unwrap()
        .with_squeeze(f64::NAN, 0.5)
        .is_err());
}
