//! Prediction of one sample (and one evaluation of the training objective)
//! allocates nothing once the workspace exists, counted by a global
//! allocator. In its own test binary so no other test allocates meanwhile.

use hand_nn::{
    nguyen_widrow, train, Architecture, MseObjective, OptimOptions, StopCriteria, TrainerConfig,
};
use nalgebra::{DMatrix, DVector};

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = dexhand_tests::allocation_count();
    f();
    dexhand_tests::allocation_count() - before
}

#[test]
fn hot_paths_allocate_nothing() {
    // 8 inputs, 10 sigmoid hidden, 1 output, as in the benchmarks.
    let x = DMatrix::from_fn(100, 8, |i, k| ((i * 7 + k * 3) % 11) as f64 / 10.0);
    let t = DMatrix::from_fn(100, 1, |i, _| (x[(i, 0)] - x[(i, 3)] * x[(i, 5)]).sin());
    let mut config = TrainerConfig::default();
    config.options = {
        let mut options = OptimOptions::default();
        options.stop = StopCriteria {
            max_epochs: 20,
            ..Default::default()
        };
        options
    };
    let (model, _) = train(&config, &x, &t).unwrap();
    let mut ws = model.workspace();
    let mut out = [0.0];
    let samples: Vec<[f64; 8]> = (0..50)
        .map(|i| std::array::from_fn(|k| x[(i, k)] * 3.0 - 1.0))
        .collect();
    let mut sum = 0.0;
    let n = allocations_during(|| {
        for s in &samples {
            model.predict_into(s, &mut ws, &mut out).unwrap();
            sum += out[0];
        }
    });
    assert_eq!(n, 0, "TrainedMlp::predict_into allocated {n} times");
    assert!(sum.is_finite());

    let mut mlp_ws = model.mlp().workspace();
    let n = allocations_during(|| {
        for s in &samples {
            sum += model.mlp().forward(s, &mut mlp_ws).unwrap()[0];
        }
    });
    assert_eq!(n, 0, "Mlp::forward allocated {n} times");

    let arch = Architecture::paper_default(8, 1).unwrap();
    let mut obj = MseObjective::new(arch.clone(), &x, &t).unwrap();
    let w = nguyen_widrow(&arch, (0.0, 1.0), 3).unwrap();
    let mut g = DVector::zeros(arch.n_params());
    let n = allocations_during(|| {
        sum += obj.cost_gradient(&w, &mut g).unwrap() + obj.cost(&w).unwrap();
    });
    assert_eq!(n, 0, "MseObjective evaluation allocated {n} times");
    assert!(sum.is_finite());

    // The counter does count: a prediction through the allocating wrapper.
    let n = allocations_during(|| sum += model.predict(&samples[0]).unwrap()[0]);
    assert!(n > 0);
}
