//! `hand_dynamics::batch` against the per-state calls it batches, state by
//! state, on every test model (the built-in hands, Allegro, LEAP) and
//! random hands (mimic joints, prismatic joints, armature, any gravity),
//! for batch sizes that are and are not multiples of the lane count, with
//! every instruction set this processor has.
//!
//! Tolerance: |batch − per state| ≤ 1e-12 · max(1, max |per-state result|)
//! for τ and M, 1e-9 for q̈ (which carries M⁻¹); the two differ only in
//! the association of the world rotations and ABA's 1/D.

use hand_dynamics::batch::{self, BatchData, InstructionSet, LANES};
use hand_dynamics::{aba, crba, rnea, DynamicsData, DynamicsError, InputError};
use hand_kinematics::{builtin, Model};
use rand::{Rng, SeedableRng};

use crate::common::random_hand;
use dexhand_tests::TEST_MODELS;

const TORQUE_TOLERANCE: f64 = 1e-12;
const ACCELERATION_TOLERANCE: f64 = 1e-9;

/// N random states (rows of nq): q within the limits, q̇, q̈ in [−2, 2],
/// τ in [−0.5, 0.5].
struct States {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
}

fn states(model: &Model, n: usize, seed: u64) -> States {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let nq = model.nq();
    let mut q = Vec::with_capacity(n * nq);
    for _ in 0..n {
        q.extend_from_slice(model.random_configuration(&mut rng).as_slice());
    }
    let mut uniform = |range: f64| -> Vec<f64> {
        (0..n * nq)
            .map(|_| rng.random_range(-range..range))
            .collect()
    };
    let (qd, qdd, tau) = (uniform(2.0), uniform(2.0), uniform(0.5));
    States { q, qd, qdd, tau }
}

fn instruction_sets() -> Vec<InstructionSet> {
    let mut sets = vec![InstructionSet::Baseline];
    if InstructionSet::detect() == InstructionSet::Avx2Fma {
        sets.push(InstructionSet::Avx2Fma);
    }
    sets
}

/// max |a − b| / max(1, max |b|) over one state's results.
fn deviation(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// The worst deviations (RNEA, CRBA, ABA) of the batch from the per-state
/// calls over `n` states of `model`.
fn check_model(model: &Model, n: usize, seed: u64, set: InstructionSet) -> (f64, f64, f64) {
    let nq = model.nq();
    let s = states(model, n, seed);
    let mut data = BatchData::with_instruction_set(model, set).unwrap();
    let mut one = DynamicsData::new(model);
    let mut tau = vec![f64::NAN; n * nq];
    batch::rnea(model, &mut data, &s.q, &s.qd, &s.qdd, &mut tau).unwrap();
    let mut m = vec![f64::NAN; n * nq * nq];
    batch::crba(model, &mut data, &s.q, &mut m).unwrap();
    let mut qdd = vec![f64::NAN; n * nq];
    let coupled = model.has_couplings();
    if coupled {
        let err = batch::aba(model, &mut data, &s.q, &s.qd, &s.tau, &mut qdd).unwrap_err();
        assert!(matches!(err, DynamicsError::Unsupported(_)), "{err}");
    } else {
        batch::aba(model, &mut data, &s.q, &s.qd, &s.tau, &mut qdd).unwrap();
    }
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..n {
        let row = i * nq..(i + 1) * nq;
        let expected = rnea(
            model,
            &mut one,
            &s.q[row.clone()],
            &s.qd[row.clone()],
            &s.qdd[row.clone()],
        )
        .unwrap();
        worst.0 = worst.0.max(deviation(&tau[row.clone()], expected));
        let expected = crba(model, &mut one, &s.q[row.clone()]).unwrap();
        worst.1 = worst.1.max(deviation(
            &m[i * nq * nq..(i + 1) * nq * nq],
            expected.as_slice(),
        ));
        if !coupled {
            let expected = aba(
                model,
                &mut one,
                &s.q[row.clone()],
                &s.qd[row.clone()],
                &s.tau[row.clone()],
            )
            .unwrap();
            worst.2 = worst.2.max(deviation(&qdd[row], expected));
        }
    }
    worst
}

fn assert_close(label: &str, (rnea, crba, aba): (f64, f64, f64)) {
    assert!(
        rnea <= TORQUE_TOLERANCE,
        "{label}: RNEA deviates by {rnea:e}"
    );
    assert!(
        crba <= TORQUE_TOLERANCE,
        "{label}: CRBA deviates by {crba:e}"
    );
    assert!(
        aba <= ACCELERATION_TOLERANCE,
        "{label}: ABA deviates by {aba:e}"
    );
}

fn load(name: &str) -> Model {
    let source = dexhand_tests::model_source(name).unwrap_or_else(|e| panic!("{e}"));
    builtin::load(&source).unwrap()
}

#[test]
fn batch_equals_the_per_state_calls_on_every_test_model() {
    for name in TEST_MODELS {
        let model = load(name);
        for set in instruction_sets() {
            for (seed, n) in [1, LANES - 1, LANES, 2 * LANES + 1, 37]
                .into_iter()
                .enumerate()
            {
                let worst = check_model(&model, n, seed as u64, set);
                assert_close(&format!("{name}, {n} states, {set:?}"), worst);
            }
        }
    }
}

#[test]
fn batch_equals_the_per_state_calls_on_random_hands() {
    for seed in 0..24 {
        let model = random_hand(seed);
        for set in instruction_sets() {
            let n = 2 * LANES + 3;
            let worst = check_model(&model, n, seed, set);
            assert_close(&format!("random hand {seed}, {set:?}"), worst);
        }
    }
}

/// The baseline build and the AVX2 + FMA copy fuse nothing: same bits.
#[test]
fn every_instruction_set_gives_the_same_bits() {
    let sets = instruction_sets();
    for name in ["seed_hand", "allegro_hand/allegro_hand_right.urdf"] {
        let model = load(name);
        let nq = model.nq();
        let n = 3 * LANES + 2;
        let s = states(&model, n, 7);
        let results: Vec<Vec<u64>> = sets
            .iter()
            .map(|&set| {
                let mut data = BatchData::with_instruction_set(&model, set).unwrap();
                let mut tau = vec![0.0; n * nq];
                let mut m = vec![0.0; n * nq * nq];
                let mut qdd = vec![0.0; n * nq];
                batch::rnea(&model, &mut data, &s.q, &s.qd, &s.qdd, &mut tau).unwrap();
                batch::crba(&model, &mut data, &s.q, &mut m).unwrap();
                batch::aba(&model, &mut data, &s.q, &s.qd, &s.tau, &mut qdd).unwrap();
                tau.iter()
                    .chain(&m)
                    .chain(&qdd)
                    .map(|x| x.to_bits())
                    .collect()
            })
            .collect();
        for r in &results[1..] {
            assert!(r == &results[0], "{name}: instruction sets differ");
        }
    }
}

#[test]
fn bad_batch_arguments_are_errors_naming_the_item() {
    let model = builtin::seed_hand().unwrap();
    let nq = model.nq();
    let n = 5;
    let s = states(&model, n, 3);
    let mut data = BatchData::new(&model);
    let mut tau = vec![0.0; n * nq];
    let what = |e: DynamicsError| match e {
        DynamicsError::Input(input) => input.what().to_string(),
        other => panic!("not an input error: {other}"),
    };
    // q of 5 rows and a bit.
    let long = [s.q.as_slice(), &[0.1]].concat();
    let e = batch::rnea(&model, &mut data, &long, &s.qd, &s.qdd, &mut tau).unwrap_err();
    assert_eq!(what(e), "q");
    // q̇ of 4 rows.
    let e = batch::rnea(&model, &mut data, &s.q, &s.qd[nq..], &s.qdd, &mut tau).unwrap_err();
    assert!(what(e).starts_with("qd"));
    let mut bad = s.qdd.clone();
    bad[2 * nq + 3] = f64::NAN;
    let e = batch::rnea(&model, &mut data, &s.q, &s.qd, &bad, &mut tau).unwrap_err();
    assert!(
        matches!(&e, DynamicsError::Input(InputError::NotFinite { what, index: 3, .. }) if what == "qdd of state 2"),
        "{e}"
    );
    let e = batch::rnea(&model, &mut data, &s.q, &s.qd, &s.qdd, &mut tau[1..]).unwrap_err();
    assert_eq!(what(e), "tau (output)");
    let mut m = vec![0.0; n * nq * nq - 1];
    let e = batch::crba(&model, &mut data, &s.q, &mut m).unwrap_err();
    assert_eq!(what(e), "mass_matrices (output)");
    let e = batch::aba(&model, &mut data, &s.q, &s.qd, &s.tau[..nq], &mut tau).unwrap_err();
    assert!(what(e).starts_with("tau"));
    let finger = builtin::seed_finger().unwrap();
    let e = batch::crba(&finger, &mut data, &[0.0; 4], &mut [0.0; 16]).unwrap_err();
    assert_eq!(what(e), "batch data");
}

#[test]
fn an_empty_batch_is_no_work() {
    let model = builtin::seed_hand().unwrap();
    let mut data = BatchData::new(&model);
    batch::rnea(&model, &mut data, &[], &[], &[], &mut []).unwrap();
    batch::crba(&model, &mut data, &[], &mut []).unwrap();
    batch::aba(&model, &mut data, &[], &[], &[], &mut []).unwrap();
}
