//! The same mistake (q one entry short, a NaN in q) is one
//! `InputError` whichever crate refuses it: matched by the crate's `Input`
//! variant and found by `input_error()` through any wrapping error.

use std::error::Error;

use hand_control::{ControlError, Controller, Pid, Reference, State};
use hand_dynamics::{rnea, DynamicsData, DynamicsError};
use hand_experiments::{ExperimentError, InputError, InputErrorSource};
use hand_kinematics::{builtin, forward_kinematics, Data, KinematicsError};
use hand_nn::{Activation, Architecture, LayerSpec, Mlp, MlpWorkspace, NnError};

/// `q has length n-1, expected n`.
fn is_short_q(e: &InputError, n: usize) -> bool {
    matches!(e, InputError::LengthMismatch { what, unit: None, expected, got }
        if what.ends_with('q') && *expected == n && *got == n - 1)
}

/// The input error of `e`, found along its `source()` chain.
fn found<'a>(e: &'a (dyn Error + 'static)) -> &'a InputError {
    e.input_error()
        .unwrap_or_else(|| panic!("no InputError in `{e}`"))
}

#[test]
fn a_short_q_is_one_length_mismatch_from_every_crate() {
    let model = builtin::seed_hand().unwrap();
    let n = model.nq();
    let short = vec![0.0; n - 1];

    let kinematics = forward_kinematics(&model, &mut Data::new(&model), &short).unwrap_err();
    let KinematicsError::Input(k) = &kinematics else {
        panic!("{kinematics}")
    };
    let k = k.clone();
    let k = &k;
    assert!(is_short_q(k, n), "{kinematics}");

    let mut data = DynamicsData::new(&model);
    let zeros = vec![0.0; n];
    let dynamics = rnea(&model, &mut data, &short, &zeros, &zeros).unwrap_err();
    let DynamicsError::Input(d) = &dynamics else {
        panic!("{dynamics:?}")
    };
    assert_eq!(
        d, k,
        "the dynamics reports hand-kinematics' check as its own Input"
    );

    // A control error lifted from the dynamics' is the same Input, not
    // ControlError::Dynamics(Kinematics(..)).
    let lifted = ControlError::from(DynamicsError::from(kinematics));
    let ControlError::Input(c) = &lifted else {
        panic!("{lifted:?}")
    };
    assert_eq!(c, k);

    let mut pid = Pid::pd(&model, &vec![1.0; n], &vec![0.1; n]).unwrap();
    let reference = Reference::new(&model);
    let mut tau = vec![0.0; n];
    let control = pid
        .torque(
            &model,
            &mut data,
            &State::new(0.0, &short, &zeros),
            &reference,
            &mut tau,
        )
        .unwrap_err();
    let ControlError::Input(p) = &control else {
        panic!("{control:?}")
    };
    let p = &p.clone();
    assert!(
        matches!(p, InputError::LengthMismatch { expected, got, .. } if *expected == n && *got == n - 1),
        "{control}"
    );

    // An experiment's wrapper keeps the control error as its source.
    let experiment = ExperimentError::Control {
        input: "simulation",
        source: control,
    };
    assert_eq!(found(&experiment), p);
    assert_eq!(found(&lifted), k);
    assert_eq!(found(&dynamics), k);
}

#[test]
fn a_short_network_input_is_a_length_mismatch_with_its_unit() {
    let arch = Architecture::new(
        3,
        &[LayerSpec::new(4, Activation::Sigmoid)],
        LayerSpec::new(1, Activation::Linear),
    )
    .unwrap();
    let mlp = Mlp::new(
        arch.clone(),
        nalgebra::DVector::from_element(arch.n_params(), 0.1),
    )
    .unwrap();
    let mut ws = MlpWorkspace::new(&arch);
    let nn = mlp.forward(&[0.0; 2], &mut ws).unwrap_err();
    let NnError::Input(input) = &nn else {
        panic!("{nn:?}")
    };
    let input = &input.clone();
    assert_eq!(
        input,
        &InputError::LengthMismatch {
            what: "MLP input".into(),
            unit: Some("entries"),
            expected: 3,
            got: 2
        }
    );
    assert_eq!(nn.to_string(), "MLP input has 2 entries, expected 3");
    let wrapped = ExperimentError::Nn {
        input: "network",
        path: None,
        source: nn,
    };
    assert_eq!(found(&wrapped), input);
}

#[test]
fn a_nan_in_q_is_one_not_finite_from_every_crate() {
    let model = builtin::seed_hand().unwrap();
    let n = model.nq();
    let mut q = vec![0.0; n];
    q[2] = f64::NAN;
    let zeros = vec![0.0; n];
    let kinematics = forward_kinematics(&model, &mut Data::new(&model), &q).unwrap_err();
    let dynamics = rnea(&model, &mut DynamicsData::new(&model), &q, &zeros, &zeros).unwrap_err();
    let mut pid = Pid::pd(&model, &vec![1.0; n], &vec![0.1; n]).unwrap();
    let control = pid
        .torque(
            &model,
            &mut DynamicsData::new(&model),
            &State::new(0.0, &q, &zeros),
            &Reference::new(&model),
            &mut vec![0.0; n],
        )
        .unwrap_err();
    for e in [found(&kinematics), found(&dynamics), found(&control)] {
        assert!(
            matches!(e, InputError::NotFinite { index: 2, value, .. } if value.is_nan()),
            "{e}"
        );
    }
}

#[test]
fn an_error_without_bad_input_has_no_input_error() {
    let err = builtin::by_name("no-such-hand").unwrap_err();
    assert!(err.input_error().is_none(), "{err}");
    let err = DynamicsError::Singular("M".into());
    assert!(err.input_error().is_none());
}
