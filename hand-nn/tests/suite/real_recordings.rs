//! The loader on the real Myo / ATI recordings in `shared/data` (next to the
//! repository, both at /work and in CI).

use std::path::PathBuf;

use hand_nn::emg::{
    load_recording, load_recordings, process_batch, DropReason, EmgConfig, LoadOptions,
    EMG_CHANNELS,
};

/// The recordings in `shared/` beside the checkout.
fn raw_dir() -> PathBuf {
    let dir =
        dexhand_tests::shared_path("data/emg_grip_force/raw").unwrap_or_else(|e| panic!("{e}"));
    assert!(
        dir.is_dir(),
        "{} is missing: the shared data must sit next to the repository",
        dir.display()
    );
    dir
}

#[test]
fn recording_01_matches_the_hand_inspection() {
    let r = load_recording(raw_dir().join("01.csv"), &LoadOptions::default()).unwrap();
    assert_eq!(r.name, "01");
    // 12 155 lines = header + 12 154 rows.
    assert_eq!(r.n_samples(), 12_154);
    assert_eq!(r.emg.ncols(), EMG_CHANNELS);
    assert_eq!(r.sample_rate_hz, 200.0);
    // First rows, read by hand: `4` (a tail), `0151` then `6` (a reply
    // split in two), `018620` (glued), `16530` and `155901439` (tails).
    let early: Vec<(usize, &str, DropReason)> = r
        .dropped
        .iter()
        .take_while(|d| d.row < 22)
        .map(|d| (d.row, d.raw.as_str(), d.reason))
        .collect();
    assert_eq!(
        early,
        vec![
            (0, "4", DropReason::Fragment),
            (14, "0151", DropReason::Truncated),
            (15, "6", DropReason::Fragment),
            (18, "018620", DropReason::Glued),
            (19, "16530", DropReason::Fragment),
            (20, "155901439", DropReason::Fragment),
        ]
    );
    assert_eq!(r.force[1], 1022.0);
    assert_eq!(r.force[6], 950.0);
    assert_eq!(r.force[21], 1183.0);
    // Whole-file counts (same rules re-implemented independently in Python
    // during the inspection: 2011 fragments, 347 truncated, 259 glued).
    assert_eq!(r.dropped_for(DropReason::Fragment), 2011);
    assert_eq!(r.dropped_for(DropReason::Truncated), 347);
    assert_eq!(r.dropped_for(DropReason::Glued), 259);
    assert_eq!(r.dropped_for(DropReason::OutOfRange), 0);
    assert_eq!(r.dropped_for(DropReason::Missing), 0);
    assert_eq!(r.n_dropped(), 2617);
    // EMG: int8 counts, held over several rows.
    assert!(r.emg.iter().all(|v| (-128.0..=127.0).contains(v)));
    assert_eq!(
        (r.emg[(1, 0)], r.emg[(1, 2)], r.emg[(1, 7)]),
        (-2.0, -8.0, 8.0)
    );
    assert!(
        r.emg_updates > 3000 && r.emg_updates < 4500,
        "{}",
        r.emg_updates
    );
}

#[test]
fn every_recording_loads_with_force_in_the_physical_range() {
    let options = LoadOptions::default();
    let all = load_recordings(raw_dir(), &options).unwrap();
    assert_eq!(all.len(), 24);
    println!("file rows dropped fragment truncated glued out-of-range emg-updates max-force");
    for r in &all {
        let max = r.force.max();
        println!(
            "{} {} {} {} {} {} {} {} {}",
            r.name,
            r.n_samples(),
            r.n_dropped(),
            r.dropped_for(DropReason::Fragment),
            r.dropped_for(DropReason::Truncated),
            r.dropped_for(DropReason::Glued),
            r.dropped_for(DropReason::OutOfRange),
            r.emg_updates,
            max
        );
        assert!((12_000..12_300).contains(&r.n_samples()), "{}", r.name);
        assert_eq!(r.emg.nrows(), r.n_samples());
        assert_eq!(r.emg.ncols(), EMG_CHANNELS);
        assert_eq!(r.force_valid.len(), r.n_samples());
        assert_eq!(
            r.force_valid.iter().filter(|v| !**v).count(),
            r.n_dropped(),
            "{}",
            r.name
        );
        // Cleaned force: finite, within [0, max], no glued 5+-digit values.
        assert!(r.force.iter().all(|f| f.is_finite()));
        assert!(
            r.force.min() >= 0.0 && max <= options.max_force_counts,
            "{}",
            r.name
        );
        // Between 15 % and 35 % of the polls were corrupted in every file.
        let share = r.n_dropped() as f64 / r.n_samples() as f64;
        assert!((0.15..0.35).contains(&share), "{}: {share}", r.name);
        // 50–65 s at the nominal 200 Hz
        assert!((50.0..65.0).contains(&r.duration_s()));
    }
    // Genuine readings above the data set's 3000-count cut are kept.
    let r23 = all.iter().find(|r| r.name == "23").unwrap();
    assert!(r23.force.max() > 4000.0);
}

#[test]
fn the_myo_pipeline_runs_on_a_real_recording() {
    let r = load_recording(raw_dir().join("05.csv"), &LoadOptions::default()).unwrap();
    let config = EmgConfig::myo_200hz();
    let out = process_batch(&config, &r.emg, None).unwrap();
    let n_windows = (r.n_samples() - config.window) / config.hop + 1;
    assert_eq!(out.features.shape(), (n_windows, 4 * EMG_CHANNELS));
    assert!(out.features.iter().all(|v| v.is_finite() && *v >= 0.0));
    // The band-pass removes the offset: the filtered mean is ≈ 0.
    for c in 0..EMG_CHANNELS {
        let col = out.filtered.column(c);
        assert!(
            col.mean().abs() < 0.05 * col.abs().mean().max(1e-9),
            "channel {c}"
        );
    }
    // 1.5 kHz EMG settings are rejected for 200 Hz data.
    let mut wrong = EmgConfig::surface_1khz();
    wrong.sample_rate_hz = r.sample_rate_hz;
    let err = process_batch(&wrong, &r.emg, None).unwrap_err();
    assert!(err.to_string().contains("upper cut-off"), "{err}");
}
