//! The current-feedback grasp of paper 003 on the DC-motor finger plant of
//! `modular_hand` closing on a compliant object
//! ([`run_current_feedback_grasp`]): contact timing, the ω(C)·T_d angle
//! estimate, the held force against F_d, free closing without false
//! contacts, parameter errors and allocation-free updates.

use hand_control::current_feedback::{
    modular_hand_motor, CurrentFeedbackConfig, CurrentFeedbackGrasp, GraspPhase,
};
use hand_experiments::current_grasp::{
    calibrate_plant, no_load_table, published_calibration, run_current_feedback_grasp,
    CurrentGraspTiming, CurrentGraspTrace, CurrentSensor, FingerPlantConfig, MotorFingerPlant,
};
use nalgebra::Vector3;

fn plant_with(config: &FingerPlantConfig, gravity: bool) -> MotorFingerPlant {
    let mut model = hand_kinematics::builtin::modular_hand().unwrap();
    if !gravity {
        model.set_gravity(Vector3::zeros()).unwrap();
    }
    MotorFingerPlant::new(model, modular_hand_motor(), config).unwrap()
}

fn object(stiffness: f64, angle_deg: f64) -> FingerPlantConfig {
    let mut config = FingerPlantConfig::modular_hand();
    config.object_stiffness = stiffness;
    config.contact_angle = angle_deg.to_radians();
    config
}

/// `duration` s at 1 kHz, no release.
fn timing(duration: f64) -> CurrentGraspTiming {
    let mut timing = CurrentGraspTiming::default();
    timing.duration = duration;
    timing.control_period = 1e-3;
    timing.release_time = None;
    timing
}

/// Calibrates the plant the paper's way, closes with target `force`.
fn grasp_run(
    config: &FingerPlantConfig,
    gravity: bool,
    force: f64,
    seed: u64,
    duration: f64,
) -> (MotorFingerPlant, CurrentFeedbackGrasp, CurrentGraspTrace) {
    let mut plant = plant_with(config, gravity);
    let fit = calibrate_plant(&plant, 12.0).unwrap();
    let mut grasp =
        CurrentFeedbackGrasp::new(CurrentFeedbackConfig::modular_hand(force), fit.calibration)
            .unwrap();
    let run = run_current_feedback_grasp(
        &mut plant,
        &mut grasp,
        &mut CurrentSensor::wcs2801_like(seed),
        &timing(duration),
    )
    .unwrap();
    (plant, grasp, run)
}

/// The fitted cubic reproduces the plant's stall law at currents between
/// the 20 calibration points (an independent evaluation of
/// η N (K_t I − τ_f) − G over r).
#[test]
fn calibration_of_the_plant_reproduces_its_stall_law() {
    let plant = plant_with(&FingerPlantConfig::modular_hand(), true);
    let fit = calibrate_plant(&plant, 12.0).unwrap();
    let p = *plant.motor().parameters();
    let g = plant.gravity_at_contact();
    assert!(g > 0.0, "the index flexes against gravity: G = {g}");
    for k in 0..50 {
        let i = 0.1 + 0.6 * k as f64 / 49.0;
        let by_hand =
            ((p.gear_efficiency * p.gear_ratio * (p.torque_constant * i - p.static_friction) - g)
                / plant.lever_arm())
            .max(0.0);
        let fitted = fit.calibration.force(i);
        assert!(
            (fitted - by_hand).abs() < 1e-9,
            "{i} A: {fitted} vs {by_hand}"
        );
    }
    // Our Table 2 at 9 V: the paper's row is 242 mA, 57 °/s.
    let (_, current, speed) = no_load_table(&plant)[2];
    assert!((current - 0.240).abs() < 1e-3 && (speed.to_degrees() - 57.3).abs() < 0.1);
}

/// The onset the loop reports (first sample of the confirming jump run)
/// lags the true first penetration by less than 5 ms, the confirmation by
/// less than 8 ms, and never precedes it, for k ≥ 2·10³ N/m (we get 4.2 and
/// 6.2 ms at 2·10³, 2.2 and 4.2 ms at 2·10⁴). A softer object loads the
/// motor more slowly (the current rises as k r² ω / (η K)), so the 40 mA
/// jump comes later: < 10 and < 12 ms at 500 N/m (we get 6.2 and 8.2 ms).
#[test]
fn contact_is_detected_within_8_ms_of_the_true_contact() {
    for (stiffness, seed, onset_max, detect_max) in [
        (2e3, 1, 0.005, 0.008),
        (2e4, 2, 0.005, 0.008),
        (5e2, 3, 0.010, 0.012),
    ] {
        let (_, _, run) = grasp_run(&object(stiffness, 30.0), true, 1.0, seed, 0.8);
        let (t_true, _) = run.true_contact.expect("the finger reaches the object");
        let contact = run.contact.expect("contact detected");
        let onset_lag = contact.onset_time - t_true;
        let detect_lag = contact.detected_time - t_true;
        println!("k = {stiffness}: onset lag {onset_lag:.4} s, detection lag {detect_lag:.4} s");
        assert!(
            (0.0..onset_max).contains(&onset_lag),
            "k = {stiffness}: onset lag {onset_lag} s"
        );
        assert!(
            (0.0..detect_max).contains(&detect_lag),
            "k = {stiffness}: detection lag {detect_lag} s"
        );
    }
}

/// θ̂ = Σ ω(C) Δt at the onset against the true travel at first
/// penetration. Without gravity the finger runs at the calibration's
/// no-load condition and θ̂ is within 1.5 % (the start-up transient and the
/// onset lag). With the model's gravity the index flexes against a
/// 0.017 N·m load: the free current is 26 mA above the no-load current of
/// the same speed, and ω(C) — the paper's law assumes no load — reads a
/// speed that is too high: θ̂ is 10–20 % too large (we get +14.6 %). The
/// paper gives no figure for its angle model's accuracy.
#[test]
fn estimated_contact_angle_against_the_true_angle() {
    for (gravity, low, high) in [(false, -0.015, 0.015), (true, 0.10, 0.20)] {
        for angle in [20.0, 30.0, 45.0] {
            let (_, _, run) = grasp_run(&object(2e3, angle), gravity, 1.0, 5, 1.2);
            let (_, true_angle) = run.true_contact.unwrap();
            assert!((true_angle - f64::to_radians(angle)).abs() < 2e-3);
            let estimate = run.contact.unwrap().estimated_angle;
            let error = estimate / true_angle - 1.0;
            println!("gravity {gravity}, {angle}°: θ̂ error {error:+.4}");
            assert!(
                (low..high).contains(&error),
                "gravity {gravity}, {angle}°: θ̂ {estimate} vs {true_angle} ({error:+.4})"
            );
        }
    }
}

/// The held force (mean over the last 0.3 s of 1.5 s, sensor noise and
/// quantisation on) is within 1 % of F_d for several targets and object
/// stiffnesses; the force the loop reads from its current, F(C_f), agrees
/// too. Worst case 0.8 % (500 N/m, 3 N: the 6 mm indentation turns the
/// finger 4.5° past the calibration posture, where the lever arm and the
/// gravity torque differ); ≤ 0.3 % at 2·10³ and 2·10⁴ N/m.
#[test]
fn steady_force_is_within_one_percent_of_the_target() {
    for stiffness in [5e2, 2e3, 2e4] {
        for target in [0.5, 1.0, 2.0, 3.0] {
            let (_, grasp, run) = grasp_run(&object(stiffness, 30.0), true, target, 11, 1.5);
            assert_eq!(grasp.phase(), GraspPhase::Holding);
            let held = run.mean_force(1.2, 1.5).unwrap();
            println!("k = {stiffness}, F_d = {target}: held {held:.4} N");
            assert!(
                (held - target).abs() < 0.01 * target,
                "k = {stiffness}, F_d = {target}: {held} N"
            );
            assert!((grasp.estimated_force() - target).abs() < 0.05 * target);
        }
    }
}

/// The paper's own F(C) on our motor: the loop holds C* = F⁻¹(F_d) of the
/// published cubic, and the force is what the plant's static law gives at
/// that current (not F_d: the published law describes another motor).
#[test]
fn published_force_law_holds_the_plants_force_at_its_current() {
    let mut plant = plant_with(&FingerPlantConfig::modular_hand(), true);
    let published = published_calibration();
    let mut grasp =
        CurrentFeedbackGrasp::new(CurrentFeedbackConfig::modular_hand(1.5), published).unwrap();
    let run = run_current_feedback_grasp(
        &mut plant,
        &mut grasp,
        &mut CurrentSensor::wcs2801_like(4),
        &timing(1.5),
    )
    .unwrap();
    let c_star = grasp.target_current();
    assert!((published_calibration().force(c_star) - 1.5).abs() < 1e-9);
    let expected = plant.static_force(c_star);
    let held = run.mean_force(1.2, 1.5).unwrap();
    assert!(
        (held - expected).abs() < 0.01 * expected,
        "{held} vs {expected}"
    );
    assert!((held - 1.5).abs() > 0.1, "the laws differ: {held}");
}

/// Free closing towards an object out of reach (80°, the finger stops short
/// at 60° of travel after 1.1 s) never declares contact, with the WCS2801
/// noise and three times that noise, for several seeds.
#[test]
fn free_closing_gives_no_false_contact() {
    for (noise, seed) in [(0.003, 1), (0.003, 2), (0.009, 3), (0.009, 4)] {
        let mut plant = plant_with(&object(2e3, 80.0), true);
        let fit = calibrate_plant(&plant, 12.0).unwrap();
        let mut grasp =
            CurrentFeedbackGrasp::new(CurrentFeedbackConfig::modular_hand(1.0), fit.calibration)
                .unwrap();
        let mut sensor = CurrentSensor::new(noise, 5.0 / 1024.0, seed).unwrap();
        let run =
            run_current_feedback_grasp(&mut plant, &mut grasp, &mut sensor, &timing(1.1)).unwrap();
        assert!(run.true_contact.is_none());
        assert!(
            run.contact.is_none(),
            "σ = {noise}, seed {seed}: {:?}",
            run.contact
        );
        assert!(run
            .samples
            .iter()
            .all(|s| s.phase == GraspPhase::Approaching));
        assert!(plant.drive_angle() > 50f64.to_radians());
    }
}

/// Release on command: −V_r for the release duration, then 0 V; the
/// fingertip leaves the object.
#[test]
fn release_opens_the_finger_and_stops() {
    let mut plant = plant_with(&FingerPlantConfig::modular_hand(), true);
    let fit = calibrate_plant(&plant, 12.0).unwrap();
    let config = CurrentFeedbackConfig::modular_hand(1.0);
    let mut grasp = CurrentFeedbackGrasp::new(config, fit.calibration).unwrap();
    let run = run_current_feedback_grasp(
        &mut plant,
        &mut grasp,
        &mut CurrentSensor::wcs2801_like(9),
        &CurrentGraspTiming::default(),
    )
    .unwrap();
    for s in &run.samples {
        if s.time >= 2.5 && s.time < 2.5 + config.release_duration - 1e-9 {
            assert_eq!(s.voltage, -config.release_voltage, "at {}", s.time);
            assert_eq!(s.phase, GraspPhase::Releasing);
        } else if s.time >= 2.5 + config.release_duration + 1e-9 {
            assert_eq!(s.voltage, 0.0);
        }
    }
    assert_eq!(plant.force(), 0.0);
    assert!(plant.penetration() < -0.005);
}

/// An edit of a valid configuration that makes one item bad.
type PlantEdit = &'static dyn Fn(&mut FingerPlantConfig);

/// A plant, its sensor and its configuration refuse bad input by name.
#[test]
fn bad_plant_parameters_are_named() {
    let model = hand_kinematics::builtin::modular_hand;
    let plant_err = |edit: &dyn Fn(&mut FingerPlantConfig)| {
        let mut c = FingerPlantConfig::modular_hand();
        edit(&mut c);
        MotorFingerPlant::new(model().unwrap(), modular_hand_motor(), &c)
            .unwrap_err()
            .to_string()
    };
    let cases: [(PlantEdit, &str); 6] = [
        (&|c| c.finger = "pinky".into(), "finger `pinky`"),
        (&|c| c.contact_angle = 2.0, "object distance"),
        (&|c| c.contact_angle = 0.0, "object distance"),
        (&|c| c.object_stiffness = 0.0, "object stiffness"),
        (&|c| c.object_damping = -1.0, "object damping"),
        (&|c| c.dt = 0.0, "simulation step dt"),
    ];
    for (edit, item) in cases {
        let e = plant_err(edit);
        assert!(e.contains(item), "{item}: {e}");
    }
    assert!(CurrentSensor::new(-1.0, 0.0, 0)
        .unwrap_err()
        .to_string()
        .contains("noise"));
    let mut plant = plant_with(&FingerPlantConfig::modular_hand(), true);
    assert!(plant
        .step(f64::NAN)
        .unwrap_err()
        .to_string()
        .contains("drive voltage"));
}

/// The loop's update and the plant's step allocate nothing (over a whole
/// approach, contact, hold and release).
#[test]
fn update_and_plant_step_do_not_allocate() {
    let mut plant = plant_with(&FingerPlantConfig::modular_hand(), true);
    let fit = calibrate_plant(&plant, 12.0).unwrap();
    let mut grasp =
        CurrentFeedbackGrasp::new(CurrentFeedbackConfig::modular_hand(1.0), fit.calibration)
            .unwrap();
    let mut sensor = CurrentSensor::wcs2801_like(1);
    let before = dexhand_tests::allocation_count();
    let mut voltage = 0.0;
    for k in 0..12_000 {
        if k % 10 == 0 {
            if k == 10_000 {
                grasp.release();
            }
            voltage = grasp
                .update(plant.time(), sensor.read(plant.current()))
                .unwrap();
        }
        plant.step(voltage).unwrap();
    }
    let count = dexhand_tests::allocation_count() - before;
    assert_eq!(grasp.phase(), GraspPhase::Releasing);
    assert!(grasp.contact().is_some());
    assert_eq!(count, 0);
    // The counter works.
    let before = dexhand_tests::allocation_count();
    drop(std::hint::black_box(vec![1u8; 8]));
    assert_eq!(dexhand_tests::allocation_count() - before, 1);
}
