//! ROLS and RLS against closed-form (weighted) least squares.

use hand_nn::{least_squares, weighted_least_squares, NnError, Rls, Rols};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const N: usize = 300;
const K: usize = 8;
const M: usize = 3;

/// A well-conditioned random regression problem with a noisy linear target.
fn problem(seed: u64) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let phi = DMatrix::from_fn(N, K, |_, _| rng.random_range(-1.0..1.0));
    let w = DMatrix::from_fn(K, M, |_, _| rng.random_range(-2.0..2.0));
    let noise = DMatrix::from_fn(N, M, |_, _| rng.random_range(-0.1..0.1));
    let y = &phi * w + noise;
    (phi, y)
}

fn rel_diff(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).abs().max() / b.abs().max().max(1.0)
}

fn run_rols(phi: &DMatrix<f64>, y: &DMatrix<f64>, lambda: f64) -> Rols {
    let mut rols = Rols::new(K, M, lambda).unwrap();
    let mut row = vec![0.0; K];
    let mut target = vec![0.0; M];
    for t in 0..phi.nrows() {
        row.iter_mut()
            .enumerate()
            .for_each(|(j, v)| *v = phi[(t, j)]);
        target
            .iter_mut()
            .enumerate()
            .for_each(|(o, v)| *v = y[(t, o)]);
        rols.update(&row, &target).unwrap();
    }
    rols
}

fn run_rls(phi: &DMatrix<f64>, y: &DMatrix<f64>, lambda: f64, delta: f64) -> Rls {
    let mut rls = Rls::new(K, M, lambda, delta).unwrap();
    let mut row = vec![0.0; K];
    let mut target = vec![0.0; M];
    for t in 0..phi.nrows() {
        row.iter_mut()
            .enumerate()
            .for_each(|(j, v)| *v = phi[(t, j)]);
        target
            .iter_mut()
            .enumerate()
            .for_each(|(o, v)| *v = y[(t, o)]);
        rls.update(&row, &target).unwrap();
    }
    rls
}

#[test]
fn rols_equals_batch_least_squares_without_forgetting() {
    for seed in 0..5 {
        let (phi, y) = problem(seed);
        let w_batch = least_squares(&phi, &y).unwrap();
        let mut rols = run_rols(&phi, &y, 1.0);
        let w = rols.solve().unwrap().clone();
        let d = rel_diff(&w, &w_batch);
        assert!(d < 1e-10, "seed {seed}: ROLS vs batch {d:e}");
        // The accumulated residual is the minimal cost ‖Y − Φ W‖².
        let cost = (&y - &phi * &w_batch).norm_squared();
        assert!(
            (rols.cost() - cost).abs() < 1e-10 * cost,
            "{} vs {cost}",
            rols.cost()
        );
        // R is upper triangular and RᵀR = ΦᵀΦ.
        let r = rols.r();
        for j in 0..K {
            for i in j + 1..K {
                assert_eq!(r[(i, j)], 0.0);
            }
        }
        let gram = phi.transpose() * &phi;
        assert!(rel_diff(&(r.transpose() * r), &gram) < 1e-12);
    }
}

#[test]
fn rols_with_forgetting_equals_exponentially_weighted_least_squares() {
    for (seed, lambda) in [(10, 0.99f64), (11, 0.95), (12, 0.9)] {
        let (phi, y) = problem(seed);
        let weights = DVector::from_fn(N, |t, _| lambda.powi((N - 1 - t) as i32));
        let w_closed = weighted_least_squares(&phi, &y, &weights).unwrap();
        let mut rols = run_rols(&phi, &y, lambda);
        let w = rols.solve().unwrap().clone();
        let d = rel_diff(&w, &w_closed);
        assert!(d < 1e-10, "λ = {lambda}: ROLS vs weighted LS {d:e}");
        // and it really differs from the unweighted solution
        let w_plain = least_squares(&phi, &y).unwrap();
        assert!(rel_diff(&w, &w_plain) > 1e-4);
        let mut cost = 0.0;
        let res = &y - &phi * &w_closed;
        for t in 0..N {
            cost += weights[t] * res.row(t).norm_squared();
        }
        assert!((rols.cost() - cost).abs() < 1e-9 * cost);
    }
}

#[test]
fn rls_equals_its_regularised_closed_form_and_converges_to_least_squares() {
    let (phi, y) = problem(20);
    // Exact: W_N = (ΦᵀΛΦ + λᴺ I/δ)⁻¹ ΦᵀΛY.
    for (lambda, delta) in [(1.0f64, 10.0), (0.98, 10.0)] {
        let rls = run_rls(&phi, &y, lambda, delta);
        let mut a = DMatrix::identity(K, K) * (lambda.powi(N as i32) / delta);
        let mut b = DMatrix::zeros(K, M);
        for t in 0..N {
            let w = lambda.powi((N - 1 - t) as i32);
            let p = phi.row(t).transpose();
            a += w * &p * p.transpose();
            b += w * &p * y.row(t);
        }
        let closed = a.clone().lu().solve(&b).unwrap();
        let d = rel_diff(rls.weights(), &closed);
        assert!(d < 1e-9, "λ = {lambda}: RLS vs closed form {d:e}");
        // P = (ΦᵀΛΦ + λᴺ I/δ)⁻¹
        let p_inv = a.try_inverse().unwrap();
        assert!(rel_diff(rls.covariance(), &p_inv) < 1e-9);
    }
    // Weak prior: the same solution as batch least squares.
    let rls = run_rls(&phi, &y, 1.0, 1e10);
    let w_batch = least_squares(&phi, &y).unwrap();
    let d = rel_diff(rls.weights(), &w_batch);
    assert!(d < 1e-7, "RLS vs batch {d:e}");
}

#[test]
fn rls_tracks_a_changing_system_with_forgetting() {
    let mut rng = ChaCha8Rng::seed_from_u64(30);
    let mut rls = Rls::new(2, 1, 0.95, 1e6).unwrap();
    for t in 0..600 {
        let x: f64 = rng.random_range(-1.0..1.0);
        let gain = if t < 300 { 2.0 } else { -1.0 };
        rls.update(&[x, 1.0], &[gain * x + 0.5]).unwrap();
    }
    // Data before the switch carry weight 0.95³⁰⁰ ≈ 2e-7 at the end.
    assert!(
        (rls.weights()[(0, 0)] + 1.0).abs() < 1e-5,
        "{}",
        rls.weights()
    );
    assert!(
        (rls.weights()[(1, 0)] - 0.5).abs() < 1e-5,
        "{}",
        rls.weights()
    );
}

#[test]
fn bad_inputs_are_named() {
    let err = Rols::new(3, 1, 0.0).unwrap_err();
    assert!(err.to_string().contains("forgetting factor"), "{err}");
    let err = Rls::new(3, 1, 1.5, 1.0).unwrap_err();
    assert!(err.to_string().contains("forgetting factor"), "{err}");
    let err = Rls::new(3, 1, 1.0, -1.0).unwrap_err();
    assert!(err.to_string().contains("δ"), "{err}");
    let mut rols = Rols::new(3, 1, 1.0).unwrap();
    let err = rols.update(&[1.0, f64::NAN, 0.0], &[1.0]).unwrap_err();
    assert!(err.to_string().contains("ROLS regressors"), "{err}");
    let err = rols.update(&[1.0, 0.0, 0.0], &[1.0, 2.0]).unwrap_err();
    assert!(
        err.to_string().contains("ROLS target has 2 entries"),
        "{err}"
    );
    // Two samples cannot determine three weights.
    rols.update(&[1.0, 0.0, 0.0], &[1.0]).unwrap();
    rols.update(&[0.0, 1.0, 0.0], &[1.0]).unwrap();
    assert!(matches!(rols.solve(), Err(NnError::Singular(_))));
    let mut rls = Rls::new(2, 1, 1.0, 1.0).unwrap();
    let err = rls.update(&[1.0], &[1.0]).unwrap_err();
    assert!(err.to_string().contains("RLS regressors"), "{err}");
    let err = rls.update(&[1.0, 2.0], &[f64::INFINITY]).unwrap_err();
    assert!(err.to_string().contains("RLS target"), "{err}");
    let err = weighted_least_squares(
        &DMatrix::identity(2, 2),
        &DMatrix::zeros(2, 1),
        &DVector::from_column_slice(&[1.0, -1.0]),
    )
    .unwrap_err();
    assert!(err.to_string().contains("weight 1"), "{err}");
}

mod laws {
    use super::*;
    use proptest::prelude::{any, prop_assert, proptest, ProptestConfig};

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// ROLS (with any λ) equals weighted batch least squares for random
        /// sizes and data.
        #[test]
        fn rols_is_weighted_least_squares(
            k in 1usize..7,
            m in 1usize..4,
            extra in 0usize..40,
            lambda in 0.8f64..=1.0,
            seed in any::<u64>(),
        ) {
            let n = k + 5 + extra;
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let phi = DMatrix::from_fn(n, k, |_, _| rng.random_range(-1.0..1.0));
            let y = DMatrix::from_fn(n, m, |_, _| rng.random_range(-3.0..3.0));
            let weights = DVector::from_fn(n, |t, _| lambda.powi((n - 1 - t) as i32));
            let closed = weighted_least_squares(&phi, &y, &weights).unwrap();
            let mut rols = Rols::new(k, m, lambda).unwrap();
            for t in 0..n {
                let row: Vec<f64> = phi.row(t).iter().copied().collect();
                let target: Vec<f64> = y.row(t).iter().copied().collect();
                rols.update(&row, &target).unwrap();
            }
            let w = rols.solve().unwrap();
            prop_assert!(rel_diff(w, &closed) < 1e-9, "{}", rel_diff(w, &closed));
        }
    }
}
