//! The streaming EMG chain equals the batch chain, stage by stage.

use hand_nn::emg::{feature_names, process_batch, EmgConfig, EmgStream, Features};
use hand_nn::MinMaxScaler;
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Amplitude-modulated noise plus mains hum and an offset, like raw sEMG.
fn synthetic_emg(n: usize, channels: usize, fs: f64, seed: u64) -> DMatrix<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    DMatrix::from_fn(n, channels, |t, c| {
        let time = t as f64 / fs;
        let activation = 0.5 + 0.5 * (2.0 * std::f64::consts::PI * 0.5 * time + c as f64).sin();
        let noise: f64 = rng.random_range(-1.0..1.0);
        2.0 + activation * noise + 0.3 * (2.0 * std::f64::consts::PI * 50.0 * time).sin()
    })
}

fn compare(config: &EmgConfig, data: &DMatrix<f64>, scaler: Option<MinMaxScaler>) {
    let batch = process_batch(config, data, scaler.as_ref()).unwrap();
    let mut stream = EmgStream::new(config, data.ncols()).unwrap();
    if let Some(s) = scaler {
        stream = stream.with_scaler(s).unwrap();
    }
    let mut w = 0;
    let mut max_diff: f64 = 0.0;
    let mut sample = vec![0.0; data.ncols()];
    for t in 0..data.nrows() {
        for (c, v) in sample.iter_mut().enumerate() {
            *v = data[(t, c)];
        }
        let ready = stream.push(&sample).unwrap();
        for c in 0..data.ncols() {
            max_diff = max_diff.max((stream.filtered()[c] - batch.filtered[(t, c)]).abs());
            max_diff = max_diff.max((stream.envelope()[c] - batch.envelope[(t, c)]).abs());
        }
        if ready {
            assert_eq!(batch.window_ends[w], t);
            for (j, v) in stream.features().iter().enumerate() {
                max_diff = max_diff.max((v - batch.features[(w, j)]).abs());
            }
            w += 1;
        }
    }
    assert_eq!(w, batch.features.nrows());
    assert!(max_diff <= 1e-12, "stream vs batch differ by {max_diff:e}");
}

#[test]
fn stream_equals_batch_at_1khz_and_200hz() {
    let data = synthetic_emg(3000, 3, 1000.0, 1);
    compare(&EmgConfig::surface_1khz(), &data, None);
    let myo = synthetic_emg(2000, 8, 200.0, 2);
    compare(&EmgConfig::myo_200hz(), &myo, None);
    let mut no_filters = EmgConfig::myo_200hz();
    no_filters.band_hz = None;
    no_filters.notch_hz = None;
    compare(&no_filters, &myo, None);
}

#[test]
fn normalised_features_stream_equals_batch_and_lie_in_unit_range() {
    let config = EmgConfig::myo_200hz();
    let train = synthetic_emg(2000, 2, 200.0, 3);
    let raw = process_batch(&config, &train, None).unwrap();
    let scaler = MinMaxScaler::fit(&raw.features).unwrap();
    let scaled = process_batch(&config, &train, Some(&scaler)).unwrap();
    assert!(scaled
        .features
        .iter()
        .all(|v| (-1e-12..=1.0 + 1e-12).contains(v)));
    assert_eq!(scaled.features.column(0).max(), 1.0);
    assert_eq!(scaled.features.column(0).min(), 0.0);
    compare(&config, &train, Some(scaler));
    assert_eq!(feature_names(2).len(), Features::COUNT * 2);
    assert_eq!(feature_names(2)[5], "emg1_rms");
}

#[test]
fn chain_removes_offset_and_mains_and_tracks_activation() {
    let fs = 1000.0;
    let config = EmgConfig::surface_1khz();
    let n = 8000;
    // Pure 50 Hz hum plus offset: the notch and the band-pass remove both.
    let hum = DMatrix::from_fn(n, 1, |t, _| {
        5.0 + (2.0 * std::f64::consts::PI * 50.0 * t as f64 / fs).sin()
    });
    let out = process_batch(&config, &hum, None).unwrap();
    let tail = out.filtered.rows(n - 1000, 1000);
    assert!(tail.abs().max() < 1e-3, "{}", tail.abs().max());
    // Activation steps from 0.1 to 1: the envelope follows, ≈ 10× larger.
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let steps = DMatrix::from_fn(n, 1, |t, _| {
        let a = if t < n / 2 { 0.1 } else { 1.0 };
        a * rng.random_range(-1.0..1.0)
    });
    let out = process_batch(&config, &steps, None).unwrap();
    let low = out.envelope.rows(n / 2 - 1000, 1000).mean();
    let high = out.envelope.rows(n - 1000, 1000).mean();
    assert!((high / low - 10.0).abs() < 1.5, "{low} {high}");
}

#[test]
fn bad_settings_are_named() {
    let mut c = EmgConfig::myo_200hz();
    c.notch_hz = Some(120.0);
    assert!(EmgStream::new(&c, 8)
        .unwrap_err()
        .to_string()
        .contains("notch"));
    let mut c = EmgConfig::myo_200hz();
    c.envelope_cutoff_hz = 0.0;
    assert!(EmgStream::new(&c, 8)
        .unwrap_err()
        .to_string()
        .contains("envelope"));
    let mut c = EmgConfig::myo_200hz();
    c.window = 1;
    assert!(EmgStream::new(&c, 8)
        .unwrap_err()
        .to_string()
        .contains("window"));
    let mut s = EmgStream::new(&EmgConfig::myo_200hz(), 2).unwrap();
    let err = s.push(&[1.0]).unwrap_err();
    assert!(
        err.to_string().contains("EMG sample has 1 channels"),
        "{err}"
    );
    let err = s.push(&[1.0, f64::NAN]).unwrap_err();
    assert!(err.to_string().contains("EMG sample"), "{err}");
    let scaler = MinMaxScaler::fit(&DMatrix::zeros(3, 5)).unwrap();
    assert!(s.clone().with_scaler(scaler).is_err());
}
