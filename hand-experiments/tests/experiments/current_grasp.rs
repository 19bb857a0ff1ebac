//! `run_current_grasp` (paper 003): the report against its own run (the
//! held force is the run's mean force over the hold window, the phases
//! come in order, the release at the first control instant from
//! `release_at`), the lever arm turning the
//! arc length into the joint travel (θ = s / r), the force reaching F_d,
//! our Table 2 at the paper's voltages, and errors naming the field.

use hand_control::current_feedback::{GraspPhase, TABLE_2_VOLTAGES};
use hand_experiments::current_grasp::published::PUBLISHED_FORCE_LAW;
use hand_experiments::current_grasp::{run_current_grasp, CalibrationChoice, CurrentGraspConfig};
use hand_kinematics::builtin;

fn short() -> CurrentGraspConfig {
    let mut config = CurrentGraspConfig::default();
    config.duration = 1.5;
    config.release_at = 1.2;
    config
}

#[test]
fn the_report_summarises_its_run() {
    let model = builtin::modular_hand().unwrap();
    let config = short();
    let grasp = run_current_grasp(&model, &config).unwrap();
    let (r, run) = (&grasp.report, &grasp.run);
    assert_eq!(r.coordinate, "index_proximal");
    // θ = s / r: the object's joint travel is the arc over the lever arm.
    let travel = (config.object_distance_mm / r.lever_arm_mm).to_degrees();
    assert!(
        (r.object_angle_deg - travel).abs() < 1e-9,
        "{}",
        r.object_angle_deg
    );
    let phases = r.phase_times;
    let (contact, holding, releasing) = (
        phases.contact.unwrap(),
        phases.holding.unwrap(),
        phases.releasing.unwrap(),
    );
    assert!(contact < holding && holding < releasing);
    // Released at the first control instant (1 ms apart) at or after release_at.
    assert!(
        releasing >= config.release_at - 1e-9 && releasing < config.release_at + 1e-3 + 1e-9,
        "{releasing}"
    );
    let first_holding = run.samples.iter().find(|s| s.phase == GraspPhase::Holding);
    assert_eq!(first_holding.map(|s| s.time), Some(holding));
    // The held force is the run's mean force over the 0.3 s before the
    // release, within 1 % of F_d.
    let held = r.held_force.unwrap();
    assert_eq!(held, run.mean_force(releasing - 0.3, releasing).unwrap());
    assert!((held - config.force).abs() < 0.01 * config.force, "{held}");
    assert_eq!(r.force_error, Some((held - config.force) / config.force));
    // The true contact comes before the loop's confirmation.
    assert!(r.true_contact_time.unwrap() <= r.detected_time.unwrap());
    // Our Table 2 at the paper's voltages; the paper's printed law.
    let voltages: Vec<f64> = r.table_2.iter().map(|row| row.voltage).collect();
    assert_eq!(voltages, TABLE_2_VOLTAGES.to_vec());
    assert_eq!(r.paper.force_law_ma, PUBLISHED_FORCE_LAW);
    assert_eq!(r.paper.table_2.len(), 6);
    // The text form: the title, then the held force and C* as computed.
    let text = r.to_string();
    assert!(text.starts_with(&r.title()), "{text}");
    assert!(
        r.title().contains("modular_hand index, F_d = 1 N"),
        "{}",
        r.title()
    );
    assert!(
        text.contains(&format!("C* = F⁻¹(F_d) = {:.1} mA", r.target_current_ma)),
        "{text}"
    );
    assert!(text.contains(&format!("{held:.4} N, error")), "{text}");
}

#[test]
fn the_published_laws_miss_the_force_of_the_simulated_motor() {
    let model = builtin::modular_hand().unwrap();
    let mut config = short();
    config.calibration = CalibrationChoice::Published;
    config.force = 2.0;
    let r = run_current_grasp(&model, &config).unwrap().report;
    assert!(r.force_error.unwrap().abs() > 0.05, "{:?}", r.force_error);
}

#[test]
fn bad_fields_are_errors_naming_them() {
    let model = builtin::modular_hand().unwrap();
    let fails = |edit: &dyn Fn(&mut CurrentGraspConfig)| {
        let mut config = short();
        edit(&mut config);
        run_current_grasp(&model, &config).unwrap_err()
    };
    for (e, field) in [
        (fails(&|c| c.force = -1.0), "force"),
        (fails(&|c| c.stiffness = 0.0), "stiffness"),
        (fails(&|c| c.damping = f64::NAN), "damping"),
        (fails(&|c| c.noise_ma = -1.0), "noise"),
        (fails(&|c| c.finger = "pinky".into()), "finger"),
        (fails(&|c| c.object_distance_mm = 200.0), "object_distance"),
        (fails(&|c| c.force = 100.0), "force"),
    ] {
        assert_eq!(e.input(), field, "{e}");
    }
}
