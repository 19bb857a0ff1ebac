//! The analytic derivatives of the RNEA and of the forward dynamics against
//! central finite differences of the functions they differentiate, on every
//! built-in model, the real Allegro and LEAP hands and random hands with
//! mimic joints, damping, friction and armature.
//!
//! Central differences and tolerance: `common::differences`.

use hand_dynamics::{
    crba, forward_dynamics, forward_dynamics_derivatives, rnea, rnea_derivatives, DynamicsData,
};
use hand_kinematics::{builtin, Model};
use nalgebra::DMatrix;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};

use crate::common::differences::{central_differences, error, load, TOLERANCE};
use crate::common::random_hand;
use dexhand_tests::TEST_MODELS;

struct State {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
}

/// q within the limits, |q̇| in [0.2, 2] (away from the friction's jump at
/// θ̇ = 0), q̈ in [−2, 2], τ in [−0.5, 0.5].
fn random_state(model: &Model, seed: u64) -> State {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let q = model.random_configuration(&mut rng).as_slice().to_vec();
    let nq = model.nq();
    let v = (0..nq)
        .map(|_| {
            let s = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
            s * rng.random_range(0.2..2.0)
        })
        .collect();
    let a = (0..nq).map(|_| rng.random_range(-2.0..2.0)).collect();
    let tau = (0..nq).map(|_| rng.random_range(-0.5..0.5)).collect();
    State { q, v, a, tau }
}

fn check_rnea_derivatives(model: &Model, s: &State) -> std::result::Result<(), String> {
    let mut data = DynamicsData::new(model);
    let (dq, dv) = rnea_derivatives(model, &mut data, &s.q, &s.v, &s.a).unwrap();
    let (dq, dv) = (dq.clone(), dv.clone());
    let tau = data.tau.clone();
    let mut d = DynamicsData::new(model);
    let expected = rnea(model, &mut d, &s.q, &s.v, &s.a).unwrap().to_vec();
    if tau.as_slice() != expected.as_slice() {
        return Err(format!("{}: τ differs from rnea", model.name));
    }
    let fd_q = central_differences(&s.q, |q| {
        rnea(model, &mut d, q, &s.v, &s.a).unwrap().to_vec()
    });
    let fd_v = central_differences(&s.v, |v| {
        rnea(model, &mut d, &s.q, v, &s.a).unwrap().to_vec()
    });
    let (eq, ev) = (error(&dq, &fd_q), error(&dv, &fd_v));
    if eq > TOLERANCE || ev > TOLERANCE {
        return Err(format!(
            "{}: ∂τ/∂q error {eq:e}, ∂τ/∂q̇ error {ev:e}",
            model.name
        ));
    }
    Ok(())
}

fn check_forward_dynamics_derivatives(model: &Model, s: &State) -> std::result::Result<(), String> {
    let mut data = DynamicsData::new(model);
    let (dq, dv, dtau) =
        forward_dynamics_derivatives(model, &mut data, &s.q, &s.v, &s.tau).unwrap();
    let (dq, dv, dtau) = (dq.clone(), dv.clone(), dtau.clone());
    let mut d = DynamicsData::new(model);
    let qdd = forward_dynamics(model, &mut d, &s.q, &s.v, &s.tau)
        .unwrap()
        .to_vec();
    // The same q̈ up to rounding (there by the ABA or the body-frame CRBA).
    let scale = qdd.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    let gap = data
        .qdd
        .iter()
        .zip(&qdd)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    if gap > 1e-10 * scale {
        return Err(format!(
            "{}: q̈ differs from forward_dynamics by {gap:e}",
            model.name
        ));
    }
    let mut fd = |q: &[f64], v: &[f64], t: &[f64]| {
        forward_dynamics(model, &mut d, q, v, t).unwrap().to_vec()
    };
    let fd_q = central_differences(&s.q, |q| fd(q, &s.v, &s.tau));
    let fd_v = central_differences(&s.v, |v| fd(&s.q, v, &s.tau));
    let fd_tau = central_differences(&s.tau, |t| fd(&s.q, &s.v, t));
    let (eq, ev, et) = (error(&dq, &fd_q), error(&dv, &fd_v), error(&dtau, &fd_tau));
    if eq > TOLERANCE || ev > TOLERANCE || et > TOLERANCE {
        return Err(format!(
            "{}: ∂q̈/∂q error {eq:e}, ∂q̈/∂q̇ error {ev:e}, ∂q̈/∂τ error {et:e}",
            model.name
        ));
    }
    // ∂q̈/∂τ is M⁻¹: M (∂q̈/∂τ) = 1 with M from the CRBA.
    let m = crba(model, &mut d, &s.q).unwrap().clone();
    let residual = (&m * &dtau - DMatrix::identity(model.nq(), model.nq()))
        .abs()
        .max();
    if residual > 1e-9 {
        return Err(format!("{}: |M M⁻¹ − 1| = {residual:e}", model.name));
    }
    Ok(())
}

#[test]
fn the_test_models_include_every_built_in_model() {
    for (name, _) in builtin::BUILTIN_MODELS {
        assert!(TEST_MODELS.contains(name), "{name} is not tested");
    }
}

#[test]
fn rnea_derivatives_match_finite_differences_on_every_test_model() {
    for name in TEST_MODELS {
        let model = load(name);
        for seed in 0..4 {
            check_rnea_derivatives(&model, &random_state(&model, seed)).unwrap();
        }
    }
}

#[test]
fn forward_dynamics_derivatives_match_finite_differences_on_every_test_model() {
    for name in TEST_MODELS {
        let model = load(name);
        for seed in 0..4 {
            check_forward_dynamics_derivatives(&model, &random_state(&model, seed)).unwrap();
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn derivatives_match_finite_differences_on_random_hands(seed in any::<u64>()) {
        let model = random_hand(seed);
        prop_assert!(model.has_couplings());
        let s = random_state(&model, seed ^ 0x5eed);
        let rnea_check = check_rnea_derivatives(&model, &s);
        prop_assert!(rnea_check.is_ok(), "{:?}", rnea_check);
        let fd_check = check_forward_dynamics_derivatives(&model, &s);
        prop_assert!(fd_check.is_ok(), "{:?}", fd_check);
    }
}

#[test]
fn bad_input_is_an_error_naming_it() {
    let model = builtin::seed_finger().unwrap();
    let mut data = DynamicsData::new(&model);
    let z = [0.0; 4];
    let err = rnea_derivatives(&model, &mut data, &z, &z, &[0.0; 3]).unwrap_err();
    assert!(err.to_string().contains("qdd"), "{err}");
    let err = rnea_derivatives(&model, &mut data, &z, &[0.0, f64::NAN, 0.0, 0.0], &z).unwrap_err();
    assert!(err.to_string().contains("qd"), "{err}");
    let err = rnea_derivatives(&model, &mut data, &[0.0; 5], &z, &z).unwrap_err();
    assert!(err.to_string().contains('q'), "{err}");
    let err =
        forward_dynamics_derivatives(&model, &mut data, &z, &z, &[f64::INFINITY, 0.0, 0.0, 0.0])
            .unwrap_err();
    assert!(err.to_string().contains("tau"), "{err}");
    let other = builtin::seed_hand().unwrap();
    let err = forward_dynamics_derivatives(&other, &mut data, &[0.0; 20], &[0.0; 20], &[0.0; 20])
        .unwrap_err();
    assert!(err.to_string().contains("sized for another model"), "{err}");
}
