//! The data-glove pipeline: calibration inverts exactly, the debounce
//! ignores tremor and follows deliberate moves, the stream's reference is
//! continuous with the finite difference as velocity, bad input is named.

use approx::assert_relative_eq;
use hand_control::glove::{
    seed_hand_fist_posture, seed_hand_open_posture, Debounce, GloveLayout, GloveMap,
    GloveSensorModel, GloveStream, GraspTrace, SensorTerm,
};
use hand_control::{ControlError, InputError};
use hand_kinematics::{builtin, Model};

fn seed() -> (Model, GloveMap, GloveSensorModel) {
    let model = builtin::seed_hand().unwrap();
    let map = GloveMap::seed_hand_glove22(&model).unwrap();
    (model, map, GloveSensorModel::generic22())
}

fn mapped(map: &GloveMap, reading: &[f64]) -> Vec<f64> {
    let mut q = vec![0.0; map.coordinate_count()];
    map.map(reading, &mut q).unwrap();
    q
}

#[test]
fn calibration_inverts_the_open_and_fist_readings() {
    let (model, map, glove) = seed();
    assert_eq!(map.sensor_count(), 22);
    assert_eq!(map.coordinate_count(), model.nq());
    for (reading, posture) in [
        (glove.open_reading(), seed_hand_open_posture()),
        (glove.fist_reading(), seed_hand_fist_posture()),
    ] {
        let mut q = vec![0.0; 20];
        let report = map.map(&reading, &mut q).unwrap();
        assert_eq!(report.clamped, 0);
        for j in 0..20 {
            assert_relative_eq!(q[j], posture[j], epsilon = 1e-12);
        }
    }
    // A single-sensor row is K = (q_fist − q_open)/(x_fist − x_open),
    // a = x_open − q_open/K (index_j2 ← index_mcp, sensor 4).
    let (open, fist) = (glove.open_reading(), glove.fist_reading());
    let (q_open, q_fist) = (seed_hand_open_posture(), seed_hand_fist_posture());
    let row = map.row(5);
    assert_eq!(row.len(), 1);
    assert_eq!(row[0].sensor, 4);
    let k = (q_fist[5] - q_open[5]) / (fist[4] - open[4]);
    assert_relative_eq!(row[0].gain, k, max_relative = 1e-15);
    assert_relative_eq!(row[0].offset, open[4] - q_open[5] / k, max_relative = 1e-15);
    // The thumb rows are composite: several sensors.
    assert_eq!(map.row(0).len(), 2);
    assert_eq!(map.row(1).len(), 3);
    // Half-way readings map half-way (the map is affine).
    let half: Vec<f64> = open.iter().zip(&fist).map(|(a, b)| 0.5 * (a + b)).collect();
    let q = mapped(&map, &half);
    for j in 0..20 {
        assert_relative_eq!(q[j], 0.5 * (q_open[j] + q_fist[j]), epsilon = 1e-12);
    }
}

#[test]
fn readings_beyond_the_fist_are_clamped_and_reported() {
    let (model, map, glove) = seed();
    let (open, fist) = (glove.open_reading(), glove.fist_reading());
    // Twice the open→fist excursion overshoots the 90° flexion limits.
    let over: Vec<f64> = open
        .iter()
        .zip(&fist)
        .map(|(a, b)| a + 2.0 * (b - a))
        .collect();
    let mut q = vec![0.0; 20];
    let report = map.map(&over, &mut q).unwrap();
    assert!(report.clamped > 0);
    let first = report.first_clamped.unwrap();
    assert_eq!(q[first], model.coordinates()[first].limits.upper);
    for (c, &qj) in model.coordinates().iter().zip(&q) {
        assert!(c.limits.lower <= qj && qj <= c.limits.upper);
    }
}

#[test]
fn bad_readings_and_maps_are_named() {
    let (model, map, glove) = seed();
    let mut q = vec![0.0; 20];
    let err = map.map(&[0.0; 21], &mut q).unwrap_err();
    assert!(
        matches!(
            err,
            ControlError::Input(InputError::LengthMismatch {
                expected: 22,
                got: 21,
                ..
            })
        ),
        "{err}"
    );
    let mut reading = glove.open_reading();
    reading[7] = f64::NAN;
    let err = map.map(&reading, &mut q).unwrap_err();
    assert!(
        err.to_string()
            .contains("glove reading is not finite (entry 7 = NaN)"),
        "{err}"
    );
    assert!(map.map(&glove.open_reading(), &mut [0.0; 19]).is_err());

    let mut rows: Vec<Vec<SensorTerm>> = (0..20)
        .map(|j| {
            vec![SensorTerm {
                sensor: j,
                gain: 0.01,
                offset: 40.0,
            }]
        })
        .collect();
    rows[5][0].sensor = 22;
    let err = GloveMap::new(&model, 22, &rows).unwrap_err();
    assert!(err.to_string().contains("q5 (index_j2) term 0"), "{err}");
    rows[5][0].sensor = 5;
    rows[9][0].gain = f64::INFINITY;
    let err = GloveMap::new(&model, 22, &rows).unwrap_err();
    assert!(err.to_string().contains("q9 (middle_j2)"), "{err}");
    assert!(GloveMap::new(&model, 22, &rows[..19]).is_err());

    let layout = GloveLayout::generic22_seed_hand();
    let (open, fist) = (glove.open_reading(), glove.fist_reading());
    let q_open = seed_hand_open_posture();
    let mut q_fist = seed_hand_fist_posture();
    q_fist[13] = q_open[13];
    let err = GloveMap::calibrate(&model, &layout, &open, &fist, &q_open, &q_fist).unwrap_err();
    assert!(err.to_string().contains("q13 (ring_j2)"), "{err}");
    let mut same = fist.clone();
    same[11] = open[11];
    let err = GloveMap::calibrate(
        &model,
        &layout,
        &open,
        &same,
        &q_open,
        &seed_hand_fist_posture(),
    )
    .unwrap_err();
    assert!(err.to_string().contains("sensor 11 (ring_mcp)"), "{err}");
    let mut nan = open.clone();
    nan[3] = f64::NAN;
    let err = GloveMap::calibrate(
        &model,
        &layout,
        &nan,
        &fist,
        &q_open,
        &seed_hand_fist_posture(),
    )
    .unwrap_err();
    assert!(
        err.to_string()
            .contains("open reading is not finite (entry 3 = NaN)"),
        "{err}"
    );
}

/// The mapped postures of a synthetic grasp recording.
fn mapped_trace(trace: &GraspTrace) -> (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let (_, map, glove) = seed();
    let recording = trace.record(&glove).unwrap();
    let postures = recording.readings.iter().map(|r| mapped(&map, r)).collect();
    (recording.times, recording.readings, postures)
}

#[test]
fn debounce_ignores_tremor_below_the_threshold() {
    for seed in 0..8 {
        // A 1° tremor with sensor noise while holding the grasp and at rest.
        let trace = GraspTrace {
            tremor_amplitude: 1f64.to_radians(),
            seed,
            ..GraspTrace::default()
        };
        let (times, _, postures) = mapped_trace(&trace);
        let holding = trace.open_time + trace.close_time;
        for (from, to) in [(0.0, trace.open_time), (holding, holding + trace.hold_time)] {
            let window: Vec<&Vec<f64>> = times
                .iter()
                .zip(&postures)
                .filter(|(t, _)| (from..to).contains(*t))
                .map(|(_, q)| q)
                .collect();
            let mut debounce = Debounce::new(20, Debounce::DEFAULT_THRESHOLD).unwrap();
            debounce.apply(window[0]).unwrap();
            let first = debounce.accepted().to_vec();
            let mut jitter = 0.0f64;
            for q in &window[1..] {
                assert_eq!(
                    debounce.apply(q).unwrap(),
                    0,
                    "seed {seed}: tremor moved a target"
                );
                for j in 0..20 {
                    jitter = jitter.max((q[j] - first[j]).abs());
                }
            }
            assert_eq!(debounce.accepted(), &first[..]);
            // The tremor is there: well above a degree peak to peak.
            assert!(jitter > 0.5f64.to_radians(), "seed {seed}: jitter {jitter}");
            assert!(jitter < Debounce::DEFAULT_THRESHOLD);
        }
    }
}

#[test]
fn debounce_follows_a_deliberate_move_within_one_sample() {
    let mut debounce = Debounce::new(3, Debounce::DEFAULT_THRESHOLD).unwrap();
    debounce.apply(&[0.2, 0.5, 0.0]).unwrap();
    let step = 30f64.to_radians();
    assert_eq!(debounce.apply(&[0.2 + step, 0.5, 0.0]).unwrap(), 1);
    assert_relative_eq!(debounce.accepted()[0], 0.2 + step);
    // A 30° ramp over 1 s at 30 Hz is followed to within the threshold.
    let mut lag = 0.0f64;
    for k in 1..=30 {
        let y = 0.2 + step - step * k as f64 / 30.0;
        debounce.apply(&[y, 0.5, 0.0]).unwrap();
        lag = lag.max((debounce.accepted()[0] - y).abs());
    }
    assert!(lag <= Debounce::DEFAULT_THRESHOLD, "lag {lag}");
    // Per-joint thresholds; errors name the joint.
    let err = Debounce::with_thresholds(&[0.1, -0.1]).unwrap_err();
    assert!(err.to_string().contains("debounce threshold[1]"), "{err}");
    assert!(debounce.apply(&[0.0, f64::NAN, 0.0]).is_err());
    assert!(debounce.apply(&[0.0]).is_err());
}

#[test]
fn stream_reference_is_continuous_and_its_velocity_is_the_difference() {
    let (model, map, glove) = seed();
    let trace = GraspTrace {
        seed: 3,
        ..GraspTrace::default()
    };
    let recording = trace.record(&glove).unwrap();
    let mut stream = GloveStream::new(map, Debounce::DEFAULT_THRESHOLD, 30.0).unwrap();
    let n = model.nq();
    let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
    let (mut before, mut qd_before) = (vec![0.0; n], vec![0.0; n]);
    let (mut q_next, mut qd_next) = (vec![0.0; n], vec![0.0; n]);
    let dt = 1e-3;
    let mut worst_boundary = 0.0f64;
    let mut worst_fd = 0.0f64;
    let mut steps = 0;
    // Arrival times jitter by up to ±8 ms around the nominal 30 Hz grid.
    for (k, (t_nominal, reading)) in recording.times.iter().zip(&recording.readings).enumerate() {
        let t = t_nominal + 0.008 * ((k as f64) * 1.7).sin();
        if k > 0 {
            stream.reference(t, &mut before, &mut qd_before).unwrap();
        }
        stream.update(t, reading).unwrap();
        stream.reference(t, &mut q, &mut qd).unwrap();
        if k > 0 {
            for j in 0..n {
                worst_boundary = worst_boundary.max((q[j] - before[j]).abs());
            }
        }
        // The 1 kHz loop until the next sample.
        let next = recording.times.get(k + 1).copied().unwrap_or(t + 0.05);
        let mut tc = t;
        while tc + dt < next {
            stream.reference(tc, &mut q, &mut qd).unwrap();
            stream
                .reference(tc + dt, &mut q_next, &mut qd_next)
                .unwrap();
            let inside = tc + dt <= t + stream.period();
            for j in 0..n {
                let step = (q_next[j] - q[j]).abs();
                assert!(
                    step <= qd[j].abs().max(qd_next[j].abs()) * dt + 1e-12,
                    "jump at {tc}"
                );
                if inside {
                    worst_fd = worst_fd.max((qd[j] - (q_next[j] - q[j]) / dt).abs());
                }
            }
            steps += 1;
            tc += dt;
        }
    }
    println!("stream: {steps} control steps; boundary jump {worst_boundary:.1e}, velocity vs difference {worst_fd:.1e} rad/s");
    assert_eq!(worst_boundary, 0.0);
    assert!(worst_fd < 1e-9, "{worst_fd}");
}

#[test]
fn stream_follows_the_grasp_within_the_threshold() {
    let (_, map, glove) = seed();
    let trace = GraspTrace {
        seed: 11,
        ..GraspTrace::default()
    };
    let recording = trace.record(&glove).unwrap();
    let mut stream = GloveStream::new(map, Debounce::DEFAULT_THRESHOLD, 30.0).unwrap();
    let (q_open, q_fist) = (seed_hand_open_posture(), seed_hand_fist_posture());
    let (mut q, mut qd) = (vec![0.0; 20], vec![0.0; 20]);
    let mut worst = 0.0f64;
    for ((&t, reading), &c) in recording
        .times
        .iter()
        .zip(&recording.readings)
        .zip(&recording.closure)
    {
        stream.update(t, reading).unwrap();
        // One period later the reference has reached this sample's target.
        stream
            .reference(t + stream.period(), &mut q, &mut qd)
            .unwrap();
        for j in 0..20 {
            let intended = q_open[j] + c * (q_fist[j] - q_open[j]);
            worst = worst.max((q[j] - intended).abs());
        }
    }
    println!(
        "stream vs intended posture: worst {:.2}°",
        worst.to_degrees()
    );
    // Threshold plus tremor and noise (a few degrees).
    assert!(
        worst < Debounce::DEFAULT_THRESHOLD + 3f64.to_radians(),
        "{}",
        worst.to_degrees()
    );
    let closed = recording.closure.iter().cloned().fold(0.0, f64::max);
    assert_relative_eq!(closed, trace.closure, epsilon = 1e-12);
}

#[test]
fn stream_refuses_bad_input_by_name() {
    let (_, map, glove) = seed();
    let mut stream = GloveStream::new(map.clone(), Debounce::DEFAULT_THRESHOLD, 30.0).unwrap();
    let (mut q, mut qd) = (vec![0.0; 20], vec![0.0; 20]);
    let err = stream.reference(0.0, &mut q, &mut qd).unwrap_err();
    assert!(err.to_string().contains("no glove sample"), "{err}");
    stream.update(0.1, &glove.open_reading()).unwrap();
    let err = stream.update(0.1, &glove.open_reading()).unwrap_err();
    assert!(err.to_string().contains("glove sample time"), "{err}");
    let mut bad = glove.open_reading();
    bad[20] = f64::INFINITY;
    let err = stream.update(0.2, &bad).unwrap_err();
    assert!(
        err.to_string()
            .contains("glove reading is not finite (entry 20 = inf)"),
        "{err}"
    );
    assert!(stream.update(0.3, &bad[..5]).is_err());
    assert!(stream.reference(0.3, &mut q[..3], &mut qd).is_err());
    assert!(GloveStream::new(map.clone(), -1.0, 30.0).is_err());
    assert!(GloveStream::new(map, 0.1, 0.0).is_err());
}

#[test]
fn synthetic_traces_are_seeded_and_shaped_like_a_grasp() {
    let glove = GloveSensorModel::generic22();
    let trace = GraspTrace::default();
    let a = trace.record(&glove).unwrap();
    let b = trace.record(&glove).unwrap();
    assert_eq!(a, b);
    let other = GraspTrace { seed: 1, ..trace }.record(&glove).unwrap();
    assert_ne!(a.readings, other.readings);
    assert_eq!(
        a.times.len(),
        (trace.duration() * 30.0).floor() as usize + 1
    );
    assert!((8.0..12.0).contains(&a.tremor_frequency));
    assert_eq!(a.closure[0], 0.0);
    assert_eq!(*a.closure.last().unwrap(), 0.0);
    assert!(a
        .readings
        .iter()
        .flatten()
        .all(|x| (0.0..=255.0).contains(x)));
    // Without tremor or noise the readings are the sensor model of the
    // blended angles exactly.
    let clean = GraspTrace {
        tremor_amplitude: 0.0,
        noise: 0.0,
        ..trace
    }
    .record(&glove)
    .unwrap();
    let (open, fist) = (glove.open_reading(), glove.fist_reading());
    for (reading, &c) in clean.readings.iter().zip(&clean.closure) {
        for s in 0..22 {
            assert_relative_eq!(
                reading[s],
                open[s] + c * (fist[s] - open[s]),
                epsilon = 1e-9
            );
        }
    }
    let err = GraspTrace {
        closure: 1.5,
        ..trace
    }
    .record(&glove)
    .unwrap_err();
    assert!(err.to_string().contains("closure"), "{err}");
    let err = GraspTrace {
        noise: f64::NAN,
        ..trace
    }
    .record(&glove)
    .unwrap_err();
    assert!(err.to_string().contains("noise"), "{err}");
}
