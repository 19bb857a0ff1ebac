//! End-to-end training: learning a smooth function, early stopping,
//! reproducibility, bad input and model save/load.

use hand_nn::{
    load_json, mse, save_json, train, Activation, LayerSpec, OptimOptions, Optimiser, StopCriteria,
    StopReason, TrainerConfig, ValidationSplit,
};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// n samples of sin on [0, 2π], evenly spaced.
fn sine(n: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let x = DMatrix::from_fn(n, 1, |i, _| {
        std::f64::consts::TAU * i as f64 / (n - 1) as f64
    });
    let t = x.map(f64::sin);
    (x, t)
}

fn test_mse(model: &hand_nn::TrainedMlp) -> f64 {
    // 97 test points strictly between the training points.
    let x = DMatrix::from_fn(97, 1, |i, _| {
        std::f64::consts::TAU * (i as f64 + 0.5) / 97.0
    });
    let y = model.predict_batch(&x).unwrap();
    mse(x.map(f64::sin).as_slice(), y.as_slice()).unwrap()
}

#[test]
fn learns_a_sine_with_bfgs_and_lbfgs() {
    let (x, t) = sine(200);
    for optimiser in [Optimiser::Bfgs, Optimiser::Lbfgs { memory: 10 }] {
        // No validation split: this checks what the optimiser can reach;
        // early stopping is checked on its own below.
        // L-BFGS needs more (cheaper) epochs than BFGS.
        let mut config = TrainerConfig::default();
        config.optimiser = optimiser;
        config.split = ValidationSplit::None;
        config.options = {
            let mut options = OptimOptions::default();
            options.stop = StopCriteria {
                max_epochs: 5000,
                ..Default::default()
            };
            options
        };
        let (model, record) = train(&config, &x, &t).unwrap();
        let e = test_mse(&model);
        println!(
            "{optimiser:?}: test MSE {e:e}, {} epochs, {:?}",
            record.epochs, record.stop_reason
        );
        assert!(e < 1e-4, "{optimiser:?}: test MSE {e:e}");
        assert_eq!(record.train_cost.len(), record.epochs + 1);
        assert!(record.validation_cost.is_empty());
        assert_eq!(record.train_indices.len(), 200);
        assert_eq!(record.best_epoch, record.epochs);
    }
}

#[test]
fn learns_two_outputs_at_once() {
    let x = DMatrix::from_fn(150, 1, |i, _| std::f64::consts::PI * i as f64 / 149.0);
    let t = DMatrix::from_fn(150, 2, |i, k| {
        if k == 0 {
            x[(i, 0)].sin()
        } else {
            10.0 * x[(i, 0)].cos()
        }
    });
    let mut config = TrainerConfig::default();
    config.split = ValidationSplit::None;
    let (model, _) = train(&config, &x, &t).unwrap();
    let y = model.predict(&[1.0]).unwrap();
    assert!((y[0] - 1f64.sin()).abs() < 1e-2, "{y:?}");
    assert!((y[1] - 10.0 * 1f64.cos()).abs() < 1e-1, "{y:?}");
}

#[test]
fn early_stopping_on_an_overparameterised_noisy_problem() {
    // 40 noisy samples (σ ≈ 0.3) of sin and 40 hidden neurons (121 weights):
    // the training error keeps falling while the validation error turns up.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (x, clean) = sine(40);
    let t = clean.map(|v| v + 0.5 * rng.random_range(-1.0..1.0));
    let mut config = TrainerConfig::default();
    config.hidden = vec![LayerSpec::new(40, Activation::Sigmoid)];
    config.split = ValidationSplit::Random { fraction: 0.3 };
    config.options = {
        let mut options = OptimOptions::default();
        options.stop = StopCriteria {
            max_epochs: 2000,
            ..Default::default()
        };
        options
    };
    config.seed = 2;
    let (model, record) = train(&config, &x, &t).unwrap();
    assert_eq!(
        record.stop_reason,
        StopReason::ValidationFailures,
        "{record:?}"
    );
    let v = &record.validation_cost;
    let best = (0..v.len()).min_by(|&a, &b| v[a].total_cmp(&v[b])).unwrap();
    assert_eq!(record.best_epoch, best);
    assert_eq!(record.epochs, best + config.options.stop.max_fail);
    assert!(record.train_cost[record.epochs] < record.train_cost[best]);
    // The returned model carries the best-validation weights: its validation
    // MSE, recomputed from raw data, is the recorded minimum (in the scaled
    // units of the record).
    let xv = x.select_rows(&record.validation_indices);
    let tv = t.select_rows(&record.validation_indices);
    let yv = model.predict_batch(&xv).unwrap();
    let s = model.target_scaler();
    let span = s.max[0] - s.min[0];
    let scaled_mse = mse(tv.as_slice(), yv.as_slice()).unwrap() / (span * span);
    assert!(
        (scaled_mse - v[best]).abs() < 1e-12 * v[best],
        "{scaled_mse} vs {}",
        v[best]
    );
    assert_eq!(model.metadata().best_epoch, best);
    println!(
        "early stopping: best epoch {best}, stopped at {}, validation {:e} -> {:e}",
        record.epochs, v[best], v[record.epochs]
    );
}

#[test]
fn same_seed_same_weights_bit_for_bit() {
    let (x, t) = sine(80);
    let mut config = TrainerConfig::default();
    config.seed = 9;
    let (a, ra) = train(&config, &x, &t).unwrap();
    let (b, rb) = train(&config, &x, &t).unwrap();
    let bits = |m: &hand_nn::TrainedMlp| -> Vec<u64> {
        m.mlp().params().iter().map(|v| v.to_bits()).collect()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(ra, rb);
    let (c, _) = train(
        &{
            let mut config_ = config;
            config_.seed = 10;
            config_
        },
        &x,
        &t,
    )
    .unwrap();
    assert_ne!(bits(&a), bits(&c));
}

#[test]
fn bad_input_is_an_error_naming_it() {
    let (x, t) = sine(30);
    let config = TrainerConfig::default();
    let msg = |r: hand_nn::Result<_>| match r {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    };
    let mut xn = x.clone();
    xn[(4, 0)] = f64::NAN;
    assert!(msg(train(&config, &xn, &t)).contains("training inputs"));
    let mut tn = t.clone();
    tn[(2, 0)] = f64::INFINITY;
    assert!(msg(train(&config, &x, &tn)).contains("training targets"));
    let e = msg(train(&config, &x, &t.rows(0, 29).into_owned()));
    assert!(e.contains("training targets") && e.contains("rows"), "{e}");
    let mut zero_hidden = TrainerConfig::default();
    zero_hidden.hidden = vec![LayerSpec::new(0, Activation::Sigmoid)];
    assert!(msg(train(&zero_hidden, &x, &t)).contains("hidden layer 1"));
    let empty = DMatrix::<f64>::zeros(0, 1);
    assert!(msg(train(&config, &empty, &empty)).contains("training inputs"));
    let mut too_few = TrainerConfig::default();
    too_few.split = ValidationSplit::Random { fraction: 0.01 };
    assert!(msg(train(&too_few, &x, &t)).contains("validation split"));
}

#[test]
fn save_load_round_trip_predicts_identically() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let x = DMatrix::from_fn(120, 3, |_, _| rng.random_range(-2.0..5.0f64));
    let t = DMatrix::from_fn(120, 1, |i, _| x[(i, 0)] * x[(i, 1)] - x[(i, 2)].sin());
    let (model, _) = train(&TrainerConfig::default(), &x, &t).unwrap();
    let path = std::env::temp_dir().join(format!("hand-nn-roundtrip-{}.json", std::process::id()));
    save_json(&model, &path).unwrap();
    let loaded = load_json(&path).unwrap();
    assert_eq!(loaded, model);
    let batch = loaded.predict_batch(&x).unwrap();
    for i in 0..20 {
        let xi: Vec<f64> = (0..3).map(|k| x[(i, k)] * 1.7 - 0.3).collect();
        let (a, b) = (model.predict(&xi).unwrap(), loaded.predict(&xi).unwrap());
        assert_eq!(a[0].to_bits(), b[0].to_bits());
        // The batch path agrees with the single-sample path.
        let row: Vec<f64> = (0..3).map(|k| x[(i, k)]).collect();
        assert_eq!(
            loaded.predict(&row).unwrap()[0].to_bits(),
            batch[(i, 0)].to_bits()
        );
    }
    // A tampered file is rejected with a message naming the problem.
    let text = std::fs::read_to_string(&path).unwrap();
    let bad = text.replacen("\"dexhand-mlp\"", "\"other\"", 1);
    let e = hand_nn::from_json(&bad, "tampered")
        .unwrap_err()
        .to_string();
    assert!(e.contains("tampered") && e.contains("format"), "{e}");
    std::fs::remove_file(&path).unwrap();
    let e = load_json(&path).unwrap_err().to_string();
    assert!(e.contains("hand-nn-roundtrip"), "{e}");
}

#[test]
fn out_of_range_inputs_give_finite_outputs() {
    let (x, t) = sine(60);
    let (model, _) = train(&TrainerConfig::default(), &x, &t).unwrap();
    for v in [-1e6, -100.0, 0.0, 1e3, 1e8] {
        let y = model.predict(&[v]).unwrap();
        assert!(y[0].is_finite(), "input {v} -> {y:?}");
    }
    assert!(model.predict(&[f64::NAN]).is_err());
    assert!(model.predict(&[1.0, 2.0]).is_err());
}
