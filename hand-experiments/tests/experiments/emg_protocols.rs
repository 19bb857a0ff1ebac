//! Paper 000's EMG → force protocols and the data sets of `hand_nn::emg`
//! they are built from: feature/target alignment, the drop rule,
//! protocol (a) on a synthetic recording with a known linear EMG → force
//! map against a scrambled-target control, channel-rotation alignment, the
//! lag search, the CSV export, and short runs on real recordings.

use std::path::PathBuf;

use hand_experiments::emg_protocols::{
    cross_session, cross_session_split, export_splits, fit_and_score, last_subject_split,
    per_session, per_session_split, pooled_per_session_split, ExportEntry, OursResult,
    ProtocolConfig, Remedies,
};
use hand_nn::emg::{
    activation_pattern, best_rotation, search_lag, windowed_dataset, FeatureConfig, Fold,
};
use hand_nn::emg::{load_recording, LoadOptions, Recording, EMG_CHANNELS};
use hand_nn::ValidationSplit;
use nalgebra::{DMatrix, DVector};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr_free::normal;

/// Box–Muller normal samples (rand 0.9 without rand_distr).
mod rand_distr_free {
    use rand::Rng;
    pub fn normal(rng: &mut impl Rng) -> f64 {
        let u: f64 = rng.random_range(f64::EPSILON..1.0);
        let v: f64 = rng.random_range(0.0..1.0);
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// Electrode gains of the force-producing activation f and of a distractor
/// activation h (another muscle group, unrelated to the grip force): not
/// circularly symmetric, so a rotation of the armband is identifiable and
/// matters.
const GAINS_F: [f64; EMG_CHANNELS] = [10.0, 6.0, 0.0, 8.0, 0.0, 0.0, 0.0, 1.0];
const GAINS_H: [f64; EMG_CHANNELS] = [0.0, 0.0, 0.0, 0.0, 9.0, 7.0, 5.0, 0.0];
/// Carrier frequency of each channel, Hz (inside the 10–90 Hz band, away
/// from the 50 Hz notch).
const CARRIER_HZ: [f64; EMG_CHANNELS] = [23.0, 29.0, 34.0, 41.0, 57.0, 63.0, 71.0, 77.0];

const TAU: f64 = 2.0 * std::f64::consts::PI;

/// Grip activation f(t) ∈ [0.05, 0.95] varying at 0.4 and 0.7 Hz.
fn activation(t: f64) -> f64 {
    0.5 + 0.25 * (TAU * 0.4 * t).sin() + 0.2 * (TAU * 0.7 * t + 1.0).sin()
}

/// Distractor activation h(t) ∈ [0.05, 0.95] at 0.23 and 0.53 Hz.
fn distractor(t: f64) -> f64 {
    0.5 + 0.3 * (TAU * 0.23 * t + 2.0).sin() + 0.15 * (TAU * 0.53 * t).sin()
}

/// A synthetic recording of `n` rows at 200 Hz: channel c is a carrier
/// (a sinusoid plus 20 % white noise) of amplitude a_c = 2 + g_c f(t) +
/// k_c h(t); the force is F = 1000 + 2000 f(t − lag) counts, an affine map
/// of the grip amplitudes. Every 4th force sample is "corrupted" (flagged
/// invalid and set to 10⁶ counts, so using it would wreck the targets).
fn synthetic(n: usize, lag: usize, seed: u64) -> Recording {
    let fs = 200.0;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let phases: Vec<f64> = (0..EMG_CHANNELS).map(|_| TAU * normal(&mut rng)).collect();
    let mut emg = DMatrix::zeros(n, EMG_CHANNELS);
    for t in 0..n {
        let time = t as f64 / fs;
        let (f, h) = (activation(time), distractor(time));
        for c in 0..EMG_CHANNELS {
            let carrier = (TAU * CARRIER_HZ[c] * time + phases[c]).sin() + 0.2 * normal(&mut rng);
            emg[(t, c)] = (2.0 + GAINS_F[c] * f + GAINS_H[c] * h) * carrier;
        }
    }
    let force_valid: Vec<bool> = (0..n).map(|t| t % 4 != 3).collect();
    let force = DVector::from_fn(n, |t, _| {
        if force_valid[t] {
            1000.0 + 2000.0 * activation((t as f64 - lag as f64) / fs)
        } else {
            1.0e6
        }
    });
    Recording {
        name: format!("syn{seed}"),
        sample_rate_hz: fs,
        emg,
        force,
        force_valid,
        dropped: Vec::new(),
        emg_updates: n,
    }
}

#[test]
fn features_have_the_expected_shape_and_measured_force_only() {
    let r = synthetic(6000, 0, 1);
    let config = FeatureConfig::default();
    let d = windowed_dataset(&r, &config).unwrap();
    let (w, hop) = (config.emg.window, config.emg.hop);
    assert_eq!(d.windows_total, (6000 - w) / hop + 1);
    assert_eq!(
        d.len(),
        d.windows_total,
        "75 % measured ≥ 50 %: none dropped"
    );
    assert_eq!(d.features.shape(), (d.len(), 4 * EMG_CHANNELS));
    assert!(d.features.iter().all(|v| v.is_finite()));
    // Force of window 7 by hand: the mean over its measured rows only.
    let s = d.window_starts[7];
    assert_eq!(s, 7 * hop);
    let measured: Vec<f64> = (s..s + w)
        .filter(|t| t % 4 != 3)
        .map(|t| r.force[t])
        .collect();
    let expected = measured.iter().sum::<f64>() / measured.len() as f64;
    assert!((d.force[7] - expected).abs() < 1e-9);
    assert!(d.force.max() < 3000.0, "an invalid 1e6 sample leaked in");
    // The MAV of channel 0 (grip gain 10) follows the force; channel 5
    // (distractor only) does not.
    let mav0: Vec<f64> = d.features.column(0).iter().copied().collect();
    let mav5: Vec<f64> = d.features.column(20).iter().copied().collect();
    let corr = |x: &[f64]| {
        let y = d.force.as_slice();
        let (mx, my) = (
            x.iter().sum::<f64>() / x.len() as f64,
            y.iter().sum::<f64>() / y.len() as f64,
        );
        let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
        let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
        let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
        sxy / (sxx * syy).sqrt()
    };
    assert!(corr(&mav0) > 0.9, "{}", corr(&mav0));
    assert!(corr(&mav5).abs() < 0.3, "{}", corr(&mav5));
}

#[test]
fn windows_with_too_few_measured_force_samples_are_dropped() {
    let mut r = synthetic(3000, 0, 2);
    for t in 0..3000 {
        r.force_valid[t] = !(1000..1200).contains(&t);
    }
    let d = windowed_dataset(&r, &FeatureConfig::default()).unwrap();
    // A window [s, s + 80) keeps ≥ 40 measured rows unless it overlaps
    // [1000, 1200) by more than 40 rows: s = 980, 1000, …, 1140.
    assert_eq!(d.dropped(), 9);
    assert!(d.window_starts.iter().all(|s| !(980..=1140).contains(s)));
    assert!(d.window_starts.contains(&960) && d.window_starts.contains(&1160));
    // A delay pushes the last force windows past the end: dropped too.
    let lagged = windowed_dataset(&r, &FeatureConfig::default().with_lag(50)).unwrap();
    assert!(lagged.window_starts.iter().all(|s| s + 50 + 80 <= 3000));
    // ρ = 1 with every 4th sample invalid keeps nothing: an error naming it.
    let all = synthetic(1000, 0, 3);
    let mut strict = FeatureConfig::default();
    strict.min_measured_fraction = 1.0;
    let err = windowed_dataset(&all, &strict).unwrap_err();
    assert!(err.to_string().contains("syn3"), "{err}");
}

/// The default protocol with at most `epochs` epochs. The synthetic data
/// are nearly noise free, so no early stopping (as [`hand_nn::train`]
/// advises for such data).
fn quick_config(epochs: usize) -> ProtocolConfig {
    let mut c = ProtocolConfig::default();
    c.trainer.options.stop.max_epochs = epochs;
    c.trainer.split = ValidationSplit::None;
    c
}

#[test]
fn per_session_fits_a_linear_map_and_not_a_scrambled_target() {
    let r = synthetic(6000, 0, 4);
    let config = quick_config(100);
    let good = per_session(std::slice::from_ref(&r), &config, None).unwrap();
    let m = good.results[0].metrics;
    assert!(m.accuracy_percent > 95.0, "{m:?}");
    assert!(m.r_squared > 0.9, "{m:?}");
    // Control: the force in blocks of 2 s permuted at random — the EMG no
    // longer explains it.
    let mut scrambled = r.clone();
    let blocks: Vec<usize> = (0..15).collect();
    let mut order = blocks.clone();
    order.shuffle(&mut ChaCha8Rng::seed_from_u64(9));
    for (dst, &src) in blocks.iter().zip(&order) {
        for k in 0..400 {
            scrambled.force[dst * 400 + k] = r.force[src * 400 + k];
            scrambled.force_valid[dst * 400 + k] = r.force_valid[src * 400 + k];
        }
    }
    let bad = per_session(&[scrambled], &config, None).unwrap();
    let c = bad.results[0].metrics;
    assert!(c.accuracy_percent < 90.0, "{c:?}");
    assert!(c.r_squared < 0.5, "{c:?}");
}

#[test]
fn channel_alignment_recovers_a_known_rotation() {
    let a = synthetic(4000, 0, 5);
    // The armband put on again turned by 3 electrodes: B's channel c is
    // A's channel (c + 5) mod 8, so rotating B by 3 restores A.
    let mut b = synthetic(4000, 0, 6);
    let src = b.emg.clone();
    for c in 0..EMG_CHANNELS {
        b.emg.set_column(c, &src.column((c + 5) % EMG_CHANNELS));
    }
    let cfg = FeatureConfig::default();
    let pa = activation_pattern(&windowed_dataset(&a, &cfg).unwrap().features).unwrap();
    let pb = activation_pattern(&windowed_dataset(&b, &cfg).unwrap().features).unwrap();
    assert_eq!(best_rotation(&pb, &pa), 3);
    assert_eq!(best_rotation(&pa, &pa), 0);
    // Through protocol (b): B is the unseen test recording.
    let folds = [Fold {
        name: "B".into(),
        test: vec![1],
    }];
    let remedies = Remedies {
        per_session_normalisation: true,
        channel_alignment: true,
        lag_candidates: None,
    };
    let config = quick_config(60);
    let split =
        cross_session_split(&[a.clone(), b.clone()], &folds[0], &remedies, &config).unwrap();
    assert_eq!(split.tests[0].2, 3);
    // Aligned, the model of A transfers to B; unaligned, it does not.
    let aligned = fit_and_score(&split, &config.trainer).unwrap()[0].metrics;
    let plain = Remedies {
        channel_alignment: false,
        ..remedies
    };
    let unaligned = cross_session(&[a, b], &folds, &plain, &config).unwrap();
    let u = unaligned.folds[0].results[0].metrics;
    assert!(aligned.r_squared > 0.8, "{aligned:?}");
    assert!(
        u.r_squared < aligned.r_squared - 0.3,
        "{u:?} vs {aligned:?}"
    );
}

#[test]
fn lag_search_recovers_a_planted_delay() {
    let r = synthetic(6000, 40, 7);
    let s = search_lag(&[&r], &[0, 20, 40, 60, 80], &FeatureConfig::default()).unwrap();
    assert_eq!(s.lag, 40, "{:?}", s.scores);
    let no_lag = synthetic(6000, 0, 8);
    let s0 = search_lag(&[&no_lag], &[0, 20, 40, 60, 80], &FeatureConfig::default()).unwrap();
    assert_eq!(s0.lag, 0, "{:?}", s0.scores);
    // Protocol (a) with the search uses it and fits well.
    let config = quick_config(60);
    let split = per_session_split(&r, &config, Some(&[0, 20, 40, 60, 80])).unwrap();
    assert_eq!(split.lag, 40);
}

#[test]
fn export_writes_the_exact_matrices() {
    let r = synthetic(3000, 0, 10);
    let config = quick_config(20);
    let split = per_session_split(&r, &config, None).unwrap();
    let results = fit_and_score(&split, &config.trainer).unwrap();
    let dir = std::env::temp_dir().join(format!("dexhand_export_{}", std::process::id()));
    let entry = ExportEntry {
        tag: "a_syn".into(),
        protocol: "a".into(),
        split: &split,
        ours: vec![OursResult::new("bfgs", &results)],
    };
    let manifest = export_splits(&dir, &[entry]).unwrap();
    assert_eq!(manifest[0].n_train, split.y_train.len());
    assert_eq!(manifest[0].ours[0].test_mae, results[0].metrics.mae);
    assert_eq!(manifest[0].ours[0].epochs, 20);
    let text = std::fs::read_to_string(dir.join("a_syn_train.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap().split(',').count(), 33);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), split.x_train.nrows());
    assert_eq!(rows[5][7], split.x_train[(5, 7)]);
    assert_eq!(rows[9][32], split.y_train[9]);
    assert!(dir.join("a_syn_test.csv").is_file() && dir.join("splits.json").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}

fn raw_dir() -> PathBuf {
    dexhand_tests::shared_path("data/emg_grip_force/raw").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn protocols_run_on_real_recordings_with_finite_metrics() {
    let recordings: Vec<Recording> = ["01", "02", "04"]
        .iter()
        .map(|n| load_recording(raw_dir().join(format!("{n}.csv")), &LoadOptions::default()))
        .collect::<Result<_, _>>()
        .unwrap();
    let config = quick_config(30);
    let a = per_session(&recordings[..2], &config, None).unwrap();
    assert_eq!(a.results.len(), 2);
    let folds = [Fold {
        name: "04 unseen".into(),
        test: vec![2],
    }];
    let remedies = Remedies {
        per_session_normalisation: true,
        channel_alignment: true,
        lag_candidates: Some(vec![0, 20]),
    };
    let b = cross_session(&recordings, &folds, &remedies, &config).unwrap();
    for r in a.results.iter().chain(b.results()) {
        let m = r.metrics;
        assert!(
            [m.accuracy_percent, m.mae, m.rmse, m.r_squared, r.train_mae]
                .iter()
                .all(|v| v.is_finite()),
            "{r:?}"
        );
        assert!(m.mae >= 0.0 && m.rmse >= m.mae && m.n_test > 100, "{r:?}");
    }
    assert_eq!(b.results().next().unwrap().name, "04");
}

#[test]
fn pooled_split_stacks_each_recordings_split_in_order() {
    let recordings = [synthetic(3000, 0, 7), synthetic(4000, 0, 8)];
    let config = quick_config(10);
    let pooled = pooled_per_session_split(&recordings, &config).unwrap();
    let parts: Vec<_> = recordings
        .iter()
        .map(|r| per_session_split(r, &config, None).unwrap())
        .collect();
    let (mut train_row, mut test_row) = (0, 0);
    for (part, (name, rows, _, _)) in parts.iter().zip(&pooled.tests) {
        assert_eq!(name, &part.name);
        assert_eq!(rows.clone(), test_row..test_row + part.y_test.len());
        for k in 0..part.x_train.nrows() {
            assert_eq!(pooled.x_train.row(train_row + k), part.x_train.row(k));
            assert_eq!(pooled.y_train[train_row + k], part.y_train[k]);
        }
        for k in 0..part.x_test.nrows() {
            assert_eq!(pooled.x_test.row(test_row + k), part.x_test.row(k));
        }
        train_row += part.x_train.nrows();
        test_row += part.y_test.len();
    }
    assert_eq!(
        (pooled.x_train.nrows(), pooled.y_test.len()),
        (train_row, test_row)
    );
    // Protocol (b) of one recording per subject: trained on the first,
    // tested on the last.
    let held_out = last_subject_split(&recordings, &config, 1).unwrap();
    assert_eq!(held_out.tests.len(), 1);
    assert_eq!(held_out.tests[0].0, recordings[1].name);
}
