//! The streaming EMG → force estimator against the batch `predict` on the
//! real recordings of `shared/data`: fitted on one subject, streamed on
//! another, window for window, with the normalisation from the first
//! seconds of the stream and from a separate calibration recording, with
//! and without the channel rotation; and bad input named.

use std::path::PathBuf;

use hand_nn::emg::{load_recording, LoadOptions, Recording};
use hand_nn::emg_force::{
    EmgForceModel, EmgForceStream, FeatureSet, Normalisation, PipelineSettings, StreamCalibration,
    StreamEstimate,
};
use hand_nn::TrainerConfig;
use nalgebra::DMatrix;

fn recording(name: &str) -> Recording {
    let dir: PathBuf =
        dexhand_tests::shared_path("data/emg_grip_force/raw").unwrap_or_else(|e| panic!("{e}"));
    load_recording(dir.join(format!("{name}.csv")), &LoadOptions::default()).unwrap()
}

fn quick_trainer() -> TrainerConfig {
    let mut t = TrainerConfig::emg_force();
    t.options.stop.max_epochs = 25;
    t
}

fn stream_all(stream: &mut EmgForceStream, emg: &DMatrix<f64>) -> Vec<StreamEstimate> {
    let mut sample = [0.0; 8];
    (0..emg.nrows())
        .filter_map(|t| {
            for (c, v) in sample.iter_mut().enumerate() {
                *v = emg[(t, c)];
            }
            stream.push(&sample).unwrap()
        })
        .collect()
}

/// Streams `test` with `calibration` and compares every estimate with the
/// batch prediction normalised on `batch_calibration`; returns the number
/// of estimates and the largest difference.
fn compare(
    model: &EmgForceModel,
    test: &Recording,
    calibration: StreamCalibration,
    batch_calibration: &DMatrix<f64>,
) -> (usize, usize, f64) {
    let batch = model
        .predict(
            &test.name,
            &test.emg,
            test.sample_rate_hz,
            Some(batch_calibration),
        )
        .unwrap();
    let mut stream = EmgForceStream::new(model, test.sample_rate_hz, &calibration).unwrap();
    let estimates = stream_all(&mut stream, &test.emg);
    assert_eq!(stream.rotation(), Some(batch.rotation));
    let mut worst = 0.0f64;
    for e in &estimates {
        assert_eq!(e.window_start, batch.window_starts[e.window]);
        assert_eq!(e.time_s, batch.times_s[e.window]);
        worst = worst.max((e.force - batch.force[e.window]).abs());
    }
    // Every window after the calibration is estimated, in order.
    let first = estimates.first().unwrap().window;
    assert_eq!(estimates.len(), batch.force.len() - first);
    assert!(estimates.windows(2).all(|w| w[1].window == w[0].window + 1));
    (estimates.len(), first, worst)
}

#[test]
fn streaming_equals_batch_predict_on_an_unseen_subject() {
    // Subject 1 (recordings 01, 02) trains; subject 4 (10, 11) is streamed.
    let (a, b) = (recording("01"), recording("02"));
    let (test, other) = (recording("10"), recording("11"));
    let default = PipelineSettings::default();
    let mut rotated = PipelineSettings::default();
    rotated.channel_alignment = true;
    rotated.normalisation = Normalisation::MinMax;
    rotated.feature_set = FeatureSet::parse("mav,rms,wl,zc,logvar").unwrap();
    for settings in [default, rotated] {
        let (model, _) = EmgForceModel::fit(&[&a, &b], &settings, &quick_trainer()).unwrap();
        // The first 20 s of the stream: 4000 rows, whose 197 windows of
        // 80 rows every 20 calibrate and get no estimate.
        let rows = 4000;
        let (n, first, worst) = compare(
            &model,
            &test,
            StreamCalibration::FirstSeconds(20.0),
            &test.emg.rows(0, rows).into_owned(),
        );
        assert_eq!(first, (rows - 80) / 20 + 1);
        assert!(n > 300, "{n} estimates");
        // Bit for bit: every step is the same function on the same numbers.
        assert_eq!(worst, 0.0, "first 20 s: stream − batch up to {worst:e}");
        // A separate calibration recording: every window is estimated.
        let (n, first, worst) = compare(
            &model,
            &test,
            StreamCalibration::Recording(other.emg.clone()),
            &other.emg,
        );
        assert_eq!(first, 0);
        assert_eq!(n, (test.n_samples() - 80) / 20 + 1);
        assert_eq!(
            worst, 0.0,
            "calibration file: stream − batch up to {worst:e}"
        );
    }
}

#[test]
fn bad_stream_input_is_named() {
    let a = recording("01");
    let (model, _) =
        EmgForceModel::fit(&[&a], &PipelineSettings::plain(), &quick_trainer()).unwrap();
    let err = |r: hand_nn::Result<EmgForceStream>| r.unwrap_err().to_string();
    let e = err(EmgForceStream::new(
        &model,
        1000.0,
        &StreamCalibration::FirstSeconds(20.0),
    ));
    assert!(e.contains("sample rate") && e.contains("1000"), "{e}");
    let e = err(EmgForceStream::new(
        &model,
        200.0,
        &StreamCalibration::FirstSeconds(0.1),
    ));
    assert!(
        e.contains("stream calibration") && e.contains("20 rows"),
        "{e}"
    );
    let e = err(EmgForceStream::new(
        &model,
        200.0,
        &StreamCalibration::FirstSeconds(f64::NAN),
    ));
    assert!(e.contains("calibration length"), "{e}");
    let four = DMatrix::zeros(400, 4);
    let e = err(EmgForceStream::new(
        &model,
        200.0,
        &StreamCalibration::Recording(four),
    ));
    assert!(e.contains("calibration") && e.contains("channels"), "{e}");

    let mut stream =
        EmgForceStream::new(&model, 200.0, &StreamCalibration::FirstSeconds(1.0)).unwrap();
    let e = stream.push(&[0.0; 7]).unwrap_err().to_string();
    assert!(e.contains("EMG sample") && e.contains("7"), "{e}");
    let mut bad = [1.0; 8];
    bad[3] = f64::NAN;
    let e = stream.push(&bad).unwrap_err().to_string();
    assert!(e.contains("EMG sample"), "{e}");
    assert_eq!(stream.samples(), 0, "rejected samples are not counted");
}
