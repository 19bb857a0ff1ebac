//! Paper 003's printed calibration ([`published_calibration`] and the
//! constants of `hand_experiments::current_grasp::published`): its Table 2
//! speed fit, its force law with the 120 mA dead zone, the force → current
//! inverse, and the same fit in SI through
//! `CurrentCalibration::from_measurements`.

use hand_dynamics::actuator::{fit_polynomial, CurrentCalibration, Polynomial};
use hand_experiments::current_grasp::published::{
    PUBLISHED_FORCE_LAW, PUBLISHED_SPEED_LAW, PUBLISHED_SPEED_TABLE_CURRENT_MA,
    PUBLISHED_SPEED_TABLE_SPEED_DEG_S,
};
use hand_experiments::current_grasp::published_calibration;

/// `value` agrees with `published` to the digits the paper prints: within
/// half a unit of the last printed decimal place.
fn agrees_to_printed_digits(value: f64, published: f64, last_place: f64) -> bool {
    (value - published).abs() <= 0.5 * last_place
}

/// The quadratic least-squares fit of Table 2 (mA → °/s). The paper prints
/// ω = −4.47·10⁻⁴ C² + 0.503 C − 38.27, i.e. 3 significant digits for the
/// two leading coefficients and 4 (two decimals) for the constant.
///
/// The fit recovers −4.47·10⁻⁴ and −38.27 to those digits, but its linear
/// coefficient is 0.50128 → 0.501, not the printed 0.503: the least-squares
/// solution of the six published points (checked in exact rational
/// arithmetic too) is 0.5013, and the printed triple has a larger residual
/// than the least-squares one. The printed 0.503 is a misprint or comes from
/// unrounded data; the test asserts what the data give.
#[test]
fn quadratic_fit_of_the_published_speed_table() {
    let fit = fit_polynomial(
        &PUBLISHED_SPEED_TABLE_CURRENT_MA,
        &PUBLISHED_SPEED_TABLE_SPEED_DEG_S,
        2,
    )
    .unwrap();
    let a = fit.polynomial.coefficients();
    assert!(
        agrees_to_printed_digits(a[2], -4.47e-4, 1e-6),
        "C² coefficient {}",
        a[2]
    );
    assert!(
        agrees_to_printed_digits(a[0], -38.27, 1e-2),
        "constant {}",
        a[0]
    );
    assert!(
        agrees_to_printed_digits(a[1], 0.501, 1e-3),
        "C coefficient {}",
        a[1]
    );
    assert!(!agrees_to_printed_digits(a[1], 0.503, 1e-3));
    // Six more digits from an exact solution of the normal equations.
    assert!((a[0] + 38.274_937_698_9).abs() < 1e-8);
    assert!((a[1] - 0.501_282_793_117).abs() < 1e-10);
    assert!((a[2] + 4.470_693_806_06e-4).abs() < 1e-14);
    assert!((fit.r_squared - 0.996_356_548_8).abs() < 1e-9);
    // The printed coefficients fit the table worse than the least-squares ones.
    let printed = Polynomial::from_descending(&PUBLISHED_SPEED_LAW).unwrap();
    let rss_printed: f64 = PUBLISHED_SPEED_TABLE_CURRENT_MA
        .iter()
        .zip(PUBLISHED_SPEED_TABLE_SPEED_DEG_S)
        .map(|(c, w)| (w - printed.eval(*c)).powi(2))
        .sum();
    assert!(rss_printed > fit.residual_sum_of_squares);
}

/// The same fit through `CurrentCalibration::from_measurements` in SI
/// (A → rad/s) gives the same law once rescaled back to mA → °/s.
#[test]
fn calibration_fit_in_si_units_matches_the_milliamp_fit() {
    let to_rad = std::f64::consts::PI / 180.0;
    let speed_pairs: Vec<(f64, f64)> = PUBLISHED_SPEED_TABLE_CURRENT_MA
        .iter()
        .zip(PUBLISHED_SPEED_TABLE_SPEED_DEG_S)
        .map(|(c, w)| (c * 1e-3, w * to_rad))
        .collect();
    let law = Polynomial::from_descending(&PUBLISHED_FORCE_LAW).unwrap();
    let force_pairs: Vec<(f64, f64)> = (0..20)
        .map(|k| {
            let c = 60.0 + 30.0 * k as f64; // mA; the first two are in the dead zone
            (c * 1e-3, if c < 120.0 { 0.0 } else { law.eval(c) })
        })
        .collect();
    let fitted =
        CurrentCalibration::from_measurements(&force_pairs, 3, 0.120, &speed_pairs, 2).unwrap();
    let back = fitted
        .calibration
        .speed_polynomial()
        .rescaled(1e-3, 1.0 / to_rad)
        .unwrap();
    let a = back.coefficients();
    assert!((a[0] + 38.274_937_7).abs() < 1e-6 && (a[1] - 0.501_282_79).abs() < 1e-7);
    assert!((a[2] + 4.470_693_8e-4).abs() < 1e-11);
    // The force pairs in the dead zone are left out; the cubic is recovered.
    assert_eq!(fitted.force_fit.residuals.len(), 18);
    let f = fitted
        .calibration
        .force_polynomial()
        .rescaled(1e-3, 1.0)
        .unwrap();
    for (got, want) in f
        .coefficients()
        .iter()
        .zip(PUBLISHED_FORCE_LAW.iter().rev())
    {
        assert!((got - want).abs() <= 1e-8 * want.abs(), "{got} vs {want}");
    }
    assert!((fitted.calibration.max_current() - 0.630).abs() < 1e-12);
    assert_eq!(fitted.calibration.force(0.090), 0.0);
}

#[test]
fn builtin_force_law_has_its_dead_zone_and_increases() {
    let cal = published_calibration();
    assert_eq!(cal.dead_zone(), 0.120);
    for k in 0..1200 {
        let i = k as f64 * 1e-4; // 0 … 119.9 mA
        assert_eq!(cal.force(i), 0.0, "force at {i} A");
    }
    // At the dead-zone edge the printed cubic is 0.140 N (its root is ~102 mA):
    // a small step, then continuous and strictly increasing up to 584 mA.
    let edge = cal.force(0.120);
    assert!((edge - 0.140_182_4).abs() < 1e-6, "F(120 mA) = {edge}");
    let mut previous = edge;
    for k in 1..=4640 {
        let i = 0.120 + k as f64 * 1e-4;
        let f = cal.force(i);
        assert!(f > previous, "not increasing at {i} A");
        assert!(f - previous < 2e-3, "jump at {i} A: {previous} → {f}");
        previous = f;
    }
    // The printed cubic's slope (N/A) is least at C = 3.825e-5 / (3 · 4.455e-8)
    // ≈ 286 mA and grows after it (the paper: force "rises sharply" above
    // 431 mA as the finger tightens). Its text also calls 121–182 mA
    // gradual, but the cubic is steeper there than at 286 mA.
    let slope = |ma: f64| cal.force_polynomial().derivative(ma * 1e-3);
    let flattest = 3.825e-5 / (3.0 * 4.455e-8);
    assert!(slope(flattest - 5.0) > slope(flattest) && slope(flattest + 5.0) > slope(flattest));
    assert!(slope(431.0) > slope(flattest) && slope(584.0) > 3.5 * slope(flattest));
    assert!(slope(121.0) > slope(182.0));
    assert!((cal.force(0.584) - 3.401_930_163).abs() < 1e-8);
}

#[test]
fn builtin_speed_law_is_the_printed_one_in_si() {
    let cal = published_calibration();
    let printed = Polynomial::from_descending(&PUBLISHED_SPEED_LAW).unwrap();
    for ma in [154.0, 300.0, 584.0] {
        let want = printed.eval(ma).to_radians();
        assert!((cal.speed(ma * 1e-3) - want).abs() < 1e-12);
        assert!((cal.joint_angle(ma * 1e-3, 0.5) - 0.5 * want).abs() < 1e-12);
    }
}

#[test]
fn force_to_current_round_trips() {
    let cal = published_calibration();
    for k in 0..=100 {
        let force = 0.15 + (3.40 - 0.15) * k as f64 / 100.0;
        let i = cal.current_for_force(force).unwrap();
        assert!((0.120..=0.584).contains(&i));
        assert!((cal.force(i) - force).abs() < 1e-9, "{force} N → {i} A");
    }
    // Below the force at the dead-zone edge the answer is the edge itself.
    assert_eq!(cal.current_for_force(0.05).unwrap(), 0.120);
    assert_eq!(cal.current_for_force(0.0).unwrap(), 0.120);
    let too_big = cal.current_for_force(5.0).unwrap_err().to_string();
    assert!(too_big.contains("desired fingertip force"), "{too_big}");
    assert!(cal.current_for_force(-1.0).is_err());
    assert!(cal.current_for_force(f64::NAN).is_err());
}
