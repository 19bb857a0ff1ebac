//! The derivatives of the accelerations with joint stops
//! (`JointLimitStop::acceleration_derivatives`) against central finite
//! differences of `JointLimitStop::acceleration`, with some coordinates
//! held on a stop: on every test model and random hands with mimic joints,
//! damping, friction and armature.
//!
//! Each held coordinate sits on its upper stop moving outward (q̇ = 0.5) and
//! pushed outward (τ = 1), so a change of q̇ or τ of the size of the step
//! keeps the held set; its q is not differenced (lowering it frees the
//! coordinate: the derivative there is one-sided). Step and tolerance:
//! `common::differences`.

use hand_dynamics::{forward_dynamics_derivatives, DynamicsData, JointLimitStop};
use hand_kinematics::{builtin, Model};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};

use crate::common::differences::{central_differences_in, error_in, load, TOLERANCE};
use crate::common::random_hand;
use dexhand_tests::TEST_MODELS;

struct State {
    q: Vec<f64>,
    v: Vec<f64>,
    tau: Vec<f64>,
    /// The coordinates placed on their upper stop.
    on_stop: Vec<bool>,
}

/// Every third coordinate with a finite range on its upper stop (moving and
/// pushed outward), the others inside their range with |q̇| in [0.2, 2] and
/// τ in [−0.3, 0.3].
fn state_on_stops(model: &Model, seed: u64) -> State {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (lo, up) = (model.lower_limits(), model.upper_limits());
    let n = model.nq();
    let on_stop: Vec<bool> = (0..n)
        .map(|i| i % 3 == 0 && up[i].is_finite() && lo[i] < up[i])
        .collect();
    let mut q = vec![0.0; n];
    let mut v = vec![0.0; n];
    let mut tau = vec![0.0; n];
    for i in 0..n {
        if on_stop[i] {
            (q[i], v[i], tau[i]) = (up[i], 0.5, 1.0);
        } else {
            let (a, b) = (lo[i].max(-3.0), up[i].min(3.0));
            q[i] = a + (b - a) * rng.random_range(0.25..0.75);
            let s = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
            v[i] = s * rng.random_range(0.2..2.0);
            tau[i] = rng.random_range(-0.3..0.3);
        }
    }
    State { q, v, tau, on_stop }
}

/// Checks the derivatives at `s`; returns how many coordinates were held.
fn check(model: &Model, s: &State) -> Result<usize, String> {
    let n = model.nq();
    let mut stops = JointLimitStop::new(model);
    let mut data = DynamicsData::new(model);
    let (dq, dv, dtau) = stops
        .acceleration_derivatives(model, &mut data, &s.q, &s.v, &s.tau)
        .map(|(a, b, c)| (a.clone(), b.clone(), c.clone()))
        .map_err(|e| e.to_string())?;
    let mut d = DynamicsData::new(model);
    let mut acceleration = |q: &[f64], v: &[f64], t: &[f64]| {
        let mut out = vec![0.0; n];
        stops
            .acceleration(model, &mut d, q, v, t, &mut out)
            .unwrap();
        out
    };
    let qdd = acceleration(&s.q, &s.v, &s.tau);
    let held: Vec<bool> = (0..n).map(|i| s.on_stop[i] && qdd[i] == 0.0).collect();
    // Held rows are zero: q̈ᵢ stays 0 whatever moves.
    for i in (0..n).filter(|&i| held[i]) {
        for m in [&dq, &dv, &dtau] {
            if m.row(i).iter().any(|x| *x != 0.0) {
                return Err(format!("{}: held row {i} is not zero", model.name));
            }
        }
    }
    let free_q: Vec<usize> = (0..n).filter(|&i| !held[i]).collect();
    let all: Vec<usize> = (0..n).collect();
    let fd_q = central_differences_in(&s.q, &free_q, |q| acceleration(q, &s.v, &s.tau));
    let fd_v = central_differences_in(&s.v, &all, |v| acceleration(&s.q, v, &s.tau));
    let fd_tau = central_differences_in(&s.tau, &all, |t| acceleration(&s.q, &s.v, t));
    let (eq, ev, et) = (
        error_in(&dq, &fd_q, &free_q),
        error_in(&dv, &fd_v, &all),
        error_in(&dtau, &fd_tau, &all),
    );
    if eq > TOLERANCE || ev > TOLERANCE || et > TOLERANCE {
        return Err(format!(
            "{}: ∂q̈/∂q error {eq:e}, ∂q̈/∂q̇ error {ev:e}, ∂q̈/∂τ error {et:e}",
            model.name
        ));
    }
    Ok(held.iter().filter(|h| **h).count())
}

#[test]
fn held_derivatives_match_finite_differences_on_every_test_model() {
    for name in TEST_MODELS {
        let model = load(name);
        for seed in 0..3 {
            let held = check(&model, &state_on_stops(&model, seed)).unwrap();
            assert!(held > 0, "{name}: no coordinate held");
        }
    }
}

#[test]
fn with_nothing_held_they_are_the_forward_dynamics_derivatives() {
    let model = builtin::seed_hand().unwrap();
    let n = model.nq();
    let (lo, up) = (model.lower_limits(), model.upper_limits());
    let q: Vec<f64> = (0..n).map(|i| 0.5 * (lo[i] + up[i])).collect();
    let (v, tau) = (vec![0.3; n], vec![0.1; n]);
    let mut stops = JointLimitStop::new(&model);
    let mut data = DynamicsData::new(&model);
    let held = stops
        .acceleration_derivatives(&model, &mut data, &q, &v, &tau)
        .map(|(a, b, c)| (a.clone(), b.clone(), c.clone()))
        .unwrap();
    let mut d = DynamicsData::new(&model);
    let free = forward_dynamics_derivatives(&model, &mut d, &q, &v, &tau).unwrap();
    assert_eq!((&held.0, &held.1, &held.2), free);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn held_derivatives_match_finite_differences_on_random_hands(seed in any::<u64>()) {
        let model = random_hand(seed);
        let outcome = check(&model, &state_on_stops(&model, seed ^ 0x5eed));
        prop_assert!(outcome.is_ok(), "{:?}", outcome);
    }
}

#[test]
fn held_derivatives_do_not_allocate() {
    for name in ["seed_hand", "seed_finger_coupled", "biomimetic_hand"] {
        let model = builtin::by_name(name).unwrap();
        let s = state_on_stops(&model, 1);
        let mut stops = JointLimitStop::new(&model);
        let mut data = DynamicsData::new(&model);
        let before = dexhand_tests::allocation_count();
        for _ in 0..5 {
            stops
                .acceleration_derivatives(&model, &mut data, &s.q, &s.v, &s.tau)
                .unwrap();
        }
        let count = dexhand_tests::allocation_count() - before;
        assert_eq!(count, 0, "{name}: {count} allocations");
    }
}
