//! The saved EMG → force model on the real recordings in `shared/data`: a
//! model saved and loaded predicts bit for bit the same, files of another
//! format or version are refused with a clear error, training never reads
//! the test recordings' force (a shuffled test force leaves the model and
//! the predictions unchanged and only changes the scores), an EMG-only
//! recording is predicted but not scored, and the recommended pipeline
//! scores a left-out subject above a floor.

use std::path::PathBuf;

use hand_nn::emg::{load_recording, LoadOptions, Recording};
use hand_nn::emg_force::{
    leave_one_subject_out_scores, score_prediction, train_and_score, EmgForceModel,
    PipelineSettings, TestCalibration,
};
use hand_nn::TrainerConfig;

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

/// `r` with its force rows permuted (a fixed derangement: row t takes the
/// force of row (7919 t + 13) mod N), EMG untouched.
fn shuffled_force(r: &Recording) -> Recording {
    let n = r.n_samples();
    let mut s = r.clone();
    for t in 0..n {
        let src = (7919 * t + 13) % n;
        s.force[t] = r.force[src];
        s.force_valid[t] = r.force_valid[src];
    }
    s
}

#[test]
fn saved_and_loaded_model_predicts_bit_for_bit_and_refuses_other_versions() {
    let (a, b, c) = (recording("01"), recording("02"), recording("05"));
    let mut settings = PipelineSettings::default();
    settings.channel_alignment = true;
    let (model, _) = EmgForceModel::fit(&[&a, &b], &settings, &quick_trainer()).unwrap();
    assert!(model.reference().is_some());
    assert!(settings
        .lag_candidates
        .as_ref()
        .unwrap()
        .contains(&model.settings().features.lag));
    assert_eq!(
        model.settings().lag_candidates,
        None,
        "the chosen delay is kept"
    );
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("emg_force_model.json");
    model.save(&path).unwrap();
    let loaded = EmgForceModel::load(&path).unwrap();
    assert_eq!(loaded, model);
    let p = model
        .predict(&c.name, &c.emg, c.sample_rate_hz, None)
        .unwrap();
    let q = loaded
        .predict(&c.name, &c.emg, c.sample_rate_hz, None)
        .unwrap();
    assert!(p.force.len() > 400);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&p.force), bits(&q.force));
    assert_eq!(bits(&p.times_s), bits(&q.times_s));
    assert_eq!(p.rotation, q.rotation);
    // A calibration recording sets the normalisation: the recording's own
    // EMG as calibration is the default, its first 20 s are not.
    let own = model
        .predict(&c.name, &c.emg, c.sample_rate_hz, Some(&c.emg))
        .unwrap();
    assert_eq!(bits(&own.force), bits(&p.force));
    let first = TestCalibration::FirstSeconds(20.0)
        .segment(&c)
        .unwrap()
        .unwrap();
    assert_eq!(first.nrows(), 4000);
    let short = model
        .predict(&c.name, &c.emg, c.sample_rate_hz, Some(&first))
        .unwrap();
    assert_ne!(bits(&short.force), bits(&p.force));
    let tiny = c.emg.rows(0, 10).into_owned();
    let err = model
        .predict(&c.name, &c.emg, c.sample_rate_hz, Some(&tiny))
        .unwrap_err();
    assert!(err.to_string().contains("05 (calibration)"), "{err}");

    let text = std::fs::read_to_string(&path).unwrap();
    let newer = text.replacen("\"version\": 1", "\"version\": 2", 1);
    let err = EmgForceModel::from_json(&newer, "m.json")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("m.json") && err.contains("version 2 is not supported"),
        "{err}"
    );
    let bare = text.replacen("dexhand-emg-force", "dexhand-mlp", 1);
    let err = EmgForceModel::from_json(&bare, "m.json")
        .unwrap_err()
        .to_string();
    assert!(err.contains("format is \"dexhand-mlp\""), "{err}");
    // A network whose inputs do not match the feature set is refused.
    let fewer = text.replacen("\"log_variance\": true", "\"log_variance\": false", 1);
    let err = EmgForceModel::from_json(&fewer, "m.json")
        .unwrap_err()
        .to_string();
    assert!(err.contains("inputs"), "{err}");
}

#[test]
fn the_test_force_is_read_only_to_score() {
    let (a, b, test) = (recording("01"), recording("04"), recording("10"));
    let shuffled = shuffled_force(&test);
    let settings = PipelineSettings::default();
    let run = |t: &Recording| {
        train_and_score(
            "B",
            &[&a, &b],
            &[t],
            &settings,
            &quick_trainer(),
            TestCalibration::WholeRecording,
        )
        .unwrap()
    };
    let (honest, scrambled) = (run(&test), run(&shuffled));
    assert_eq!(
        honest.model.to_json().unwrap(),
        scrambled.model.to_json().unwrap()
    );
    assert_eq!(honest.split.x_train, scrambled.split.x_train);
    assert_eq!(
        honest.report.training.epochs,
        scrambled.report.training.epochs
    );
    let predict = |r: &Recording| {
        honest
            .model
            .predict(&r.name, &r.emg, r.sample_rate_hz, None)
            .unwrap()
    };
    assert_eq!(predict(&test), predict(&shuffled));
    // The scores do see the force: a shuffled force is not predictable.
    let (r2, r2_shuffled) = (
        honest.report.pooled.r_squared,
        scrambled.report.pooled.r_squared,
    );
    assert!(r2 > 0.3 && r2_shuffled < 0.1, "{r2} vs {r2_shuffled}");
    // An EMG-only recording is predicted but has nothing to score.
    let mut emg_only = test.clone();
    emg_only.force_valid.fill(false);
    let p = predict(&emg_only);
    assert_eq!(p, predict(&test));
    assert!(score_prediction(&emg_only, &p, honest.model.settings())
        .unwrap()
        .is_none());
}

#[test]
fn recommended_pipeline_scores_a_left_out_subject() {
    // Two "subjects" of three recordings (01–03, 04–06; the grouping is
    // the documented assumption), full training: each fold trains on 3
    // recordings and scores the other 3.
    let recordings: Vec<Recording> = ["01", "02", "03", "04", "05", "06"]
        .iter()
        .map(|n| recording(n))
        .collect();
    let folds = leave_one_subject_out_scores(
        &recordings,
        3,
        &PipelineSettings::default(),
        &TrainerConfig::emg_force(),
        TestCalibration::WholeRecording,
    )
    .unwrap();
    assert_eq!(folds.len(), 2);
    for f in &folds {
        let m = f.report.pooled;
        println!("{}: R² {:.3}, MAE {:.3}", f.report.name, m.r_squared, m.mae);
        assert_eq!(f.report.recordings.len(), 3);
        assert_eq!(
            m.n_test,
            f.report
                .recordings
                .iter()
                .map(|r| r.metrics.n_test)
                .sum::<usize>()
        );
        assert!(
            m.r_squared > 0.4 && m.mae < 0.15,
            "{}: {m:?}",
            f.report.name
        );
    }
}
