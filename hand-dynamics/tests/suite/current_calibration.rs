//! The current-feedback calibration physics: the force → current inverse
//! on a law that stops rising, and the fits' refusal of too few or bad
//! calibration points. Paper 003's printed laws are tested with its
//! experiment (`hand-experiments/tests/experiments/published_calibration.rs`).

use hand_dynamics::actuator::{CurrentCalibration, Polynomial};

#[test]
fn inverse_stops_at_the_top_of_a_non_monotone_law() {
    // p(I) = 4 − (I − 2)² rises on [0, 2] and falls after: the branch ends at 2 A.
    let p = Polynomial::new(vec![0.0, 4.0, -1.0]).unwrap();
    let speed = Polynomial::new(vec![0.0, 1.0]).unwrap();
    let cal = CurrentCalibration::new(p, 0.5, speed, 3.0).unwrap();
    let i = cal.current_for_force(3.99).unwrap();
    assert!((i - (2.0 - 0.01f64.sqrt())).abs() < 1e-9, "{i}");
    assert!(cal.current_for_force(4.01).is_err());
}

#[test]
fn too_few_calibration_points_are_named() {
    let speed = [(0.1, 1.0), (0.2, 1.5), (0.3, 1.8)];
    let force = [(0.05, 0.0), (0.15, 0.3), (0.25, 0.9), (0.35, 1.2)];
    // Three contact pairs cannot make a cubic.
    let err = CurrentCalibration::from_measurements(&force, 3, 0.12, &speed, 2)
        .unwrap_err()
        .to_string();
    assert!(err.contains("force calibration pairs"), "{err}");
    let err = CurrentCalibration::from_measurements(&force, 2, 0.12, &speed, 3)
        .unwrap_err()
        .to_string();
    assert!(err.contains("speed calibration pairs"), "{err}");
    let bad = [(0.15, 0.3), (f64::NAN, 0.9), (0.25, 0.9), (0.35, 1.2)];
    let err = CurrentCalibration::from_measurements(&bad, 2, 0.12, &speed, 2)
        .unwrap_err()
        .to_string();
    assert!(err.contains("force calibration pair 1"), "{err}");
    let err = CurrentCalibration::new(
        Polynomial::new(vec![1.0]).unwrap(),
        0.2,
        Polynomial::new(vec![1.0]).unwrap(),
        0.1,
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("max current"), "{err}");
}
