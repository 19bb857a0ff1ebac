//! The current-feedback grasp law of paper 003 on its own: its time
//! semantics, its refusal of bad parameters, and the contact detector it
//! runs on the current samples. The law closing on a simulated finger is
//! tested with the experiment
//! (`hand-experiments/tests/experiments/current_feedback_loop.rs`).

use hand_control::current_feedback::{
    calibrate_motor, modular_hand_motor, ContactDetector, CurrentFeedbackConfig,
    CurrentFeedbackGrasp, DetectorState,
};
use hand_dynamics::actuator::CurrentCalibration;

/// The paper's procedure on the modular hand's motor stalled at a 76 mm
/// lever arm without load: F(I) = η N (K_t I − τ_f) / r, up to 6.6 N.
fn calibration() -> CurrentCalibration {
    let motor = modular_hand_motor();
    calibrate_motor(&motor, 12.0, 0.0, |i| {
        (motor.joint_torque(i, 0.0) / 0.076).max(0.0)
    })
    .unwrap()
    .calibration
}

/// Same time: same voltage, state unchanged; earlier time: an error until
/// reset.
#[test]
fn time_semantics_follow_the_controller_contract() {
    let cal = calibration();
    let mut g = CurrentFeedbackGrasp::new(CurrentFeedbackConfig::modular_hand(1.0), cal).unwrap();
    for k in 0..40 {
        g.update(k as f64 * 1e-3, 0.25).unwrap();
    }
    let angle = g.estimated_angle();
    assert_eq!(g.update(0.039, 0.9).unwrap(), 9.0);
    assert_eq!(g.estimated_angle(), angle);
    let e = g.update(0.01, 0.25).unwrap_err().to_string();
    assert!(e.contains("current loop time"), "{e}");
    assert!(g
        .update(0.05, f64::NAN)
        .unwrap_err()
        .to_string()
        .contains("measured motor current"));
    g.reset();
    assert_eq!(g.update(0.0, 0.25).unwrap(), 9.0);
    assert_eq!(g.estimated_angle(), 0.0);
}

/// An edit of a valid configuration that makes one item bad.
type ConfigEdit = &'static dyn Fn(&mut CurrentFeedbackConfig);

/// Every parameter of the law and of its detector is checked by name.
#[test]
fn bad_parameters_are_named() {
    let cal = calibration();
    let err = |edit: &dyn Fn(&mut CurrentFeedbackConfig)| {
        let mut c = CurrentFeedbackConfig::modular_hand(1.0);
        edit(&mut c);
        CurrentFeedbackGrasp::new(c, cal.clone())
            .unwrap_err()
            .to_string()
    };
    let cases: [(ConfigEdit, &str); 15] = [
        (&|c| c.supply_voltage = 0.0, "supply voltage"),
        (&|c| c.closing_voltage = 15.0, "closing voltage"),
        (&|c| c.release_voltage = f64::NAN, "release voltage"),
        (&|c| c.release_duration = -1.0, "release duration"),
        (&|c| c.target_force = -1.0, "target force"),
        (&|c| c.target_force = 50.0, "desired fingertip force"),
        (&|c| c.kp = -1.0, "current loop gain kp"),
        (&|c| c.ki = 0.0, "current loop gain ki"),
        (&|c| c.holding_band = 0.0, "holding band"),
        (&|c| c.force_ramp_time = -0.1, "force ramp time"),
        (&|c| c.jump_threshold = 0.0, "contact jump threshold"),
        (
            &|c| c.baseline_smoothing = 2.0,
            "contact baseline smoothing",
        ),
        (&|c| c.warmup_samples = 0, "contact warmup samples"),
        (&|c| c.confirm_samples = 0, "contact confirm samples"),
        (
            &|c| c.current_filter_time_constant = f64::INFINITY,
            "current filter time constant",
        ),
    ];
    for (edit, item) in cases {
        let e = err(edit);
        assert!(e.contains(item), "{item}: {e}");
    }
}

/// A closing finger: start-up spike, free motion at ~160 mA with ±4 mA
/// ripple, a slow drift to ~180 mA, one noise spike, then contact and a
/// current ramp.
#[test]
fn contact_detector_finds_the_current_jump() {
    let ripple = |k: usize| 0.004 * ((k as f64) * 1.7).sin();
    let mut stream = vec![0.40, 0.35];
    stream.extend((0..300).map(|k| 0.160 + 0.02 * k as f64 / 300.0 + ripple(k)));
    stream[150] += 0.05; // a single spike: not contact
    let contact_at = stream.len();
    stream.extend((0..50).map(|k| 0.185 + 0.004 * k as f64));
    let mut detector = ContactDetector::new(0.02, 0.05, 5, 3).unwrap();
    let states: Vec<DetectorState> = stream
        .iter()
        .map(|&i| detector.update(i).unwrap())
        .collect();
    assert!(states[..5].iter().all(|s| *s == DetectorState::Warmup));
    let first = states
        .iter()
        .position(|s| *s == DetectorState::Contact)
        .unwrap();
    // The ramp exceeds the baseline by 20 mA after a few samples; 3 confirm.
    assert!(
        first > contact_at && first < contact_at + 12,
        "first {first}, contact {contact_at}"
    );
    assert!(states[first..].iter().all(|s| *s == DetectorState::Contact));
    // The baseline followed the drift (it was ~0.18 A when contact came).
    assert!(
        (detector.baseline() - 0.18).abs() < 0.01,
        "{}",
        detector.baseline()
    );
    detector.reset();
    assert!(!detector.in_contact());
    assert_eq!(detector.update(0.2).unwrap(), DetectorState::Warmup);
    assert!(detector.update(f64::NAN).is_err());
    assert!(ContactDetector::new(0.0, 0.1, 1, 1).is_err());
    assert!(ContactDetector::new(0.01, 1.5, 1, 1).is_err());
}
