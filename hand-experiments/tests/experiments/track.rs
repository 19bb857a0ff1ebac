//! Paper 002's speed profile ([`SpeedProfile`]): its speed is the
//! minimum-jerk blend v₀ + (v₁ − v₀)(10u³ − 15u⁴ + 6u⁵), its acceleration
//! the blend's derivative and its position the integral of its speed
//! (central differences and the trapezoid rule).

use hand_experiments::track::SpeedProfile;

#[test]
fn speed_profile_blends_speeds_and_integrates_them() {
    // 0 → 100 pulses/ms over 20 ms, cruise, 100 → 40 over 10 ms at 0.1 s,
    // a step to 70 at 0.15 s.
    let profile = SpeedProfile::new(vec![
        (0.0, 0.02, 0.0, 100.0),
        (0.1, 0.01, 100.0, 40.0),
        (0.15, 0.0, 40.0, 70.0),
    ])
    .unwrap();
    let smooth = |u: f64| 10.0 * u.powi(3) - 15.0 * u.powi(4) + 6.0 * u.powi(5);
    for k in 0..=20 {
        let t = 0.001 * k as f64;
        let (_, v, _) = profile.sample(t).unwrap();
        let expected = 1e3 * 100.0 * smooth(t / 0.02);
        assert!(
            (v - expected).abs() < 1e-9 * 1e5,
            "t {t}: {v} vs {expected}"
        );
    }
    let (_, v, a) = profile.sample(0.105).unwrap();
    assert!((v - 1e3 * (100.0 - 60.0 * smooth(0.5))).abs() < 1e-6, "{v}");
    assert!(a < 0.0);
    let (_, v, a) = profile.sample(0.16).unwrap();
    assert_eq!((v, a), (70e3, 0.0));
    // Speed and acceleration are the derivatives of position and speed
    // (to 10⁻⁵ of their peaks, 10⁵ pulses/s and about 10⁷ pulses/s²: the
    // differences' truncation error).
    let h = 1e-6;
    let mut position = 0.0;
    let dt = 1e-5;
    for k in 1..18_000 {
        let t = k as f64 * dt;
        let (p_minus, v_minus, _) = profile.sample(t - h).unwrap();
        let (p_plus, v_plus, _) = profile.sample(t + h).unwrap();
        let (_, v, a) = profile.sample(t).unwrap();
        let near_step = (t - 0.15).abs() < 2.0 * h;
        if !near_step {
            let dp = (p_plus - p_minus) / (2.0 * h);
            assert!((dp - v).abs() < 1.0, "t {t}: dp {dp} vs v {v}");
            let dv = (v_plus - v_minus) / (2.0 * h);
            assert!((dv - a).abs() < 100.0, "t {t}: dv {dv} vs a {a}");
        }
        let (_, v_before, _) = profile.sample(t - dt).unwrap();
        position += 0.5 * (v_before + v) * dt;
        let (p, _, _) = profile.sample(t).unwrap();
        // The trapezoid misses at most Δv·dt/2 = 0.15 pulses at the step.
        assert!((p - position).abs() < 0.2, "t {t}: {p} vs ∫v {position}");
    }
}
