//! `dexhand emg-force`: `evaluate --quick` prints every report table with
//! finite metrics; `train` writes a model that hand-nn loads back and that
//! reproduces the printed test metrics; a missing folder is named;
//! `train --synthetic` prints the per-grasp table and the hidden-size sweep
//! with sane values; `--plot` writes a decodable PNG with both curves;
//! `fit` saves a model that `predict` applies to a new recording (the
//! printed scores recomputed from the written CSV); `predict` refuses
//! malformed recordings and other model versions naming the line or file;
//! `score` gives the same model and predictions when the test force is
//! shuffled; `score --loso` prints its fold tables and one row per
//! improvement step.

use crate::common;

use crate::common::{dexhand, ok};
use std::path::{Path, PathBuf};

use hand_experiments::emg_protocols::{per_session_split, ProtocolConfig};
use hand_nn::emg::{load_recordings, LoadOptions};
use hand_nn::Metrics;

fn data_dir() -> PathBuf {
    dexhand_tests::shared_path("data/emg_grip_force/raw").expect("shared EMG recordings")
}

/// The numbers in the cells of the markdown rows of `text` that start with
/// `label` (e.g. `| 01 |`), `±` parts included.
fn row_numbers(text: &str, label: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter(|l| l.starts_with(label))
        .map(|l| {
            l.split(['|', '±'])
                .skip(2)
                .filter_map(|c| c.trim().parse::<f64>().ok())
                .collect()
        })
        .collect()
}

#[test]
fn quick_evaluation_prints_every_report_with_finite_metrics() {
    let dir = data_dir();
    let plot = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli-emg-evaluate.png");
    let _ = std::fs::remove_file(&plot);
    let text = ok(&[
        "emg-force",
        "evaluate",
        "--quick",
        "--data",
        dir.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
    ]);
    let (w, h, pixels) = decode_png(&plot);
    assert_eq!((w, h), (1600, 900));
    assert!(pixels.iter().filter(|p| **p == [214, 39, 40]).count() > 2_000);
    for heading in [
        "# EMG → grip force on 3 recordings",
        "## (a) per-session calibration (first 70 % → last 30 %), lag 0",
        "## (a) per-session calibration, lag searched on the training part",
        "## (b) leave-one-subject-out, remedies: none",
        "## (b) leave-one-subject-out, remedies: norm+align+lag",
        "## Summary (mean ± sd over recordings)",
        "## Hidden-size sweep, protocol (a), lag 0",
        "| recording | test windows | dropped windows | lag (rows) | rotation | accuracy % | MAE | RMSE | R² | train MAE |",
        "| protocol / remedies | recordings | accuracy % | MAE | RMSE | R² | train MAE |",
        "| hidden neurons | train MAE | test MAE | test accuracy % |",
    ] {
        assert!(text.contains(heading), "missing `{heading}` in\n{text}");
    }
    assert_eq!(text.matches("## (b) leave-one-subject-out").count(), 5);
    // (a) tables: recordings 01–03, each with 9 finite numbers; the MAE (7th)
    // and RMSE on normalised force lie in [0, 1] with MAE ≤ RMSE.
    let rows = row_numbers(&text, "| 01 |");
    assert_eq!(rows.len(), 2, "two (a) tables");
    for r in rows.iter().chain(&row_numbers(&text, "| 03 |")) {
        assert_eq!(r.len(), 9, "{r:?}");
        assert!(r.iter().all(|v| v.is_finite()));
        let (accuracy, mae, rmse) = (r[4], r[5], r[6]);
        assert!((0.0..=100.0).contains(&accuracy) && (0.0..=1.0).contains(&mae));
        assert!(mae <= rmse + 1e-12 && rmse <= 1.0, "{r:?}");
    }
    // The sweep has the four sizes, each with finite mean ± sd cells.
    for h in [5, 10, 15, 20] {
        let r = row_numbers(&text, &format!("| {h} |"));
        assert_eq!(r.len(), 1, "sweep row {h}");
        assert_eq!(r[0].len(), 6, "{:?}", r[0]);
        assert!(r[0].iter().all(|v| v.is_finite()));
    }
    assert!(!text.contains("NaN") && !text.contains("inf"));
}

#[test]
fn trained_model_loads_back_and_reproduces_the_printed_metrics() {
    let dir = data_dir();
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli-emg-model.json");
    let _ = std::fs::remove_file(&out);
    let text = ok(&[
        "emg-force",
        "train",
        "--quick",
        "--hidden",
        "6",
        "--data",
        dir.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(text.contains("32 → 6 sigmoid → 1"), "{text}");
    assert!(text.contains(&format!("saved model to {}", out.display())));
    let model = hand_nn::load_json(&out).expect("the saved model loads");
    assert_eq!((model.inputs(), model.outputs()), (32, 1));

    // Recompute the test part of recording 02 independently and check the
    // loaded model predicts finite values with the MAE the command printed.
    let recordings = load_recordings(&dir, &LoadOptions::default()).unwrap();
    let split = per_session_split(&recordings[1], &ProtocolConfig::default(), None).unwrap();
    let predicted = model.predict_batch(&split.x_test).unwrap();
    assert!(predicted.iter().all(|v| v.is_finite()));
    let m = Metrics::compute(split.y_test.as_slice(), predicted.as_slice()).unwrap();
    let printed = row_numbers(&text, "| 02 |");
    assert_eq!(printed.len(), 1, "{text}");
    assert_eq!(printed[0][0] as usize, m.n_test);
    assert!(
        (printed[0][2] - m.mae).abs() <= 5e-4,
        "{} vs {}",
        printed[0][2],
        m.mae
    );
    assert!((printed[0][4] - m.r_squared).abs() <= 5e-4);
}

#[test]
fn cross_session_training_holds_out_the_last_subject() {
    // No --data: the shared folder is found above the current directory.
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli-emg-model-b.json");
    let text = ok(&[
        "emg-force",
        "train",
        "--quick",
        "--protocol",
        "cross-session",
        "-o",
        out.to_str().unwrap(),
    ]);
    // --quick: 3 recordings, one per subject; the last (03) is held out.
    assert_eq!(row_numbers(&text, "| 03 |").len(), 1, "{text}");
    assert!(row_numbers(&text, "| 01 |").is_empty(), "{text}");
    assert!(hand_nn::load_json(&out).is_ok());
}

#[test]
fn missing_data_folder_and_bad_hidden_size_are_named() {
    let missing = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("no_emg_here");
    for command in ["train", "evaluate"] {
        let output = dexhand(&["emg-force", command, "--data", missing.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success());
        assert!(
            err.starts_with("error:") && !err.contains("panicked"),
            "{err}"
        );
        assert!(err.contains(missing.to_str().unwrap()), "{err}");
    }
    let output = dexhand(&["emg-force", "evaluate", "--hidden", "0", "--quick"]);
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(
        !output.status.success() && err.contains("--hidden"),
        "{err}"
    );
}

/// Width, height and RGB pixels of the PNG at `path`, decoded.
fn decode_png(path: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let file = std::fs::File::open(path).expect("the PNG exists");
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .expect("a valid PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("one frame");
    assert_eq!(info.color_type, png::ColorType::Rgb, "RGB pixels");
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let pixels = buf[..info.buffer_size()]
        .chunks_exact(3)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    (info.width, info.height, pixels)
}

#[test]
fn synthetic_training_reports_every_grasp_the_sweep_and_plots_the_prediction() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let (model, plot) = (
        dir.join("cli-emg-synth.json"),
        dir.join("cli-emg-synth.png"),
    );
    let _ = std::fs::remove_file(&plot);
    let text = ok(&[
        "emg-force",
        "train",
        "--synthetic",
        "--quick",
        "--seed",
        "1",
        "--plot",
        plot.to_str().unwrap(),
        "-o",
        model.to_str().unwrap(),
    ]);
    assert!(text.contains("| test grasp | test windows | accuracy % | MAE | RMSE | R² |"));
    // One row per grasp of the study: test windows, accuracy > 70 %
    // and a normalised MAE below 0.3 with seed 1 (the synthetic force is
    // learnable; a broken pipeline or trainer gives ≈ 50–60 %).
    for grasp in [
        "power grasp",
        "two-finger pinch",
        "three-finger pinch",
        "lateral pinch",
    ] {
        let rows = row_numbers(&text, &format!("| {grasp} |"));
        assert_eq!(rows.len(), 1, "row of {grasp} in\n{text}");
        let r = &rows[0];
        assert_eq!(r.len(), 5, "{r:?}");
        let (windows, accuracy, mae, rmse, r2) = (r[0], r[1], r[2], r[3], r[4]);
        assert!(windows >= 100.0, "{grasp}: {r:?}");
        assert!(accuracy > 70.0 && accuracy <= 100.0, "{grasp}: {r:?}");
        assert!(
            (0.0..0.3).contains(&mae) && mae <= rmse + 1e-3,
            "{grasp}: {r:?}"
        );
        // Accuracy is 100 (1 − MAE / range) with range 1 (normalised force).
        assert!(
            (accuracy - 100.0 * (1.0 - mae)).abs() < 0.1,
            "{grasp}: {r:?}"
        );
        assert!(r2 > 0.3, "{grasp}: {r:?}");
    }
    // The sweep: sizes 5/10/15/20, train and test MAE and accuracy as mean ± sd.
    assert!(text.contains("| hidden neurons | train MAE | test MAE | test accuracy % |"));
    for h in [5, 10, 15, 20] {
        let r = row_numbers(&text, &format!("| {h} |"));
        assert_eq!(r.len(), 1, "sweep row {h} in\n{text}");
        let r = &r[0];
        assert_eq!(r.len(), 6, "{r:?}");
        let (train_mae, test_mae, accuracy) = (r[0], r[2], r[4]);
        assert!((0.0..0.3).contains(&train_mae) && (0.0..0.3).contains(&test_mae));
        assert!(accuracy > 70.0, "{r:?}");
    }
    let loaded = hand_nn::load_json(&model).expect("the saved model loads");
    assert_eq!((loaded.inputs(), loaded.outputs()), (32, 1));

    // The PNG: the documented size, a white background, and the black
    // (measured) and red (predicted) curves drawn.
    assert!(text.contains(&format!("wrote plot {}", plot.display())));
    let (w, h, pixels) = decode_png(&plot);
    assert_eq!((w, h), (1600, 900));
    let count = |c: [u8; 3]| pixels.iter().filter(|p| **p == c).count();
    let white = count([255, 255, 255]);
    assert!(white > pixels.len() / 2, "{white} white pixels");
    assert!(count([214, 39, 40]) > 2_000, "predicted curves");
    assert!(count([0, 0, 0]) > 2_000, "measured curves and text");
    let mut colours: Vec<[u8; 3]> = pixels.clone();
    colours.sort_unstable();
    colours.dedup();
    assert!(colours.len() > 50, "{} distinct colours", colours.len());
}

#[test]
fn recording_training_plots_measured_and_predicted_force() {
    let dir = data_dir();
    let tmp = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let plot = tmp.join("cli-emg-real.png");
    let _ = std::fs::remove_file(&plot);
    ok(&[
        "emg-force",
        "train",
        "--quick",
        "--data",
        dir.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
        "-o",
        tmp.join("cli-emg-real.json").to_str().unwrap(),
    ]);
    let (w, h, pixels) = decode_png(&plot);
    assert_eq!((w, h), (1600, 900));
    assert!(pixels.iter().filter(|p| **p == [214, 39, 40]).count() > 2_000);
}

#[test]
fn bad_synthetic_settings_and_unwritable_plot_are_named() {
    let output = dexhand(&[
        "emg-force",
        "train",
        "--synthetic",
        "--duration",
        "0",
        "--quick",
    ]);
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(
        !output.status.success() && err.contains("--duration"),
        "{err}"
    );
    let tmp = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let nowhere = tmp.join("no_such_dir").join("p.png");
    let output = dexhand(&[
        "emg-force",
        "train",
        "--synthetic",
        "--quick",
        "--plot",
        nowhere.to_str().unwrap(),
        "-o",
        tmp.join("cli-emg-unwritable.json").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(
        !output.status.success() && err.contains(nowhere.to_str().unwrap()),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

/// The shared recording `NN.csv`.
fn shared_csv(name: &str) -> PathBuf {
    data_dir().join(format!("{name}.csv"))
}

/// Fits a quick model on recording 01 into `dir/m.json`.
fn quick_model(dir: &Path) -> PathBuf {
    let model = dir.join("m.json");
    let text = ok(&[
        "emg-force",
        "fit",
        "--quick",
        "--data",
        shared_csv("01").to_str().unwrap(),
        "-o",
        model.to_str().unwrap(),
    ]);
    assert!(text.contains("fitted on 1 recordings"), "{text}");
    model
}

/// Runs `predict --model MODEL --data DATA --out OUT EXTRA…`; returns its output.
fn predict(model: &Path, data: &Path, out: &Path, extra: &[&str]) -> String {
    let mut args = vec![
        "emg-force",
        "predict",
        "--model",
        model.to_str().unwrap(),
        "--data",
        data.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    ok(&args)
}

/// The `force_predicted` column of a prediction CSV.
fn predicted_column(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(3).unwrap().to_string())
        .collect()
}

#[test]
fn fitted_model_predicts_new_recordings_window_by_window_and_scores_them() {
    let dir = common::scratch("fit_predict");
    let model = quick_model(&dir);
    let (pred, plot) = (dir.join("pred.csv"), dir.join("pred.png"));
    let data = shared_csv("02");
    let text = predict(&model, &data, &pred, &["--plot", plot.to_str().unwrap()]);
    // One row per window: (N − 80)/20 + 1 windows of the N data rows.
    let rows = std::fs::read_to_string(&data).unwrap().lines().count() - 1;
    let windows = (rows - 80) / 20 + 1;
    let csv = std::fs::read_to_string(&pred).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("recording,window,t_s,force_predicted,force_measured")
    );
    let cells: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(cells.len(), windows);
    assert!(text.contains(&format!("predicted {windows} windows of 1 recordings")));
    let t: Vec<f64> = cells.iter().map(|c| c[2].parse().unwrap()).collect();
    assert!(
        t.windows(2).all(|w| (w[1] - w[0] - 0.1).abs() < 1e-9),
        "hop 100 ms"
    );
    // The printed MAE and R² of recording 02, recomputed from the CSV.
    let scored: Vec<(f64, f64)> = cells
        .iter()
        .filter(|c| !c[4].is_empty())
        .map(|c| (c[3].parse().unwrap(), c[4].parse().unwrap()))
        .collect();
    assert!(scored.len() > windows / 2, "{} of {windows}", scored.len());
    let n = scored.len() as f64;
    let mae = scored.iter().map(|(p, m)| (p - m).abs()).sum::<f64>() / n;
    let mean = scored.iter().map(|(_, m)| m).sum::<f64>() / n;
    let ss_res: f64 = scored.iter().map(|(p, m)| (p - m).powi(2)).sum();
    let ss_tot: f64 = scored.iter().map(|(_, m)| (m - mean).powi(2)).sum();
    let row = &row_numbers(&text, &format!("| {} | 02 |", data.display()))[0];
    // recording 02, windows, rotation, accuracy %, MAE, RMSE, R²
    assert_eq!(row[1] as usize, scored.len());
    assert!((row[4] - mae).abs() < 6e-4, "{row:?} vs MAE {mae}");
    assert!((row[6] - (1.0 - ss_res / ss_tot)).abs() < 6e-4, "{row:?}");
    assert!(text.contains("| **pooled** |"), "{text}");
    let (w, h, pixels) = decode_png(&plot);
    assert_eq!((w, h), (1600, 900));
    assert!(pixels.iter().filter(|p| **p == [214, 39, 40]).count() > 2_000);
    // The recording itself as calibration recording is the default normalisation.
    let calibrated = dir.join("calibrated.csv");
    predict(
        &model,
        &data,
        &calibrated,
        &["--calibration", data.to_str().unwrap()],
    );
    assert_eq!(predicted_column(&calibrated), predicted_column(&pred));
}

#[test]
fn predict_refuses_malformed_recordings_and_other_model_versions_naming_them() {
    let dir = common::scratch("predict_bad");
    let model = quick_model(&dir);
    let good = "Fz,emg0,emg1,emg2,emg3,emg4,emg5,emg6,emg7\n01000,1,2,3,4,5,6,7,8\n";
    for (name, text, names) in [
        (
            "seven.csv",
            "Fz,emg0,emg1,emg2,emg3,emg4,emg5,emg6\n01000,1,2,3,4,5,6,7\n".to_string(),
            vec!["seven.csv", "line 1", "header"],
        ),
        (
            "short.csv",
            format!("{good}01000,1,2,3,4,5,6,7\n"),
            vec!["short.csv", "line 3", "8 fields, expected 9"],
        ),
        (
            "text.csv",
            format!("{good}01000,1,2,3,4,5,6,7,8\n01000,1,2,x,4,5,6,7,8\n"),
            vec!["text.csv", "line 4", "emg2 = \"x\""],
        ),
        (
            "force.csv",
            "Fz,emg0,emg1,emg2,emg3,emg4,emg5,emg6,emg7\n1.5e3,1,2,3,4,5,6,7,8\n".to_string(),
            vec!["force.csv", "line 2", "Fz = \"1.5e3\""],
        ),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let args = [
            "emg-force",
            "predict",
            "--model",
            model.to_str().unwrap(),
            "--data",
            path.to_str().unwrap(),
        ];
        common::fails(&args, &names);
    }
    let newer = dir.join("v2.json");
    let text = std::fs::read_to_string(&model).unwrap();
    std::fs::write(&newer, text.replacen("\"version\": 1", "\"version\": 2", 1)).unwrap();
    common::fails(
        &[
            "emg-force",
            "predict",
            "--model",
            newer.to_str().unwrap(),
            "--data",
            shared_csv("02").to_str().unwrap(),
        ],
        &["v2.json", "version 2 is not supported"],
    );
}

#[test]
fn score_reads_the_test_force_only_to_score() {
    let dir = common::scratch("score_shuffled");
    // B = recording 04; B' = 04 with its Fz column permuted (row t takes
    // the Fz of row (7919 t + 13) mod N), EMG untouched.
    let text = std::fs::read_to_string(shared_csv("04")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let rows: Vec<&str> = lines.collect();
    let n = rows.len();
    let mut shuffled = format!("{header}\n");
    for (t, row) in rows.iter().enumerate() {
        let fz = rows[(7919 * t + 13) % n].split(',').next().unwrap();
        let emg = row.split_once(',').unwrap().1;
        shuffled.push_str(&format!("{fz},{emg}\n"));
    }
    let (b, b_shuffled) = (dir.join("B"), dir.join("B_shuffled"));
    for d in [&b, &b_shuffled] {
        std::fs::create_dir_all(d).unwrap();
    }
    std::fs::copy(shared_csv("04"), b.join("04.csv")).unwrap();
    std::fs::write(b_shuffled.join("04.csv"), shuffled).unwrap();
    let train = shared_csv("01");
    let score = |test: &PathBuf, model: &PathBuf| -> serde_json::Value {
        let text = ok(&[
            "emg-force",
            "score",
            "--quick",
            "--json",
            "--train",
            train.to_str().unwrap(),
            "--test",
            test.to_str().unwrap(),
            "--save",
            model.to_str().unwrap(),
        ]);
        serde_json::from_str(&text).unwrap()
    };
    let (m, m_shuffled) = (dir.join("m.json"), dir.join("m_shuffled.json"));
    let (honest, scrambled) = (score(&b, &m), score(&b_shuffled, &m_shuffled));
    assert_eq!(
        std::fs::read(&m).unwrap(),
        std::fs::read(&m_shuffled).unwrap(),
        "the trained model depends on B's force"
    );
    let training = |v: &serde_json::Value| {
        let mut t = v[0]["test_sets"][0]["training"].clone();
        t["seconds"] = serde_json::Value::Null;
        t["cpu_seconds"] = serde_json::Value::Null;
        t
    };
    assert_eq!(training(&honest), training(&scrambled));
    let r2 = |v: &serde_json::Value| {
        v[0]["test_sets"][0]["pooled"]["r_squared"]
            .as_f64()
            .unwrap()
    };
    assert!(
        r2(&honest) > 0.2 && r2(&scrambled) < 0.1,
        "{} {}",
        r2(&honest),
        r2(&scrambled)
    );
    // The predictions of B and B' are the same, window by window.
    let predicted = |data: &PathBuf, out: &str| {
        let out = dir.join(out);
        predict(&m, data, &out, &[]);
        predicted_column(&out)
    };
    assert_eq!(
        predicted(&b, "b.csv"),
        predicted(&b_shuffled, "b_shuffled.csv")
    );
}

#[test]
fn leave_one_subject_out_prints_folds_and_every_improvement_step() {
    let dir = data_dir();
    let data = dir.to_str().unwrap();
    let text = ok(&["emg-force", "score", "--loso", "--quick", "--data", data]);
    assert!(text.contains("leave one subject out over 3 recordings (1 per subject)"));
    for fold in ["subject 1 (01)", "subject 2 (02)", "subject 3 (03)"] {
        let pooled = row_numbers(&text, &format!("| {fold} | **pooled** |"));
        assert_eq!(pooled.len(), 1, "{fold}\n{text}");
        let fold_row = &row_numbers(&text, &format!("| {fold} | 1 |"))[0];
        // recordings, windows, lag, train windows, epochs, CPU s, 4 metrics
        assert_eq!(fold_row.len(), 10, "{fold_row:?}");
        assert!(fold_row[4] <= 25.0, "quick: ≤ 25 epochs");
        assert_eq!(fold_row[9], pooled[0][4], "same R² in both tables");
    }
    assert!(text.contains("| **all** | 3 |"), "{text}");
    let steps = ok(&[
        "emg-force",
        "score",
        "--loso",
        "--quick",
        "--steps",
        "--data",
        data,
    ]);
    for k in 1..=6 {
        let row = row_numbers(&steps, &format!("| {k} "));
        assert_eq!(row.len(), 1, "step {k}\n{steps}");
    }
    assert!(steps.contains("| min R² | max MAE | all R² | all MAE | train CPU s |"));
    common::fails(
        &["emg-force", "score", "--quick"],
        &["--train/--test/--loso"],
    );
    common::fails(
        &["emg-force", "score", "--loso", "--features", "rms,foo"],
        &["--features", "foo"],
    );
}

#[test]
fn train_features_fits_a_table_and_saves_the_seeded_trainers_network() {
    use common::{fails, scratch};
    let dir = scratch("train-features");
    // y = 2 x0 − x1 + 0.5 on a 12 × 12 grid; a header line, then the rows.
    let mut table = String::from("x0,x1,y\n");
    let mut rows = Vec::new();
    for i in 0..12 {
        for j in 0..12 {
            let (a, b) = (i as f64 / 11.0, j as f64 / 11.0);
            rows.push((a, b));
            table.push_str(&format!("{a:?},{b:?},{:?}\n", 2.0 * a - b + 0.5));
        }
    }
    let csv = dir.join("features.csv");
    std::fs::write(&csv, table).unwrap();
    let out = dir.join("net.json");
    let text = ok(&[
        "emg-force",
        "train-features",
        csv.to_str().unwrap(),
        "--seed",
        "4",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(
        text.contains("trained 2 → 10 sigmoid → 1 on 122 samples (22 validation), seed 4"),
        "{text}"
    );
    let network = hand_nn::load_json(&out).unwrap();
    assert_eq!(network.metadata().seed, 4);
    // Early stopping (max_fail 20 on 22 validation rows) ends it after ~90
    // epochs: a coarse fit of the range-3 map (mean error 0.064 measured).
    let mean = rows
        .iter()
        .map(|&(a, b)| (network.predict(&[a, b]).unwrap()[0] - (2.0 * a - b + 0.5)).abs())
        .sum::<f64>()
        / rows.len() as f64;
    assert!(mean < 0.15, "{mean}");
    // The same trainer, seed and rows in hand-nn give the same network.
    let mut config = ProtocolConfig::default().trainer;
    config.seed = 4;
    let x = nalgebra::DMatrix::from_fn(rows.len(), 2, |i, j| [rows[i].0, rows[i].1][j]);
    let y = nalgebra::DMatrix::from_fn(rows.len(), 1, |i, _| 2.0 * rows[i].0 - rows[i].1 + 0.5);
    let (expected, _) = hand_nn::train(&config, &x, &y).unwrap();
    assert_eq!(network, expected);
    fails(
        &[
            "emg-force",
            "train-features",
            csv.to_str().unwrap(),
            "--targets",
            "3",
        ],
        &["--targets", "3 target columns"],
    );
    std::fs::write(dir.join("bad.csv"), "x,y\n1,2\n3\n").unwrap();
    fails(
        &[
            "emg-force",
            "train-features",
            dir.join("bad.csv").to_str().unwrap(),
        ],
        &["features table", "line 3: 1 columns, the first row has 2"],
    );
}
