//! The synthetic EMG/force generator: physiology (force–excitation,
//! EMG–force, electromechanical delay), the grasp profiles, seeds,
//! decimation and parameter errors.

use hand_nn::emg::process_batch;
use hand_nn::emg::synthetic::{
    decimate, generate, generate_open_loop, Grasp, MotorUnitPool, SyntheticConfig,
    SyntheticRecording,
};

fn noiseless(duration_s: f64) -> SyntheticConfig {
    {
        let mut config = SyntheticConfig::default();
        config.duration_s = duration_s;
        config.snr_db = None;
        config.force_noise_n = 0.0;
        config
    }
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let (ma, mb) = (mean(a), mean(b));
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

/// Open-loop staircase: `levels` held for `step_s` each; returns per step the
/// mean force and the EMG RMS (over all channels) of its second half.
fn staircase(levels: &[f64], step_s: f64, seed: u64) -> (Vec<f64>, Vec<f64>, SyntheticConfig) {
    let config = noiseless(levels.len() as f64 * step_s);
    let per = (step_s * config.simulation_rate_hz) as usize;
    let e: Vec<f64> = levels
        .iter()
        .flat_map(|&l| std::iter::repeat_n(l, per))
        .collect();
    let rec = generate_open_loop(&config, Grasp::PowerGrasp, &e, seed).unwrap();
    let (mut force, mut rms) = (Vec::new(), Vec::new());
    for k in 0..levels.len() {
        let (a, b) = (k * per + per / 2, (k + 1) * per);
        force.push(rec.force.rows(a, b - a).mean());
        let block = rec.emg.rows(a, b - a);
        rms.push((block.iter().map(|v| v * v).sum::<f64>() / block.len() as f64).sqrt());
    }
    (force, rms, config)
}

#[test]
fn isometric_force_grows_monotonically_with_excitation_as_the_closed_form() {
    let levels: Vec<f64> = (1..=10).map(|k| 0.1 * k as f64).collect();
    let (force, _, config) = staircase(&levels, 3.0, 3);
    assert!(
        force.windows(2).all(|w| w[1] > w[0]),
        "force not increasing: {force:?}"
    );
    // against the steady-state closed form F_MVC·F̄(e·E_max)/F̄(E_max): the
    // simulated trains have ISI jitter and per-spike gains, so agreement is
    // approximate (the measured gap is ≤ 5 %)
    let pool = MotorUnitPool::new(&config.pool).unwrap();
    let f_max = pool.mean_force(pool.max_excitation());
    for (&e, &f) in levels.iter().zip(&force) {
        let closed = config.mvc_force_n * pool.mean_force(e * pool.max_excitation()) / f_max;
        assert!(
            (f / closed - 1.0).abs() < 0.08,
            "e = {e}: {f} N vs {closed} N"
        );
    }
    // MVC: full excitation gives about F_MVC = 40 N
    assert!(
        (force[9] / config.mvc_force_n - 1.0).abs() < 0.08,
        "{}",
        force[9]
    );
}

#[test]
fn emg_rms_is_nearly_proportional_to_force_at_low_to_moderate_levels() {
    let levels: Vec<f64> = (1..=10).map(|k| 0.05 * k as f64).collect();
    let (force, rms, _) = staircase(&levels, 2.0, 5);
    let r = pearson(&force, &rms);
    assert!(r > 0.9, "correlation {r}");
    // near-linear, not merely monotone: the line through the origin fitted
    // by least squares explains the steps within 25 % each
    let slope = force.iter().zip(&rms).map(|(f, e)| f * e).sum::<f64>()
        / force.iter().map(|f| f * f).sum::<f64>();
    for (f, e) in force.iter().zip(&rms).skip(1) {
        assert!((e / (slope * f) - 1.0).abs() < 0.25, "{e} vs {}", slope * f);
    }
    // amplitude in the range of surface forearm EMG (µV to mV)
    let (_, rms_mvc, _) = staircase(&[1.0], 2.0, 5);
    assert!(
        (1e-4..1e-3).contains(&rms_mvc[0]),
        "{} V RMS at MVC",
        rms_mvc[0]
    );
}

/// The lag (s, 0 … 0.4 s) maximising the correlation of the summed EMG
/// envelope (the pipeline's) with the later force, over their overlap.
fn emg_to_force_lag(rec: &SyntheticRecording) -> f64 {
    let batch = process_batch(&rec.emg_config(), &rec.emg, None).unwrap();
    let n = rec.n_samples();
    let env: Vec<f64> = (0..n).map(|t| batch.envelope.row(t).sum()).collect();
    let force: Vec<f64> = rec.force.iter().copied().collect();
    let max_lag = (0.4 * rec.sample_rate_hz) as usize;
    let (best, _) = (0..max_lag)
        .map(|lag| (lag, pearson(&env[..n - lag], &force[lag..])))
        .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
    best as f64 / rec.sample_rate_hz
}

#[test]
fn electromechanical_delay_is_the_lag_of_the_emg_force_cross_correlation() {
    // Open loop with the same excitation and seed: the spikes, hence the
    // EMG, are identical, and the lag must move by exactly the delay.
    // 19 s = three whole cycles, so no hold is cut at the end.
    let base = noiseless(19.0);
    let n = (base.duration_s * base.simulation_rate_hz) as usize;
    let e: Vec<f64> = (0..n)
        .map(|k| base.profile.target(k as f64 / 1000.0, 0.35))
        .collect();
    let lag_at = |d: f64| {
        let mut config = base.clone();
        config.electromechanical_delay_s = d;
        emg_to_force_lag(&generate_open_loop(&config, Grasp::ThreeFingerPinch, &e, 4).unwrap())
    };
    let lag0 = lag_at(0.0);
    // without a delay the force still trails the EMG envelope by the twitch
    // dynamics (contraction times 30–90 ms) less the envelope filter's lag
    assert!((0.03..0.2).contains(&lag0), "{lag0}");
    for d in [0.03, 0.06, 0.09] {
        let shift = lag_at(d) - lag0;
        assert!((shift - d).abs() <= 0.010, "EMD {d}: lag moved {shift}");
    }
    // Closed loop (the controller sees the delayed force, so the EMG also
    // changes and the shift is not exact: 33–38 ms measured for 40 ms over
    // seeds 1–12), with noise, at the default 40 ms, mean of three seeds;
    // six whole cycles.
    let mut closed = SyntheticConfig::default();
    closed.duration_s = 37.0;
    let mut no_delay = closed.clone();
    no_delay.electromechanical_delay_s = 0.0;
    let shifts: Vec<f64> = (1..=3)
        .map(|seed| {
            emg_to_force_lag(&generate(&closed, Grasp::PowerGrasp, seed).unwrap())
                - emg_to_force_lag(&generate(&no_delay, Grasp::PowerGrasp, seed).unwrap())
        })
        .collect();
    let shift = mean(&shifts);
    assert!(
        (shift - 0.04).abs() <= 0.010,
        "closed-loop shifts {shifts:?}"
    );
}

#[test]
fn grasp_profiles_reach_their_documented_plateaus() {
    let mut config = SyntheticConfig::default();
    config.duration_s = 20.0;
    for grasp in Grasp::ALL {
        let rec = generate(&config, grasp, 11).unwrap();
        let plateau = grasp.plateau_fraction_mvc() * config.mvc_force_n;
        let holds = config.profile.holds(config.duration_s, plateau);
        assert_eq!(holds.len(), 3);
        let fs = rec.sample_rate_hz;
        for h in holds {
            // the last 2 s of each 3 s hold
            let (a, b) = (((h.start_s + 1.0) * fs) as usize, (h.end_s * fs) as usize);
            let f = rec.force.rows(a, b - a).mean();
            assert!(
                (f - h.force_n).abs() < 0.03 * h.force_n + 0.05,
                "{grasp}: {f} N on a {} N hold",
                h.force_n
            );
            assert_eq!(rec.target_force[a + 10], h.force_n);
        }
        // rest before the first ramp: no force, noise-only EMG
        assert!(rec.force.rows(0, 900).abs().max() < 0.1);
        // the plateau levels documented in the study's 0–10 N range
        assert!((2.0..=10.0).contains(&plateau));
    }
    let levels: Vec<f64> = Grasp::ALL
        .iter()
        .map(|g| g.plateau_fraction_mvc() * 40.0)
        .collect();
    assert_eq!(levels, vec![8.0, 4.0, 5.0, 6.0]);
}

#[test]
fn grasps_weight_the_channels_differently() {
    let mut config = noiseless(8.0);
    config.duration_s = 8.0;
    // the same FPL excitation, so only the synergy differs
    let n = 8000;
    let e = vec![0.3; n];
    let pattern = |g: Grasp| -> Vec<f64> {
        let rec = generate_open_loop(&config, g, &e, 2).unwrap();
        let rms: Vec<f64> = (0..8)
            .map(|c| rec.emg.column(c).rows(1000, n - 1000).norm())
            .collect();
        let norm = rms.iter().map(|v| v * v).sum::<f64>().sqrt();
        rms.iter().map(|v| v / norm).collect()
    };
    let patterns: Vec<Vec<f64>> = Grasp::ALL.iter().map(|&g| pattern(g)).collect();
    for i in 0..4 {
        for j in i + 1..4 {
            let cos: f64 = patterns[i]
                .iter()
                .zip(&patterns[j])
                .map(|(a, b)| a * b)
                .sum();
            assert!(
                cos < 0.99,
                "{:?} vs {:?}: cos {cos}",
                Grasp::ALL[i],
                Grasp::ALL[j]
            );
        }
    }
    // channel 0 lies over FDS, channel 4 over EDC: the power grasp (FDS 0.9)
    // loads channel 0 more than the lateral pinch (FDS 0.15) does
    assert!(patterns[0][0] > patterns[3][0]);
    // and the same FPL drive gives the same force whatever the grasp
    let f = |g: Grasp| {
        generate_open_loop(&config, g, &e, 2)
            .unwrap()
            .force
            .rows(2000, 6000)
            .mean()
    };
    assert_eq!(f(Grasp::PowerGrasp), f(Grasp::LateralPinch));
}

#[test]
fn same_seed_same_bits_different_seed_different_output() {
    let mut config = SyntheticConfig::default();
    config.duration_s = 6.0;
    let a = generate(&config, Grasp::TwoFingerPinch, 42).unwrap();
    let b = generate(&config, Grasp::TwoFingerPinch, 42).unwrap();
    assert_eq!(a, b);
    let c = generate(&config, Grasp::TwoFingerPinch, 43).unwrap();
    assert_ne!(a.emg, c.emg);
    assert_ne!(a.force, c.force);
    // different realisations of the same task: close plateaus, other spikes
    let d = (&a.emg - &c.emg).norm() / a.emg.norm();
    assert!(d > 0.5, "{d}");
}

#[test]
fn noise_is_added_at_the_requested_snr_without_changing_the_spikes() {
    let clean_config = noiseless(10.0);
    let clean = generate(&clean_config, Grasp::PowerGrasp, 8).unwrap();
    for snr in [10.0, 20.0] {
        let noisy = generate(
            &{
                let mut config = clean_config.clone();
                config.snr_db = Some(snr);
                config
            },
            Grasp::PowerGrasp,
            8,
        )
        .unwrap();
        for c in 0..8 {
            let s = clean.emg.column(c).norm();
            let n = (noisy.emg.column(c) - clean.emg.column(c)).norm();
            let measured = 20.0 * (s / n).log10();
            assert!((measured - snr).abs() < 0.1, "channel {c}: {measured} dB");
            let expected_std = s / (clean.n_samples() as f64).sqrt() / 10f64.powf(snr / 20.0);
            assert!((noisy.emg_noise_std_v[c] / expected_std - 1.0).abs() < 1e-12);
        }
        assert_eq!(noisy.force, clean.force);
    }
}

/// Median frequency of the periodogram of `x` (direct DFT).
fn median_frequency(x: &[f64], fs: f64) -> f64 {
    let n = x.len();
    let power: Vec<f64> = (0..n / 2)
        .map(|k| {
            let (mut re, mut im) = (0.0, 0.0);
            for (j, v) in x.iter().enumerate() {
                let ph = 2.0 * std::f64::consts::PI * ((k * j) % n) as f64 / n as f64;
                re += v * ph.cos();
                im -= v * ph.sin();
            }
            re * re + im * im
        })
        .collect();
    let total: f64 = power.iter().sum();
    let mut acc = 0.0;
    for (k, p) in power.iter().enumerate() {
        acc += p;
        if acc >= 0.5 * total {
            return k as f64 * fs / n as f64;
        }
    }
    fs / 2.0
}

#[test]
fn the_200hz_output_is_the_anti_aliased_1khz_simulation() {
    let fast = noiseless(10.0);
    let mut slow = fast.clone();
    slow.output_rate_hz = 200.0;
    let a = generate(&fast, Grasp::LateralPinch, 9).unwrap();
    let b = generate(&slow, Grasp::LateralPinch, 9).unwrap();
    assert_eq!(b.sample_rate_hz, 200.0);
    assert_eq!(b.emg.shape(), (2000, 8));
    let force = decimate(a.force.as_slice(), 1000.0, 5).unwrap();
    assert_eq!(b.force.as_slice(), &force[..]);
    for c in 0..8 {
        let col = decimate(a.emg.column(c).as_slice(), 1000.0, 5).unwrap();
        assert_eq!(b.emg.column(c).as_slice(), &col[..]);
    }
    // the 1 kHz EMG has the median frequency of surface EMG (50–150 Hz), so
    // the 200 Hz output, band-limited to 80 Hz, keeps roughly half its power
    let median = median_frequency(&a.emg.column(0).as_slice()[2000..6096], 1000.0);
    assert!(
        (50.0..150.0).contains(&median),
        "median frequency {median} Hz"
    );
    let p_fast = a.emg.norm_squared() / a.n_samples() as f64;
    let p_slow = b.emg.norm_squared() / b.n_samples() as f64;
    assert!(
        (0.2..0.8).contains(&(p_slow / p_fast)),
        "{p_slow} vs {p_fast}"
    );
    // and the pipeline's Myo settings run on it
    let batch = process_batch(&b.emg_config(), &b.emg, None).unwrap();
    assert_eq!(batch.features.ncols(), 32);
    assert_eq!(batch.features.nrows(), (2000 - 40) / 10 + 1);
}

#[test]
fn bad_parameters_are_named() {
    let d = SyntheticConfig::default();
    let cases: Vec<(SyntheticConfig, &str)> = vec![
        (
            {
                let mut config = d.clone();
                config.n_channels = 0;
                config
            },
            "channel count",
        ),
        (
            {
                let mut config = d.clone();
                config.simulation_rate_hz = 100.0;
                config
            },
            "simulation rate",
        ),
        (
            {
                let mut config = d.clone();
                config.output_rate_hz = 300.0;
                config
            },
            "output rate",
        ),
        (
            {
                let mut config = d.clone();
                config.output_rate_hz = 2000.0;
                config
            },
            "output rate",
        ),
        (
            {
                let mut config = d.clone();
                config.duration_s = 0.0;
                config
            },
            "duration",
        ),
        (
            {
                let mut config = d.clone();
                config.mvc_force_n = -1.0;
                config
            },
            "MVC force",
        ),
        (
            {
                let mut config = d.clone();
                config.electromechanical_delay_s = -0.01;
                config
            },
            "electromechanical delay",
        ),
        (
            {
                let mut config = d.clone();
                config.feedback_gain_per_s = f64::NAN;
                config
            },
            "feedback gain",
        ),
        (
            {
                let mut config = d.clone();
                config.snr_db = Some(f64::INFINITY);
                config
            },
            "SNR",
        ),
        (
            {
                let mut config = d.clone();
                config.force_noise_n = -0.1;
                config
            },
            "force noise",
        ),
    ];
    for (config, name) in cases {
        let err = generate(&config, Grasp::PowerGrasp, 0)
            .unwrap_err()
            .to_string();
        assert!(err.contains(name), "{err} should name {name}");
    }
    let mut config = d.clone();
    config.pool.isi_cv = -0.1;
    let err = generate(&config, Grasp::PowerGrasp, 0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("isi_cv"), "{err}");
    let mut config = d.clone();
    config.muap.forearm_radius_m = 0.015;
    let err = generate(&config, Grasp::PowerGrasp, 0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("forearm radius"), "{err}");
    let mut config = d.clone();
    config.muap.attenuation_length_m = 0.0;
    let err = generate(&config, Grasp::PowerGrasp, 0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("attenuation length"), "{err}");
    let mut config = d.clone();
    config.profile.levels.clear();
    let err = generate(&config, Grasp::PowerGrasp, 0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("profile levels"), "{err}");
    // open-loop excitation: length and range
    let mut short = d.clone();
    short.duration_s = 1.0;
    let err = generate_open_loop(&short, Grasp::PowerGrasp, &[0.1; 10], 0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("open-loop excitation"), "{err}");
    let mut e = vec![0.2; 1000];
    e[17] = 1.5;
    let err = generate_open_loop(&short, Grasp::PowerGrasp, &e, 0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("sample 17"), "{err}");
}

/// A generated session converts into a [`hand_nn::emg::Recording`] with every
/// force sample measured, and the windowed data set of the recording has the
/// force targets of the session: each window's target is the mean of its
/// force rows.
#[test]
fn a_synthetic_session_is_a_recording_with_measured_force() {
    let mut config = SyntheticConfig::default();
    config.duration_s = 2.0;
    let session = hand_nn::generate_synthetic_emg(&config, Grasp::PowerGrasp, 3).unwrap();
    let recording = hand_nn::emg::Recording::from(session.clone());
    assert_eq!(recording.n_samples(), session.n_samples());
    assert_eq!(recording.emg, session.emg);
    assert!(recording.has_force() && recording.force_valid.iter().all(|&v| v));
    assert!(recording.dropped.is_empty());
    assert_eq!(recording.emg_updates, session.n_samples() - 1);
    let mut features = hand_nn::emg::FeatureConfig::default();
    features.emg = session.emg_config();
    features.lag = 0;
    let data = hand_nn::emg::windowed_dataset(&recording, &features).unwrap();
    assert!(data.len() > 10);
    for (j, &start) in data.window_starts.iter().enumerate() {
        let w = features.emg.window;
        let mean = session.force.rows(start, w).sum() / w as f64;
        assert!(
            (data.force[j] - mean).abs() < 1e-9 * (1.0 + mean.abs()),
            "window {j}"
        );
    }
}
