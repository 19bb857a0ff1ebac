//! MLP benchmarks: one prediction (8-10-1), one BFGS epoch and full
//! training runs on a synthetic 8-channel, 2000-sample regression problem;
//! one cost + gradient evaluation at the size of the cross-session EMG
//! problems (12 600 × 32).
//!
//! `bfgs_one_epoch` includes the cost/gradient evaluation at the starting
//! point (one `bfgs` call with `max_epochs = 1`). `train_default` uses the
//! default configuration (15 % validation, early stopping); `train_500_epochs`
//! disables the validation split so exactly 500 BFGS epochs run.

use criterion::{criterion_group, criterion_main, Criterion};
use hand_nn::{
    bfgs, nguyen_widrow, train, Architecture, MseObjective, OptimOptions, StopCriteria,
    TrainerConfig,
};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

/// 2000 samples of 8 "EMG channels" uniform in [0, 1] and a smooth
/// nonlinear target with 1 % noise.
fn synthetic(n: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let x = DMatrix::from_fn(n, 8, |_, _| rng.random_range(0.0..1.0f64));
    let t = DMatrix::from_fn(n, 1, |i, _| {
        let r = |k: usize| -> f64 { x[(i, k)] };
        (r(0) + 2.0 * r(1)).sin() + 0.5 * r(2) * r(3) + (r(4) - r(5)).tanh() + 0.3 * r(6) * r(6)
            - 0.2 * r(7)
    });
    let t = t.map(|v| v + 0.01 * rng.random_range(-1.0..1.0));
    (x, t)
}

fn benches(c: &mut Criterion) {
    let (x, t) = synthetic(2000);
    let mut quick = TrainerConfig::default();
    quick.options = {
        let mut options = OptimOptions::default();
        options.stop = StopCriteria {
            max_epochs: 50,
            ..Default::default()
        };
        options
    };
    let (model, _) = train(&quick, &x, &t).expect("training the benchmark model");
    let mut ws = model.workspace();
    let sample: Vec<f64> = (0..8).map(|k| x[(7, k)]).collect();
    let mut out = [0.0];
    c.bench_function("mlp_predict_8_10_1", |b| {
        b.iter(|| {
            model
                .predict_into(black_box(&sample), &mut ws, &mut out)
                .expect("prediction");
            black_box(out[0])
        })
    });

    let arch = Architecture::paper_default(8, 1).expect("architecture");
    let mut objective = MseObjective::new(arch.clone(), &x, &t).expect("objective");
    let w0 = nguyen_widrow(&arch, (0.0, 1.0), 1).expect("initial weights");
    let mut one_epoch = OptimOptions::default();
    one_epoch.stop = StopCriteria {
        max_epochs: 1,
        ..Default::default()
    };
    c.bench_function("bfgs_one_epoch_2000x8_10_1", |b| {
        b.iter(|| bfgs(&mut objective, black_box(&w0), &one_epoch, None).expect("bfgs"))
    });

    // One cost + gradient evaluation at the size of the cross-session EMG
    // problems: 12 600 rows × 32 features, 10 sigmoid hidden, 1 output.
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let xe = DMatrix::from_fn(12_600, 32, |_, _| rng.random_range(0.0..1.0f64));
    let te = DMatrix::from_fn(12_600, 1, |i, _| xe.row(i).sum() / 32.0);
    let arch_e = Architecture::paper_default(32, 1).expect("architecture");
    let mut objective_e = MseObjective::new(arch_e.clone(), &xe, &te).expect("objective");
    let we = nguyen_widrow(&arch_e, (0.0, 1.0), 1).expect("initial weights");
    let mut ge = nalgebra::DVector::zeros(arch_e.n_params());
    c.bench_function("mse_cost_gradient_12600x32_10_1", |b| {
        b.iter(|| {
            black_box(
                objective_e
                    .cost_gradient(black_box(&we), &mut ge)
                    .expect("cost"),
            )
        })
    });

    let mut group = c.benchmark_group("training");
    group.sample_size(10);
    group.bench_function("train_default_2000x8", |b| {
        b.iter(|| train(&TrainerConfig::default(), black_box(&x), black_box(&t)).expect("train"))
    });
    let mut no_validation = TrainerConfig::default();
    no_validation.split = hand_nn::ValidationSplit::None;
    no_validation.options = {
        let mut options = OptimOptions::default();
        options.stop = StopCriteria {
            max_epochs: 500,
            min_grad: 0.0,
            ..Default::default()
        };
        options
    };
    group.bench_function("train_500_epochs_no_validation_2000x8", |b| {
        b.iter(|| train(&no_validation, black_box(&x), black_box(&t)).expect("train"))
    });
    group.finish();
}

criterion_group!(mlp, benches);
criterion_main!(mlp);
