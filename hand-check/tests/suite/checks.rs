//! Each check passes exactly the values it should and names the item.

use hand_check::{
    check_count, check_finite, check_finite_value, check_len, check_non_negative,
    check_non_negative_entries, check_positive, check_slice, InputError,
};

#[test]
fn a_length_check_passes_only_the_expected_length() {
    assert!(check_len("q", 4, 4).is_ok());
    let err = check_len("q", 4, 3).unwrap_err();
    assert_eq!(
        err,
        InputError::LengthMismatch {
            what: "q".into(),
            unit: None,
            expected: 4,
            got: 3
        }
    );
    assert_eq!(err.to_string(), "q has length 3, expected 4");
    assert_eq!(err.what(), "q");
}

#[test]
fn a_count_check_names_what_it_counts() {
    assert!(check_count("inputs", "rows", 2, 2).is_ok());
    let err = check_count("inputs", "rows", 2, 5).unwrap_err();
    assert_eq!(err.to_string(), "inputs has 5 rows, expected 2");
    assert!(matches!(
        err,
        InputError::LengthMismatch {
            unit: Some("rows"),
            expected: 2,
            got: 5,
            ..
        }
    ));
}

#[test]
fn a_finite_check_names_the_first_bad_entry() {
    assert!(check_finite("qd", &[0.0, -1.0, 1e300]).is_ok());
    let err = check_finite("qd", &[0.0, f64::INFINITY, f64::NAN]).unwrap_err();
    assert_eq!(err.to_string(), "qd is not finite (entry 1 = inf)");
    assert!(matches!(err, InputError::NotFinite { index: 1, .. }));
}

#[test]
fn a_slice_check_tests_the_length_before_the_entries() {
    assert!(check_slice("tau", 2, &[1.0, 2.0]).is_ok());
    assert!(matches!(
        check_slice("tau", 2, &[f64::NAN]),
        Err(InputError::LengthMismatch { got: 1, .. })
    ));
    assert!(matches!(
        check_slice("tau", 2, &[1.0, f64::NAN]),
        Err(InputError::NotFinite { index: 1, .. })
    ));
}

#[test]
fn scalar_checks_refuse_their_boundary_and_non_finite_values() {
    assert!(check_positive("dt", 1e-300).is_ok());
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = check_positive("dt", bad).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!("dt is invalid: {bad} is not a finite value > 0")
        );
    }
    assert!(check_non_negative("damping", 0.0).is_ok());
    for bad in [-1e-300, f64::NAN, f64::NEG_INFINITY] {
        assert!(matches!(
            check_non_negative("damping", bad),
            Err(InputError::InvalidParameter { ref what, .. }) if what == "damping"
        ));
    }
    assert!(check_finite_value("offset", -3.0).is_ok());
    assert_eq!(
        check_finite_value("offset", f64::NAN)
            .unwrap_err()
            .to_string(),
        "offset is invalid: NaN is not finite"
    );
}

#[test]
fn an_entries_check_names_the_first_negative_or_non_finite_entry() {
    assert!(check_non_negative_entries("kp", 3, &[0.0, 1.0, 2.0]).is_ok());
    assert!(matches!(
        check_non_negative_entries("kp", 3, &[0.0, 1.0]),
        Err(InputError::LengthMismatch { got: 2, .. })
    ));
    assert_eq!(
        check_non_negative_entries("kp", 3, &[0.0, -1.0, f64::NAN])
            .unwrap_err()
            .to_string(),
        "kp[1] is invalid: -1 is not a finite value ≥ 0"
    );
    assert_eq!(
        check_non_negative_entries("kp", 2, &[0.0, f64::NAN])
            .unwrap_err()
            .what(),
        "kp[1]"
    );
}
