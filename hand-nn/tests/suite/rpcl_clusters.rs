//! RPCL finds the number of clusters of seeded Gaussian mixtures and
//! discards the surplus units.

use hand_nn::{rpcl, NnError, RpclConfig};
use nalgebra::DMatrix;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr_free::normal;

/// Box–Muller normal samples, so the test needs no extra crate.
mod rand_distr_free {
    use rand::Rng;
    pub fn normal(rng: &mut impl Rng) -> f64 {
        let u1: f64 = rng.random::<f64>().max(1e-300);
        let u2: f64 = rng.random();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

fn mixture(means: &[[f64; 2]], sigma: f64, per_cluster: usize, seed: u64) -> DMatrix<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = means.len() * per_cluster;
    let mut data = DMatrix::zeros(n, 2);
    for (c, m) in means.iter().enumerate() {
        for s in 0..per_cluster {
            let t = c * per_cluster + s;
            data[(t, 0)] = m[0] + sigma * normal(&mut rng);
            data[(t, 1)] = m[1] + sigma * normal(&mut rng);
        }
    }
    data
}

/// Each true mean has exactly one centre within `tol`, and vice versa.
fn assert_matches(centres: &DMatrix<f64>, means: &[[f64; 2]], tol: f64) {
    assert_eq!(centres.ncols(), means.len(), "centres {centres}");
    for m in means {
        let near = centres
            .column_iter()
            .filter(|c| ((c[0] - m[0]).powi(2) + (c[1] - m[1]).powi(2)).sqrt() < tol)
            .count();
        assert_eq!(
            near, 1,
            "mean {m:?} has {near} centres within {tol}: {centres}"
        );
    }
}

fn run(means: &[[f64; 2]], units: usize, seed: u64) -> hand_nn::RpclResult {
    let sigma = 0.05;
    let data = mixture(means, sigma, 150, seed);
    let mut config = RpclConfig::default();
    config.initial_units = units;
    config.seed = seed;
    let result = rpcl(&data, &config).unwrap();
    println!(
        "k = {} after {} epochs (pruned {}, converged {}), wins {:?}\n{}\nwidths {}",
        result.n_units(),
        result.epochs,
        result.pruned,
        result.converged,
        result.wins,
        result.centres,
        result.widths
    );
    result
}

const THREE: [[f64; 2]; 3] = [[0.0, 0.0], [1.0, 0.2], [0.4, 1.0]];
const FIVE: [[f64; 2]; 5] = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [0.5, 0.5]];

#[test]
fn three_clusters_from_eight_units() {
    for seed in 1..=20 {
        let r = run(&THREE, 8, seed);
        assert_matches(&r.centres, &THREE, 0.05);
        assert_eq!(r.pruned, 5);
    }
}

#[test]
fn five_clusters_from_ten_units() {
    for seed in 21..=40 {
        let r = run(&FIVE, 10, seed);
        assert_matches(&r.centres, &FIVE, 0.05);
        assert_eq!(r.pruned, 5);
    }
}

#[test]
fn widths_track_the_cluster_spread() {
    // The width rule's fixed point is b² = E‖y − c‖² = 2σ² for 2-D isotropic
    // clusters of standard deviation σ around the converged centre.
    let r = run(&THREE, 8, 7);
    let expected = (2.0f64).sqrt() * 0.05;
    for b in r.widths.iter() {
        assert!(
            (b - expected).abs() < 0.25 * expected,
            "b = {b}, expected ≈ {expected}"
        );
    }
}

#[test]
fn seeded_runs_are_reproducible() {
    let a = run(&FIVE, 10, 11);
    let b = run(&FIVE, 10, 11);
    assert_eq!(a, b);
}

#[test]
fn bad_parameters_are_named() {
    let data = mixture(&THREE, 0.05, 10, 0);
    let mut paper_order = RpclConfig::default();
    paper_order.winner_rate = 0.01;
    paper_order.rival_rate = 0.05;
    let err = rpcl(&data, &paper_order).unwrap_err();
    assert!(err.to_string().contains("rival_rate"), "{err}");
    let mut too_many = RpclConfig::default();
    too_many.initial_units = 100;
    assert!(matches!(
        rpcl(&data, &too_many),
        Err(NnError::InsufficientData { .. })
    ));
    let mut nan = data.clone();
    nan[(3, 1)] = f64::NAN;
    let err = rpcl(&nan, &RpclConfig::default()).unwrap_err();
    assert!(err.to_string().contains("RPCL data"), "{err}");
}
