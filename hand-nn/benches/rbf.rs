//! One RBF forward pass, one RLS / ROLS update, one EMG stream sample.

use criterion::{criterion_group, criterion_main, Criterion};
use hand_nn::emg::{EmgConfig, EmgStream};
use hand_nn::{RbfNetwork, Rls, Rols};
use nalgebra::{DMatrix, DVector};
use std::hint::black_box;

fn network(n: usize, k: usize, m: usize) -> RbfNetwork {
    let centres = DMatrix::from_fn(n, k, |j, i| ((i * n + j) as f64 * 0.7).sin());
    let mut net = RbfNetwork::new(centres, DVector::from_element(k, 0.5), m).unwrap();
    net.set_weights(&DMatrix::from_fn(k, m, |i, o| (i + o) as f64 * 0.01))
        .unwrap();
    net
}

fn bench(c: &mut Criterion) {
    // Sizes of the paper's finger controller: 4 inputs (q, q̇ of a 2-link
    // finger), 25 units, 2 outputs.
    let (n, k, m) = (4, 25, 2);
    let x = [0.1, -0.2, 0.3, 0.05];
    let target = [0.4, -0.1];

    let mut net = network(n, k, m);
    c.bench_function("rbf_forward_4x25x2", |b| {
        b.iter(|| black_box(net.forward(black_box(&x)).unwrap()[0]))
    });

    // A persistently exciting input cycle (a constant input with λ < 1 winds
    // the covariance up until the update reports it).
    let inputs: Vec<[f64; 4]> = (0..256)
        .map(|t| std::array::from_fn(|j| ((t * (j + 1)) as f64 * 0.61).sin()))
        .collect();
    let mut net = network(n, k, m);
    let mut rls = Rls::new(k, m, 0.999, 1e3).unwrap();
    let mut t = 0;
    c.bench_function("rbf_forward_plus_rls_update_25x2", |b| {
        b.iter(|| {
            t = (t + 1) % inputs.len();
            net.update_rls(&mut rls, black_box(&inputs[t]), black_box(&target))
                .unwrap()
        })
    });

    let probe = network(n, k, m);
    let phis: Vec<Vec<f64>> = inputs
        .iter()
        .map(|x| {
            let mut phi = vec![0.0; k];
            probe.hidden_into(x, &mut phi).unwrap();
            phi
        })
        .collect();
    let mut rols = Rols::new(k, m, 0.999).unwrap();
    let mut t = 0;
    c.bench_function("rols_update_25x2", |b| {
        b.iter(|| {
            t = (t + 1) % phis.len();
            rols.update(black_box(&phis[t]), black_box(&target))
                .unwrap()
        })
    });

    let mut stream = EmgStream::new(&EmgConfig::myo_200hz(), 8).unwrap();
    let sample = [3.0, -2.0, 1.0, 0.0, 5.0, -7.0, 2.0, 1.0];
    c.bench_function("emg_stream_push_8ch", |b| {
        b.iter(|| stream.push(black_box(&sample)).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
