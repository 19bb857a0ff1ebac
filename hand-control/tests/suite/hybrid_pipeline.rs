//! The glove + EMG hybrid pipeline of paper 000: the streamed EMG force
//! estimator against hand-nn's batch path, the glove reference's
//! continuity and debounce bound, allocation-free hot calls and named
//! errors. The closed loop on stiff walls is tested with the experiment
//! (`hand-experiments/tests/experiments/hybrid.rs`).

use dexhand_tests::allocation_count;
use dexhand_tests::nn_fixtures::random_network;
use hand_control::glove::{GloveMap, GloveSensorModel, GloveStream, GraspTrace};
use hand_control::{
    Controller, EmgForceEstimator, ForceCalibration, GraspDirections, HybridPipeline,
    HybridPostureForce, Reference, State,
};
use hand_dynamics::DynamicsData;
use hand_kinematics::{builtin, Model};
use hand_nn::emg::process_batch;
use hand_nn::{generate_synthetic_emg, Grasp, MinMaxScaler, SyntheticConfig};
use nalgebra::DMatrix;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// A short synthetic power-grasp session at 1 kHz (8 channels).
fn synthetic_session(seconds: f64, seed: u64) -> hand_nn::SyntheticRecording {
    let mut config = SyntheticConfig::default();
    config.duration_s = seconds;
    generate_synthetic_emg(&config, Grasp::PowerGrasp, seed).unwrap()
}

fn row(m: &DMatrix<f64>, t: usize) -> Vec<f64> {
    m.row(t).iter().copied().collect()
}

/// Plumbing plus causality: the estimator is hand-nn's stream + the same
/// `TrainedMlp`, so at every window end its estimate must equal the batch
/// prediction on `process_batch`'s features (with and without a
/// per-session feature scaler), and it must not see the future.
#[test]
fn estimator_reproduces_the_batch_prediction_sample_by_sample() {
    let recording = synthetic_session(2.0, 3);
    let config = recording.emg_config();
    let batch = process_batch(&config, &recording.emg, None).unwrap();
    let scaler = MinMaxScaler::fit(&batch.features).unwrap();
    for feature_scaler in [None, Some(scaler.clone())] {
        let scaled = match &feature_scaler {
            Some(s) => s.transform(&batch.features).unwrap(),
            None => batch.features.clone(),
        };
        let network = random_network(32, &scaled, 11);
        let expected = network.predict_batch(&scaled).unwrap();
        let spread = expected.max() - expected.min();
        assert!(spread > 0.05, "the network output barely varies: {spread}");
        let mut estimator = EmgForceEstimator::new(
            network,
            &config,
            8,
            feature_scaler.clone(),
            ForceCalibration::paper(),
        )
        .unwrap();
        let mut window = 0;
        for t in 0..recording.n_samples() {
            let ready = estimator.push(&row(&recording.emg, t)).unwrap();
            assert_eq!(ready, batch.window_ends.get(window) == Some(&t), "t = {t}");
            if window == 0 && !ready {
                assert_eq!(estimator.normalised(), 0.0, "an estimate before any window");
            }
            if ready {
                let y = expected[(window, 0)];
                assert!(
                    (estimator.normalised() - y).abs() <= 1e-9 * (1.0 + y.abs()),
                    "window {window}: {} vs batch {y}",
                    estimator.normalised()
                );
                assert_eq!(estimator.force(), 10.0 * y.clamp(0.0, 1.0));
                window += 1;
            }
        }
        assert_eq!(window, batch.window_ends.len());
        assert_eq!(estimator.estimates(), window);
    }

    // Causality: changing the samples after t_cut leaves every estimate up
    // to t_cut unchanged, bit for bit.
    let network = random_network(32, &batch.features, 5);
    let mut a =
        EmgForceEstimator::new(network.clone(), &config, 8, None, ForceCalibration::paper())
            .unwrap();
    let mut b = a.clone();
    let cut = 1234;
    let mut changed_after = false;
    for t in 0..recording.n_samples() {
        let x = row(&recording.emg, t);
        let y: Vec<f64> = if t > cut {
            x.iter().map(|v| 5.0 * v + 1e-3).collect()
        } else {
            x.clone()
        };
        a.push(&x).unwrap();
        b.push(&y).unwrap();
        if t <= cut {
            assert_eq!(
                a.normalised().to_bits(),
                b.normalised().to_bits(),
                "t = {t}"
            );
        } else if a.normalised() != b.normalised() {
            changed_after = true;
        }
    }
    assert!(
        changed_after,
        "the altered future never reached the estimate"
    );
}

/// The pipeline of the seed hand with a random network.
fn seed_hand_pipeline(model: &Model) -> (HybridPipeline, hand_nn::SyntheticRecording) {
    let recording = synthetic_session(1.0, 7);
    let config = recording.emg_config();
    let batch = process_batch(&config, &recording.emg, None).unwrap();
    let network = random_network(32, &batch.features, 2);
    let estimator =
        EmgForceEstimator::new(network, &config, 8, None, ForceCalibration::paper()).unwrap();
    let glove =
        GloveStream::new(GloveMap::seed_hand_glove22(model).unwrap(), 5.0 * DEG, 30.0).unwrap();
    let directions =
        GraspDirections::thumb_opposed(model, &hand_control::glove::seed_hand_fist_posture())
            .unwrap();
    (
        HybridPipeline::new(model, glove, estimator, directions).unwrap(),
        recording,
    )
}

/// The reference q_d is continuous at 1 kHz (it moves at most one glove
/// step per glove period per control step) and, once a glove period has
/// passed, sits within the 5° debounce threshold of the glove's own mapped
/// reading; the debounce lets through far fewer updates than the raw
/// stream (the tremor of 0.75° never passes).
#[test]
fn reference_is_continuous_and_follows_the_glove_within_the_debounce() {
    let model = builtin::seed_hand().unwrap();
    let (mut pipeline, _) = seed_hand_pipeline(&model);
    let trace = GraspTrace::default();
    let glove = GloveSensorModel::generic22();
    let recording = trace.record(&glove).unwrap();
    let map = GloveMap::seed_hand_glove22(&model).unwrap();
    let n = model.nq();
    let mut mapped = vec![0.0; n];
    let mut reference = Reference::new(&model);
    let mut previous: Option<Vec<f64>> = None;
    let dt = 1e-3;
    let steps = (trace.duration() / dt).round() as usize;
    let mut next = 0;
    let mut last_mapped = vec![0.0; n];
    let mut worst_lag_error: f64 = 0.0;
    let mut worst_jump: f64 = 0.0;
    // Largest per-joint change between consecutive mapped glove samples.
    let mut max_sample_step: f64 = 0.0;
    for k in 0..=steps {
        let t = k as f64 * dt;
        while next < recording.times.len() && recording.times[next] <= t + 1e-12 {
            pipeline
                .glove_sample(recording.times[next], &recording.readings[next])
                .unwrap();
            map.map(&recording.readings[next], &mut mapped).unwrap();
            if next > 0 {
                for (a, b) in mapped.iter().zip(&last_mapped) {
                    max_sample_step = max_sample_step.max((a - b).abs());
                }
            }
            last_mapped.copy_from_slice(&mapped);
            next += 1;
        }
        pipeline.fill_reference(t, &mut reference).unwrap();
        if let Some(p) = &previous {
            for (a, b) in reference.q.iter().zip(p) {
                worst_jump = worst_jump.max((a - b).abs());
            }
        }
        previous = Some(reference.q.clone());
        // A full glove period after the last sample: q_d is at its target.
        let since = t - recording.times[next - 1];
        if since >= pipeline.glove().period() - 1e-9 {
            for (a, b) in reference.q.iter().zip(&last_mapped) {
                worst_lag_error = worst_lag_error.max((a - b).abs());
            }
        }
    }
    // The target jumps by at most (one sample's change + the threshold)
    // and the reference spreads that over P = 1/30 s: per 1 ms step at most
    // (max step + 5°) · dt · 30.
    let bound = (max_sample_step + 5.0 * DEG) * dt * 30.0 + 1e-12;
    assert!(
        worst_jump <= bound,
        "q_d jumps {worst_jump} rad in 1 ms (bound {bound})"
    );
    assert!(worst_jump < 1.0 * DEG, "q_d jumps {} deg", worst_jump / DEG);
    assert!(
        worst_lag_error <= 5.0 * DEG + 1e-12,
        "q_d is {} deg from the glove after a period",
        worst_lag_error / DEG
    );
    // The debounce swallows the tremor: a hold of 1.5 s at 30 Hz gives 45
    // samples per joint with no accepted change.
    let raw = pipeline.glove_samples();
    assert_eq!(raw, recording.times.len());
    assert!(pipeline.changed_joints() > 0);
    assert!(
        pipeline.changed_joints() < (raw - 1) * n / 4,
        "{} of {} joint updates passed",
        pipeline.changed_joints(),
        (raw - 1) * n
    );
}

/// The reading of the glove at closure c without tremor or noise.
fn closure_reading(glove: &GloveSensorModel, c: f64) -> Vec<f64> {
    let angles: Vec<f64> = (0..glove.sensor_count())
        .map(|s| glove.open_angles[s] + c * (glove.fist_angles[s] - glove.open_angles[s]))
        .collect();
    let mut reading = vec![0.0; glove.sensor_count()];
    glove.reading_into(&angles, &mut reading).unwrap();
    reading
}

/// Every hot call of the pipeline and the law allocates nothing.
#[test]
fn the_control_step_allocates_nothing() {
    let model = builtin::seed_hand().unwrap();
    let n = model.nq();
    let (mut pipeline, recording) = seed_hand_pipeline(&model);
    let glove = GloveSensorModel::generic22();
    let reading = closure_reading(&glove, 0.5);
    let q = hand_control::glove::seed_hand_fist_posture();
    let mut control = HybridPostureForce::new(&model, &vec![0.5; n], &vec![0.02; n], true).unwrap();
    let mut data = DynamicsData::new(&model);
    let mut reference = Reference::new(&model);
    let mut tau = vec![0.0; n];
    let qd = vec![0.01; n];
    let samples: Vec<Vec<f64>> = (0..recording.n_samples())
        .map(|t| row(&recording.emg, t))
        .collect();
    pipeline.glove_sample(0.0, &reading).unwrap();
    let before = allocation_count();
    let mut windows = 0;
    for (k, sample) in samples.iter().enumerate() {
        let t = k as f64 * 1e-3;
        if k % 33 == 32 {
            pipeline.glove_sample(t, &reading).unwrap();
        }
        windows += pipeline.emg_sample(sample).unwrap() as usize;
        pipeline.fill_reference(t, &mut reference).unwrap();
        tau.fill(0.0);
        control
            .torque(
                &model,
                &mut data,
                &State::new(t, &q, &qd),
                &reference,
                &mut tau,
            )
            .unwrap();
    }
    let allocations = allocation_count() - before;
    assert!(windows > 10, "only {windows} network evaluations");
    assert!(reference.tips[0].force.norm() > 0.0);
    assert_eq!(
        allocations, 0,
        "{allocations} allocations in the control loop"
    );
}

fn error_text<T>(result: hand_control::Result<T>) -> String {
    match result {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

/// Bad inputs are errors that name the item.
#[test]
fn bad_inputs_are_errors_naming_the_item() {
    let model = builtin::seed_hand().unwrap();
    let (mut pipeline, recording) = seed_hand_pipeline(&model);
    // A glove reading of the wrong length.
    let e = error_text(pipeline.glove_sample(0.0, &[0.0; 21]));
    assert!(e.contains("glove reading") && e.contains("21"), "{e}");
    // NaN EMG.
    let mut sample = row(&recording.emg, 0);
    sample[3] = f64::NAN;
    let e = error_text(pipeline.emg_sample(&sample));
    assert!(
        e.contains("EMG sample is not finite (entry 3 = NaN)"),
        "{e}"
    );
    let e = error_text(pipeline.emg_sample(&[0.0; 7]));
    assert!(e.contains("EMG sample") && e.contains('7'), "{e}");
    // Before any glove sample there is no reference.
    let mut reference = Reference::new(&model);
    let e = error_text(pipeline.fill_reference(0.0, &mut reference));
    assert!(e.contains("glove reference"), "{e}");
    // A network of the wrong input size (16 inputs for 8 channels).
    let config = recording.emg_config();
    let small = random_network(16, &DMatrix::from_fn(3, 16, |i, j| (i + j) as f64), 1);
    let e = error_text(EmgForceEstimator::new(
        small.clone(),
        &config,
        8,
        None,
        ForceCalibration::paper(),
    ));
    assert!(
        e.contains("EMG force network inputs") && e.contains("16") && e.contains("32"),
        "{e}"
    );
    // A feature scaler of the wrong size.
    let e = error_text(EmgForceEstimator::new(
        small.clone(),
        &config,
        4,
        Some(MinMaxScaler::fit(&DMatrix::from_fn(3, 8, |i, j| (i * j) as f64)).unwrap()),
        ForceCalibration::paper(),
    ));
    assert!(e.contains("EMG feature scaler"), "{e}");
    // A bad calibration.
    let e = error_text(ForceCalibration::new(f64::NAN));
    assert!(e.contains("F_max"), "{e}");
    // Unreadable and malformed model files.
    let dir = std::env::temp_dir().join(format!("hybrid_pipeline_test_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("missing.json");
    let e = error_text(EmgForceEstimator::from_file(
        &missing,
        &config,
        8,
        None,
        ForceCalibration::paper(),
    ));
    assert!(
        e.contains("EMG force model file") && e.contains("missing.json"),
        "{e}"
    );
    let garbage = dir.join("garbage.json");
    std::fs::write(&garbage, "{\"format\": \"dexhand-mlp\", \"version\": 1").unwrap();
    let e = error_text(EmgForceEstimator::from_file(
        &garbage,
        &config,
        8,
        None,
        ForceCalibration::paper(),
    ));
    assert!(e.contains("garbage.json"), "{e}");
    // A saved model round-trips through the file and still checks its size.
    let saved = dir.join("small.json");
    hand_nn::save_json(&small, &saved).unwrap();
    let e = error_text(EmgForceEstimator::from_file(
        &saved,
        &config,
        8,
        None,
        ForceCalibration::paper(),
    ));
    assert!(e.contains("EMG force network inputs"), "{e}");
    assert!(
        EmgForceEstimator::from_file(&saved, &config, 4, None, ForceCalibration::paper()).is_ok()
    );
    let _ = std::fs::remove_dir_all(&dir);
    // A one-finger model has no centroid to push towards.
    let finger = builtin::seed_finger().unwrap();
    let e = error_text(GraspDirections::thumb_opposed(
        &finger,
        &[0.0, 0.5, 0.4, 0.3],
    ));
    assert!(e.contains("seed_finger") && e.contains("finger"), "{e}");
    // A glove map for another model.
    let glove = GloveStream::new(GloveMap::seed_hand_glove22(&model).unwrap(), 0.1, 30.0).unwrap();
    let estimator = pipeline.estimator().clone();
    let directions = GraspDirections::new(&finger, &[nalgebra::Vector3::x()], &[1.0]).unwrap();
    let e = error_text(HybridPipeline::new(&finger, glove, estimator, directions));
    assert!(e.contains("glove map") && e.contains("seed_finger"), "{e}");
}

#[test]
fn a_saved_model_drives_the_force_set_points_through_its_stream() {
    use hand_nn::emg::{load_recording, LoadOptions};
    use hand_nn::emg_force::{EmgForceModel, EmgForceStream, PipelineSettings, StreamCalibration};
    let Ok(dir) = dexhand_tests::shared_path("data/emg_grip_force/raw") else {
        eprintln!("shared recordings not found: skipped");
        return;
    };
    let train = load_recording(dir.join("01.csv"), &LoadOptions::default()).unwrap();
    let test = load_recording(dir.join("13.csv"), &LoadOptions::default()).unwrap();
    let mut trainer = hand_nn::TrainerConfig::emg_force();
    trainer.options.stop.max_epochs = 10;
    let (saved, _) = EmgForceModel::fit(&[&train], &PipelineSettings::default(), &trainer).unwrap();
    let stream = EmgForceStream::new(&saved, 200.0, &StreamCalibration::FirstSeconds(5.0)).unwrap();
    let mut reference_stream = stream.clone();
    let calibration = ForceCalibration::new(8.0).unwrap();
    let estimator = EmgForceEstimator::from_model(stream, calibration).unwrap();
    assert_eq!(estimator.channels(), 8);
    assert_eq!(estimator.network(), saved.network());
    let model = builtin::seed_hand().unwrap();
    let glove = GloveStream::new(
        GloveMap::seed_hand_glove22(&model).unwrap(),
        5.0 * DEG,
        30.0,
    )
    .unwrap();
    let q_grasp = hand_control::glove::seed_hand_fist_posture();
    let directions = GraspDirections::thumb_opposed(&model, &q_grasp).unwrap();
    let mut pipeline = HybridPipeline::new(&model, glove, estimator, directions).unwrap();
    pipeline
        .glove_sample(0.0, &GloveSensorModel::generic22().fist_reading())
        .unwrap();
    let mut reference = Reference::new(&model);
    let mut updates = 0;
    let mut allocations = 0;
    for t in 0..3000 {
        let sample = row(&test.emg, t);
        let expected = reference_stream.push(&sample).unwrap();
        let before = allocation_count();
        let updated = pipeline.emg_sample(&sample).unwrap();
        pipeline.fill_reference(0.0, &mut reference).unwrap();
        if t >= 1000 {
            allocations += allocation_count() - before;
        }
        assert_eq!(updated, expected.is_some(), "sample {t}");
        // No estimate while the first 5 s (1000 rows) calibrate.
        assert!(!(updated && t < 1000), "sample {t}");
        if let Some(e) = expected {
            updates += 1;
            // The thumb pushes F = F_max clamp(y, 0, 1) along its direction.
            let f = reference.tips[0].force.norm();
            assert!(
                (f - calibration.newtons(e.force)).abs() < 1e-12,
                "{f} vs {e:?}"
            );
            assert_eq!(pipeline.estimator().normalised(), e.force);
        }
    }
    assert_eq!(updates, (3000 - 1000) / 20);
    assert_eq!(
        allocations, 0,
        "after the calibration the EMG step allocates nothing"
    );
}
