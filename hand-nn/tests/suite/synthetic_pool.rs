//! The motor-unit pool follows the closed forms of Fuglevand, Winter &
//! Patla (1993).

use hand_nn::emg::synthetic::{force_frequency_gain, MotorUnitPool, PoolParams};

#[test]
fn recruitment_thresholds_are_exponential_from_rr_to_the_n_to_rr() {
    let p = PoolParams::default();
    let pool = MotorUnitPool::new(&p).unwrap();
    let rte = pool.thresholds();
    assert_eq!(rte.len(), 120);
    // RTE_1 = RR^{1/n}, RTE_n = RR
    assert!((rte[0] - 30f64.powf(1.0 / 120.0)).abs() < 1e-12);
    assert!((rte[119] - 30.0).abs() < 1e-12);
    // constant ratio between neighbours
    let ratio = rte[1] / rte[0];
    for w in rte.windows(2) {
        assert!((w[1] / w[0] - ratio).abs() < 1e-12);
    }
    // many small units, few large: the middle unit sits at RR^{1/2}
    assert!((rte[59] - 30f64.sqrt()).abs() < 1e-12);
    // E_max = RTE_n + (PFR_n − MFR)/g_e = 30 + (25 − 8)/1 = 47; the last
    // unit is recruited at 30/47 = 63.8 % of E_max
    assert!((pool.max_excitation() - 47.0).abs() < 1e-12);
    let last = rte[119] / pool.max_excitation();
    assert!((0.5..0.7).contains(&last), "{last}");
}

#[test]
fn twitch_forces_and_contraction_times_follow_their_closed_forms() {
    let p = PoolParams::default();
    let pool = MotorUnitPool::new(&p).unwrap();
    let (pf, ct) = (pool.peak_forces(), pool.contraction_times());
    assert!((pf[0] - 100f64.powf(1.0 / 120.0)).abs() < 1e-12);
    assert!((pf[119] - 100.0).abs() < 1e-10);
    assert!((pf[119] / pf[0] - 100f64.powf(119.0 / 120.0)).abs() < 1e-9);
    // T_n = T_L/RT = 30 ms; T_i·P_i^c constant with c = ln 3/ln 100
    assert!((ct[119] - 0.030).abs() < 1e-12);
    let c = 3f64.ln() / 100f64.ln();
    for i in 0..120 {
        assert!((ct[i] * pf[i].powf(c) - 0.090).abs() < 1e-12);
    }
    assert!((ct[0] / ct[119] - 3f64.powf(119.0 / 120.0)).abs() < 1e-12);
    assert!(
        ct.windows(2).all(|w| w[1] < w[0]),
        "stronger units are faster"
    );
    // twitch area ∫ P (t/T) e^{1 − t/T} dt = e·P·T, by the trapezoid rule
    for i in [0, 119] {
        let dt = 1e-5;
        let area: f64 = (1..200_000)
            .map(|k| pool.twitch(i, k as f64 * dt) * dt)
            .sum();
        let expected = std::f64::consts::E * pf[i] * ct[i];
        assert!((area / expected - 1.0).abs() < 1e-6, "{area} vs {expected}");
    }
}

#[test]
fn rate_coding_is_linear_from_mfr_and_capped_at_the_peak_rate() {
    let pool = MotorUnitPool::new(&PoolParams::default()).unwrap();
    let rte = pool.thresholds();
    let pfr = pool.peak_rates();
    // PFR_i = 35 − 10·RTE_i/RTE_n: 25 Hz for the last unit
    assert!((pfr[119] - 25.0).abs() < 1e-12);
    assert!((pfr[0] - (35.0 - 10.0 * rte[0] / 30.0)).abs() < 1e-12);
    for i in [0, 40, 119] {
        assert_eq!(pool.firing_rate(i, rte[i] * (1.0 - 1e-9)), 0.0);
        assert!((pool.firing_rate(i, rte[i]) - 8.0).abs() < 1e-12);
        // slope g_e = 1 Hz per excitation unit
        assert!((pool.firing_rate(i, rte[i] + 3.0) - 11.0).abs() < 1e-12);
        assert!((pool.firing_rate(i, 1e3) - pfr[i]).abs() < 1e-12);
        // at E_max every unit fires at its peak rate
        assert!((pool.firing_rate(i, pool.max_excitation()) - pfr[i]).abs() < 1e-12);
    }
}

#[test]
fn force_frequency_gain_is_one_at_low_rates_and_saturates() {
    let s = |x: f64| 1.0 - (-2.0 * x * x * x).exp();
    for x in [0.0, 0.1, 0.25, 0.4] {
        assert_eq!(force_frequency_gain(x), 1.0);
    }
    // closed form above the knee
    for x in [0.5, 1.0, 2.0, 5.0] {
        let expected = (s(x) / x) / (s(0.4) / 0.4);
        assert!((force_frequency_gain(x) - expected).abs() < 1e-14);
    }
    // the mean force ∝ x·g(x) = 0.4·S(x)/S(0.4) is continuous at the knee,
    // rises monotonically and saturates at 0.4/S(0.4) ≈ 3.33
    assert!((0.4000001 * force_frequency_gain(0.4000001) - 0.4).abs() < 1e-6);
    let xs: Vec<f64> = (0..400).map(|k| 0.4 + 0.01 * k as f64).collect();
    let forces: Vec<f64> = xs.iter().map(|&x| x * force_frequency_gain(x)).collect();
    assert!(forces.windows(2).all(|w| w[1] >= w[0] - 1e-14));
    assert!(
        forces[60] > 7.0 * forces[0],
        "sigmoidal rise: {} → {}",
        forces[0],
        forces[60]
    );
    let plateau = 0.4 / s(0.4);
    assert!(
        (forces[399] - plateau).abs() < 1e-12 * plateau,
        "saturated by x = 4.4"
    );
    assert!((3.0 * force_frequency_gain(3.0) - plateau).abs() < 1e-9);
    assert!(force_frequency_gain(1.0) < 0.87 * plateau);
    // so the per-twitch gain exceeds 1 (fused twitches add extra force)
    // up to x = 0.4/S(0.4) and falls below 1 beyond, as the force saturates
    assert!(force_frequency_gain(1.0) > 2.8 && force_frequency_gain(3.0) > 1.0);
    assert!(force_frequency_gain(3.5) < 1.0 && force_frequency_gain(10.0) < 0.34);
}

#[test]
fn mean_force_grows_monotonically_with_excitation() {
    let pool = MotorUnitPool::new(&PoolParams::default()).unwrap();
    let e_max = pool.max_excitation();
    let f: Vec<f64> = (0..=200)
        .map(|k| pool.mean_force(e_max * k as f64 / 200.0))
        .collect();
    assert_eq!(f[0], 0.0);
    assert!(f.windows(2).all(|w| w[1] >= w[0]));
    // beyond E_max nothing changes (every unit at its peak rate)
    assert_eq!(pool.mean_force(2.0 * e_max), f[200]);
    // the first unit alone at its threshold: 8 Hz × g(8 Hz·T_1) × e·P_1·T_1
    let (p1, t1) = (pool.peak_forces()[0], pool.contraction_times()[0]);
    let expected = 8.0 * force_frequency_gain(8.0 * t1) * std::f64::consts::E * p1 * t1;
    assert!((pool.mean_force(pool.thresholds()[0]) - expected).abs() < 1e-12);
}

#[test]
fn bad_pool_parameters_are_named() {
    let cases: Vec<(PoolParams, &str)> = vec![
        (
            PoolParams {
                n_units: 1,
                ..Default::default()
            },
            "n_units",
        ),
        (
            PoolParams {
                recruitment_range: 1.0,
                ..Default::default()
            },
            "recruitment range RR",
        ),
        (
            PoolParams {
                twitch_force_range: f64::NAN,
                ..Default::default()
            },
            "twitch force range RP",
        ),
        (
            PoolParams {
                longest_contraction_time_s: 0.0,
                ..Default::default()
            },
            "T_L",
        ),
        (
            PoolParams {
                contraction_time_range: 0.5,
                ..Default::default()
            },
            "RT",
        ),
        (
            PoolParams {
                min_firing_rate_hz: -1.0,
                ..Default::default()
            },
            "MFR",
        ),
        (
            PoolParams {
                excitation_gain: 0.0,
                ..Default::default()
            },
            "g_e",
        ),
        (
            PoolParams {
                peak_rate_difference_hz: 30.0,
                ..Default::default()
            },
            "PFRD",
        ),
        (
            PoolParams {
                isi_cv: 0.5,
                ..Default::default()
            },
            "isi_cv",
        ),
    ];
    for (p, name) in cases {
        let err = MotorUnitPool::new(&p).unwrap_err().to_string();
        assert!(err.contains(name), "{err} should name {name}");
    }
}
