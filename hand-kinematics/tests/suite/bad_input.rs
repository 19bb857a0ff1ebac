//! Bad input gives a clear error naming the offending item, never a panic.

use hand_kinematics::InputError;
use hand_kinematics::{
    builtin, forward_kinematics, frame_jacobian, Data, HandFile, KinematicsError,
};
use nalgebra::Matrix6xX;

fn seed_file() -> String {
    hand_kinematics::builtin::BUILTIN_MODELS
        .iter()
        .find(|(n, _)| *n == "seed_finger")
        .unwrap()
        .1
        .to_string()
}

#[test]
fn wrong_q_length_is_named() {
    let model = builtin::seed_hand().unwrap();
    let mut data = Data::new(&model);
    let err = forward_kinematics(&model, &mut data, &[0.0; 3]).unwrap_err();
    assert!(
        matches!(&err, KinematicsError::Input(InputError::LengthMismatch { what, expected: 20, got: 3, unit: None }) if what == "q"),
        "{err}"
    );
    assert_eq!(err.to_string(), "q has length 3, expected 20");
}

#[test]
fn nan_and_infinite_q_are_named() {
    let model = builtin::seed_finger().unwrap();
    let mut data = Data::new(&model);
    let err = forward_kinematics(&model, &mut data, &[0.0, f64::NAN, 0.0, 0.0]).unwrap_err();
    assert!(
        matches!(
            err,
            KinematicsError::Input(InputError::NotFinite { index: 1, .. })
        ),
        "{err}"
    );
    let err = forward_kinematics(&model, &mut data, &[0.0, 0.0, f64::INFINITY, 0.0]).unwrap_err();
    assert!(
        matches!(
            err,
            KinematicsError::Input(InputError::NotFinite { index: 2, .. })
        ),
        "{err}"
    );
}

#[test]
fn bad_frame_index_and_jacobian_size_are_errors() {
    let model = builtin::seed_finger().unwrap();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &[0.0; 4]).unwrap();
    let mut jac = Matrix6xX::zeros(4);
    assert!(matches!(
        frame_jacobian(&model, &data, 99, &mut jac),
        Err(KinematicsError::FrameIndexOutOfRange { index: 99, .. })
    ));
    let mut small = Matrix6xX::zeros(2);
    assert!(matches!(
        frame_jacobian(&model, &data, 0, &mut small),
        Err(KinematicsError::Input(InputError::LengthMismatch { .. }))
    ));
}

#[test]
fn dh_row_with_a_bad_unit_names_the_row() {
    let text = seed_file().replacen("  a = 30", "  a = \"30 furlong\"", 1);
    let err = HandFile::from_toml_str(&text, "test")
        .unwrap()
        .to_model()
        .unwrap_err();
    match &err {
        KinematicsError::BadUnit { item, unit, .. } => {
            assert!(item.contains("row 2") && item.contains("j2"), "{item}");
            assert_eq!(unit, "furlong");
        }
        other => panic!("expected BadUnit, got {other}"),
    }
    let text = seed_file().replacen("length_unit = \"mm\"", "length_unit = \"inch\"", 1);
    assert!(matches!(
        HandFile::from_toml_str(&text, "test").unwrap().to_model(),
        Err(KinematicsError::BadUnit {
            quantity: "length",
            ..
        })
    ));
}

#[test]
fn explicit_units_override_the_file_units() {
    let text = seed_file()
        .replacen("  a = 30", "  a = \"3 cm\"", 1)
        .replacen("alpha = 90", "alpha = \"1.5707963267948966 rad\"", 1);
    let a = HandFile::from_toml_str(&text, "test")
        .unwrap()
        .to_model()
        .unwrap();
    let b = builtin::seed_finger().unwrap();
    let (mut da, mut db) = (Data::new(&a), Data::new(&b));
    let q = [0.1, 0.2, 0.3, 0.4];
    forward_kinematics(&a, &mut da, &q).unwrap();
    forward_kinematics(&b, &mut db, &q).unwrap();
    assert!(
        (da.frame_poses[a.fingers()[0].tip_frame].to_homogeneous()
            - db.frame_poses[b.fingers()[0].tip_frame].to_homogeneous())
        .abs()
        .max()
            < 1e-15
    );
}

#[test]
fn malformed_files_are_syntax_errors_caused_by_the_parser() {
    let err = HandFile::from_toml_str("name = [", "broken.toml").unwrap_err();
    assert!(
        matches!(&err, KinematicsError::Syntax { source_name, .. } if source_name == "broken.toml")
    );
    let cause = std::error::Error::source(&err).expect("the TOML error as the source");
    assert!(cause.downcast_ref::<toml::de::Error>().is_some(), "{cause}");
    let err = HandFile::from_toml_str(
        &seed_file().replacen("  d = 10", "  dd = 10", 1),
        "typo.toml",
    )
    .unwrap_err();
    assert!(
        err.to_string().contains("typo.toml") && err.to_string().contains("dd"),
        "{err}"
    );
    let err = HandFile::from_json_str("{\"name\": 3}", "x.json").unwrap_err();
    assert!(matches!(err, KinematicsError::Syntax { .. }), "{err}");
    let cause = std::error::Error::source(&err).expect("the JSON error as the source");
    assert!(
        cause.downcast_ref::<serde_json::Error>().is_some(),
        "{cause}"
    );
}

#[test]
fn non_finite_numbers_in_files_are_named() {
    let text = seed_file().replacen("  a = 30", "  a = nan", 1);
    let err = HandFile::from_toml_str(&text, "test")
        .unwrap()
        .to_model()
        .unwrap_err();
    assert!(
        matches!(&err, KinematicsError::Input(InputError::NotFinite { what, .. }) if what.contains("row 2")),
        "{err}"
    );
}

#[test]
fn couplings_to_missing_joints_and_circular_couplings_are_named() {
    let text = seed_file().replacen(
        "mass = 5\n",
        "mass = 5\n  coupling = { leader = \"ghost\", ratio = 1.0 }\n",
        1,
    );
    let err = HandFile::from_toml_str(&text, "test")
        .unwrap()
        .to_model()
        .unwrap_err();
    assert!(
        matches!(&err, KinematicsError::MimicOfMissingJoint { joint, leader } if joint == "j1" && leader == "ghost"),
        "{err}"
    );
    let text = seed_file()
        .replacen(
            "mass = 20\n",
            "mass = 20\n  coupling = { leader = \"j3\", ratio = 1.0 }\n",
            1,
        )
        .replacen(
            "mass = 15\n",
            "mass = 15\n  coupling = { leader = \"j2\", ratio = 1.0 }\n",
            1,
        );
    let err = HandFile::from_toml_str(&text, "test")
        .unwrap()
        .to_model()
        .unwrap_err();
    assert!(matches!(err, KinematicsError::CircularMimic(_)), "{err}");
}

#[test]
fn inverted_limits_and_negative_masses_are_named() {
    let text = seed_file().replacen("lower = -20\n  upper = 20", "lower = 20\n  upper = -20", 1);
    let err = HandFile::from_toml_str(&text, "test")
        .unwrap()
        .to_model()
        .unwrap_err();
    assert!(err.to_string().contains("j1"), "{err}");
    let text = seed_file().replacen("mass = 20", "mass = -20", 1);
    let err = HandFile::from_toml_str(&text, "test")
        .unwrap()
        .to_model()
        .unwrap_err();
    assert!(
        err.to_string().contains("negative mass") && err.to_string().contains("j2"),
        "{err}"
    );
}

#[test]
fn unknown_models_list_the_builtins() {
    let err = builtin::load("no_such_hand").unwrap_err();
    assert!(err.to_string().contains("seed_hand"), "{err}");
    let err = builtin::load("/nonexistent/hand.toml").unwrap_err();
    assert!(matches!(err, KinematicsError::Io { .. }), "{err}");
    let cause = std::error::Error::source(&err).expect("the I/O error as the source");
    let io = cause
        .downcast_ref::<std::io::Error>()
        .expect("an io::Error");
    assert_eq!(io.kind(), std::io::ErrorKind::NotFound);
    assert!(err.to_string().contains("/nonexistent/hand.toml"), "{err}");
}

#[test]
fn data_of_another_model_is_an_error_not_an_index_panic() {
    let hand = builtin::seed_hand().unwrap();
    let finger = builtin::seed_finger().unwrap();
    let mut data = Data::new(&finger);
    let err = forward_kinematics(&hand, &mut data, &[0.0; 20]).unwrap_err();
    assert!(
        err.to_string().contains("another model") && err.to_string().contains("seed_hand"),
        "{err}"
    );
    let mut jac = Matrix6xX::zeros(20);
    assert!(frame_jacobian(&hand, &data, 0, &mut jac).is_err());
    assert!(
        hand_kinematics::compute_frame_jacobian(&hand, &mut data, &[0.0; 20], 0, &mut jac).is_err()
    );
}

#[test]
fn model_setters_check_their_values() {
    let mut model = builtin::seed_finger().unwrap();
    assert!(model
        .set_gravity(nalgebra::Vector3::new(0.0, f64::NAN, 0.0))
        .is_err());
    model
        .set_gravity(nalgebra::Vector3::new(0.0, 0.0, -1.62))
        .unwrap();
    assert_eq!(model.gravity().z, -1.62);
    let mut dynamics = model.joints()[1].dynamics;
    dynamics.damping = -1.0;
    let err = model.set_joint_dynamics(1, dynamics).unwrap_err();
    assert!(err.to_string().contains("j2"), "{err}");
    assert!(model.set_joint_dynamics(9, dynamics).is_err());
    dynamics.damping = 0.02;
    model.set_joint_dynamics(1, dynamics).unwrap();
    assert_eq!(model.joints()[1].dynamics.damping, 0.02);
    let mut inertia = model.joints()[2].inertia;
    inertia.mass = f64::NAN;
    let err = model.set_link_inertia(2, inertia).unwrap_err().to_string();
    assert!(err.contains("inertia of body"), "{err}");
    inertia.mass = -0.1;
    assert!(model.set_link_inertia(2, inertia).is_err());
    assert!(model.set_link_inertia(9, inertia).is_err());
    inertia.mass = 0.25;
    model.set_link_inertia(2, inertia).unwrap();
    assert_eq!(model.joints()[2].inertia.mass, 0.25);
    model.validate().unwrap();
}

/// θ = S q + offset refuses a q or θ of the wrong length, naming it,
/// instead of indexing past q or leaving θ's tail unwritten; the coupled
/// seed finger (nq 3, nj 4) fills all of θ.
#[test]
fn joint_positions_of_a_wrong_length_are_named() {
    let model = builtin::seed_finger_coupled().unwrap();
    let (nq, nj) = (model.nq(), model.nj());
    assert!(nj > nq, "a coupled model");
    let mut theta = vec![f64::NAN; nj];
    let err = model
        .joint_positions_into(&vec![0.1; nq - 1], &mut theta)
        .unwrap_err();
    assert!(
        matches!(&err, KinematicsError::Input(InputError::LengthMismatch { what, .. }) if what == "q"),
        "{err}"
    );
    let err = model
        .joint_positions_into(&vec![0.1; nq], &mut theta[..nj - 1])
        .unwrap_err();
    assert!(err.to_string().contains("joint positions θ"), "{err}");
    model
        .joint_positions_into(&vec![0.1; nq], &mut theta)
        .unwrap();
    assert!(theta.iter().all(|t| t.is_finite()), "{theta:?}");
}

/// Setting the kind of a frame that was never added is an error naming the
/// index and the count.
#[test]
fn setting_the_kind_of_a_missing_frame_is_an_error() {
    let mut builder = hand_kinematics::ModelBuilder::new("empty");
    let err = builder
        .set_frame_kind(3, hand_kinematics::FrameKind::Fingertip)
        .unwrap_err();
    assert!(
        matches!(
            err,
            KinematicsError::FrameIndexOutOfRange { index: 3, count: 0 }
        ),
        "{err}"
    );
}
