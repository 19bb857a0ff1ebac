//! An RBF network with RPCL centres and ROLS weights fits a smooth 2-D
//! function; the online RLS form reaches the same weights.

use hand_nn::{least_squares, rpcl, RbfNetwork, Rls, Rols, RpclConfig};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

fn f(x: f64, y: f64) -> f64 {
    (PI * x).sin() * (0.5 * PI * y).cos() + 0.5 * x * y
}

fn training_set(n: usize, seed: u64) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let inputs = DMatrix::from_fn(n, 2, |_, _| rng.random_range(0.0..1.0));
    let targets = DMatrix::from_fn(n, 1, |t, _| f(inputs[(t, 0)], inputs[(t, 1)]));
    (inputs, targets)
}

fn grid_rmse(net: &mut RbfNetwork) -> f64 {
    let mut sum = 0.0;
    let n = 21;
    for i in 0..n {
        for j in 0..n {
            let (x, y) = (i as f64 / (n - 1) as f64, j as f64 / (n - 1) as f64);
            let e = net.forward(&[x, y]).unwrap()[0] - f(x, y);
            sum += e * e;
        }
    }
    (sum / (n * n) as f64).sqrt()
}

fn trained_network() -> (RbfNetwork, DMatrix<f64>, DMatrix<f64>) {
    let (inputs, targets) = training_set(800, 1);
    let centres = rpcl(&inputs, &{
        let mut config = RpclConfig::default();
        config.initial_units = 30;
        config.seed = 3;
        config
    })
    .unwrap();
    println!(
        "{} units after RPCL, widths {:?}",
        centres.n_units(),
        centres.widths.as_slice()
    );
    // Uniform data: widen the cell-radius widths so that the units overlap.
    let net = centres.to_network(1, 4.0).unwrap();
    (net, inputs, targets)
}

#[test]
fn rpcl_centres_and_rols_weights_fit_a_smooth_function() {
    let (mut net, inputs, targets) = trained_network();
    assert!(net.n_hidden() >= 6, "{} units", net.n_hidden());
    let phi = net.design_matrix(&inputs).unwrap();
    let mut rols = Rols::new(net.n_hidden(), 1, 1.0).unwrap();
    for t in 0..inputs.nrows() {
        let row: Vec<f64> = phi.row(t).iter().copied().collect();
        rols.update(&row, &[targets[(t, 0)]]).unwrap();
    }
    let w = rols.solve().unwrap().clone();
    let w_batch = least_squares(&phi, &targets).unwrap();
    assert!((&w - &w_batch).abs().max() < 1e-6 * w_batch.abs().max().max(1.0));
    net.set_weights(&w).unwrap();
    let rmse = grid_rmse(&mut net);
    println!("grid RMSE {rmse:e} with {} units", net.n_hidden());
    // The function spans about 1.5 (an untrained, zero-weight net is off by
    // ~0.6 RMS); measured 0.0135 on the 21×21 grid including the edges.
    assert!(rmse < 0.02, "grid RMSE {rmse}");
}

#[test]
fn online_rls_through_the_network_reaches_the_batch_fit() {
    let (mut net, inputs, targets) = trained_network();
    let mut batch = net.clone();
    batch.fit_weights(&inputs, &targets).unwrap();
    let mut rls = Rls::new(net.n_hidden(), 1, 1.0, 1e8).unwrap();
    for _ in 0..3 {
        for t in 0..inputs.nrows() {
            net.update_rls(
                &mut rls,
                &[inputs[(t, 0)], inputs[(t, 1)]],
                &[targets[(t, 0)]],
            )
            .unwrap();
        }
    }
    let (r_online, r_batch) = (grid_rmse(&mut net), grid_rmse(&mut batch));
    println!("online RMSE {r_online:e}, batch {r_batch:e}");
    assert!((r_online - r_batch).abs() < 1e-4, "{r_online} vs {r_batch}");
}
