//! Synthetic recordings feed the EMG pipeline (batch and streaming) and the
//! MLP trainer unchanged, and the study's estimator learns them.

use hand_nn::emg::synthetic::{generate, Grasp, SyntheticConfig, SyntheticRecording};
use hand_nn::emg::{process_batch, EmgStream};
use hand_nn::{prediction_accuracy_percent, r_squared, train, TrainerConfig, ValidationSplit};
use nalgebra::DMatrix;

/// Window features and the mean force over each window.
fn dataset(rec: &SyntheticRecording) -> (DMatrix<f64>, DMatrix<f64>) {
    let config = rec.emg_config();
    let batch = process_batch(&config, &rec.emg, None).unwrap();
    let targets = DMatrix::from_fn(batch.features.nrows(), 1, |w, _| {
        let end = batch.window_ends[w];
        rec.force
            .rows(end + 1 - config.window, config.window)
            .mean()
    });
    (batch.features, targets)
}

#[test]
fn stream_and_batch_agree_on_a_synthetic_recording() {
    let mut config = SyntheticConfig::myo_200hz();
    config.duration_s = 4.0;
    let rec = generate(&config, Grasp::ThreeFingerPinch, 3).unwrap();
    let emg_config = rec.emg_config();
    let batch = process_batch(&emg_config, &rec.emg, None).unwrap();
    let mut stream = EmgStream::new(&emg_config, 8).unwrap();
    let mut w = 0;
    let mut row = vec![0.0; 8];
    for t in 0..rec.n_samples() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = rec.emg[(t, c)];
        }
        if stream.push(&row).unwrap() {
            for (j, v) in stream.features().iter().enumerate() {
                assert!((v - batch.features[(w, j)]).abs() <= 1e-12 * (1.0 + v.abs()));
            }
            w += 1;
        }
    }
    assert_eq!(w, batch.features.nrows());
}

#[test]
fn the_study_mlp_learns_thumb_force_from_synthetic_emg_for_every_grasp() {
    let mut config = SyntheticConfig::default();
    config.duration_s = 37.0;
    let mut trainer = TrainerConfig::default();
    trainer.split = ValidationSplit::Tail { fraction: 0.15 };
    for grasp in Grasp::ALL {
        // train on one subject-session (seed), test on another
        let (x, t) = dataset(&generate(&config, grasp, 100).unwrap());
        let (x_test, t_test) = dataset(&generate(&config, grasp, 200).unwrap());
        let (model, _) = train(&trainer, &x, &t).unwrap();
        let y = model.predict_batch(&x_test).unwrap();
        let r2 = r_squared(t_test.as_slice(), y.as_slice()).unwrap();
        let acc = prediction_accuracy_percent(t_test.as_slice(), y.as_slice()).unwrap();
        eprintln!("{grasp}: R² {r2:.3}, accuracy {acc:.1} %");
        assert!(r2 > 0.7, "{grasp}: R² {r2}");
        assert!(acc > 80.0, "{grasp}: accuracy {acc} %");
    }
}
