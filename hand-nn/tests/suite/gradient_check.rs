//! The analytic back-propagation gradient of the MSE agrees with central
//! finite differences for random architectures, weights and data, for
//! sample counts that exercise the scalar tail, the register tiles and
//! several row blocks of the batched evaluation.

use hand_nn::{Activation, Architecture, LayerSpec, MseObjective};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn activation() -> impl Strategy<Value = Activation> {
    prop_oneof![
        Just(Activation::Sigmoid),
        Just(Activation::Tanh),
        Just(Activation::Linear)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn backprop_matches_central_differences(
        inputs in 1usize..5,
        hidden in prop::collection::vec((1usize..7, activation()), 0..4),
        outputs in 1usize..4,
        output_activation in activation(),
        // Fewer rows than one register tile (8), several tiles, and more
        // than one block of 256 rows with a partial last block.
        samples in prop_oneof![1usize..8, 8usize..40, 250usize..600],
        seed in any::<u64>(),
    ) {
        let hidden: Vec<LayerSpec> = hidden.iter().map(|&(n, a)| LayerSpec::new(n, a)).collect();
        let arch = Architecture::new(inputs, &hidden, LayerSpec::new(outputs, output_activation)).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let x = DMatrix::from_fn(samples, inputs, |_, _| rng.random_range(-1.0..1.0));
        let t = DMatrix::from_fn(samples, outputs, |_, _| rng.random_range(-1.0..1.0));
        let w = DVector::from_fn(arch.n_params(), |_, _| rng.random_range(-2.0..2.0));
        let mut obj = MseObjective::new(arch.clone(), &x, &t).unwrap();
        let mut g = DVector::zeros(arch.n_params());
        let c = obj.cost_gradient(&w, &mut g).unwrap();
        prop_assert!((c - obj.cost(&w).unwrap()).abs() <= 1e-14 * c.max(1.0));
        for i in 0..w.len() {
            let h = 1e-6 * w[i].abs().max(1.0);
            let (mut wp, mut wm) = (w.clone(), w.clone());
            wp[i] += h;
            wm[i] -= h;
            let fd = (obj.cost(&wp).unwrap() - obj.cost(&wm).unwrap()) / (2.0 * h);
            prop_assert!(
                (g[i] - fd).abs() <= 1e-7 + 1e-6 * fd.abs(),
                "parameter {} of {}: analytic {} vs central difference {}", i, w.len(), g[i], fd
            );
        }
    }
}
