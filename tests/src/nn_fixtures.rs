//! Networks for the tests of the crates that use hand-nn's EMG models
//! (feature `nn`): a network of the paper's shape with random weights,
//! whose output varies with every feature, and the metadata of a network
//! no optimiser trained.

use hand_nn::{Architecture, MinMaxScaler, Mlp, ModelMetadata, StopReason, TrainedMlp};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The metadata of an untrained network: no optimiser, no samples, no epochs.
pub fn untrained_metadata() -> ModelMetadata {
    ModelMetadata {
        crate_version: "test".into(),
        optimiser: "none".into(),
        seed: 0,
        train_samples: 0,
        validation_samples: 0,
        epochs: 0,
        best_epoch: 0,
        stop_reason: StopReason::MaxEpochs,
        train_cost: 0.0,
        validation_cost: None,
    }
}

/// The paper's network shape (`inputs` → 10 sigmoid → 1) with weights
/// uniform in [−1.5, 1.5) from a ChaCha8 stream of `seed`, its input scaler
/// fitted on `features` and a target scaler to [0, 1]: the plumbing tests
/// need a network whose output varies with every feature, not a trained
/// one.
pub fn random_network(inputs: usize, features: &DMatrix<f64>, seed: u64) -> TrainedMlp {
    let arch = Architecture::paper_default(inputs, 1).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let params = DVector::from_fn(arch.n_params(), |_, _| rng.random_range(-1.5..1.5));
    let target = MinMaxScaler::fit(&DMatrix::from_column_slice(2, 1, &[0.0, 1.0])).unwrap();
    TrainedMlp::new(
        Mlp::new(arch, params).unwrap(),
        MinMaxScaler::fit(features).unwrap(),
        target,
        untrained_metadata(),
    )
    .unwrap()
}
