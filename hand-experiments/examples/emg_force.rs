//! EMG → grip-force experiments on a folder of recordings in the layout of
//! `shared/data/emg_grip_force/raw/NN.csv`, printing markdown tables.
//!
//! ```text
//! cargo run --release -p hand-experiments --example emg_force -- report [DATA_DIR]
//! cargo run --release -p hand-experiments --example emg_force -- export OUT_DIR [DATA_DIR]
//! cargo run --release -p hand-experiments --example emg_force -- profile [DATA_DIR]
//! ```
//!
//! `report` runs protocol (a) (per-session calibration, with and without a
//! lag search), protocol (b) (leave-one-subject-out, 3 consecutive files per
//! subject — an assumption, the data set does not say which files belong to
//! which subject — with and without the remedies) and the hidden-size sweep 5/10/15/20.
//! `profile` trains every protocol (b) fold with each trainer variant of
//! `export` and prints epochs, evaluations per epoch and time per evaluation.
//! `export` writes the exact matrices of protocol (a) (every recording) and
//! protocol (b) (every fold, per-session normalisation) with our test MAE,
//! training time, epochs and evaluations for three trainer variants, for `scripts/emg/sklearn_compare.py`.

use std::path::PathBuf;
use std::process::ExitCode;

use hand_experiments::emg_protocols::{
    cross_session, cross_session_split, cross_session_table, export_splits, fit_and_score,
    hidden_size_sweep, per_fold_table, per_session, per_session_split, per_session_table,
    summary_table, sweep_table, ExportEntry, OursResult, ProtocolConfig, RecordingResult, Remedies,
};
use hand_nn::emg::{leave_one_subject_out, load_recordings, LoadOptions, Recording, Split};
use hand_nn::{thread_cpu_seconds, train, Optimiser, TrainerConfig, ValidationSplit};
use nalgebra::DMatrix;
use std::time::Instant;

/// Candidate EMG → force delays, rows (0–400 ms at 200 Hz).
const LAGS: [usize; 6] = [0, 10, 20, 40, 60, 80];

fn default_data_dir() -> PathBuf {
    std::env::var_os("DEXHAND_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared")))
        .join("data/emg_grip_force/raw")
}

fn load(dir: Option<&String>) -> hand_nn::Result<Vec<Recording>> {
    let dir = dir.map(PathBuf::from).unwrap_or_else(default_data_dir);
    eprintln!("loading recordings from {}", dir.display());
    load_recordings(dir, &LoadOptions::default())
}

fn remedy_sets() -> Vec<Remedies> {
    vec![
        Remedies::default(),
        Remedies {
            per_session_normalisation: true,
            ..Remedies::default()
        },
        Remedies {
            per_session_normalisation: true,
            channel_alignment: true,
            ..Remedies::default()
        },
        Remedies {
            per_session_normalisation: true,
            lag_candidates: Some(LAGS.to_vec()),
            ..Remedies::default()
        },
        Remedies {
            per_session_normalisation: true,
            channel_alignment: true,
            lag_candidates: Some(LAGS.to_vec()),
        },
    ]
}

fn report(data: Option<&String>) -> hand_nn::Result<()> {
    let recordings = load(data)?;
    let config = ProtocolConfig::default();
    println!("# EMG → grip force on {} recordings\n", recordings.len());
    println!(
        "Features: {} rows window, {} rows hop, ≥ {:.0} % measured force per window. \
         Network: 10 sigmoid hidden, BFGS ≤ {} epochs, line search β {}, validation split {:?}, max_fail {}. \
         Errors on force normalised per recording.\n",
        config.features.emg.window,
        config.features.emg.hop,
        100.0 * config.features.min_measured_fraction,
        config.trainer.options.stop.max_epochs,
        config.trainer.options.line_search.beta,
        config.trainer.split,
        config.trainer.options.stop.max_fail,
    );
    let a = per_session(&recordings, &config, None)?;
    println!("## (a) per-session calibration (first 70 % → last 30 %), lag 0\n");
    println!("{}", per_session_table(&a));
    let a_lag = per_session(&recordings, &config, Some(&LAGS))?;
    println!("## (a) per-session calibration, lag searched on the training part\n");
    println!("{}", per_session_table(&a_lag));

    let folds = leave_one_subject_out(&recordings, 3)?;
    let mut b_reports = Vec::new();
    for remedies in remedy_sets() {
        let b = cross_session(&recordings, &folds, &remedies, &config)?;
        println!(
            "## (b) leave-one-subject-out, remedies: {}\n",
            remedies.label()
        );
        println!("{}", cross_session_table(&b));
        println!("By subject (mean ± sd over its recordings):\n");
        println!("{}", per_fold_table(&b));
        b_reports.push(b);
    }
    println!("## Summary (mean ± sd over recordings)\n");
    let mut rows: Vec<(String, Vec<&RecordingResult>)> = vec![
        ("(a) per-session, lag 0".into(), a.results.iter().collect()),
        (
            "(a) per-session, lag searched".into(),
            a_lag.results.iter().collect(),
        ),
    ];
    for b in &b_reports {
        rows.push((format!("(b) LOSO, {}", b.remedies), b.results().collect()));
    }
    println!("{}", summary_table("protocol / remedies", rows));

    println!("## Hidden-size sweep, protocol (a), lag 0\n");
    let sweep = hidden_size_sweep(&recordings, &[5, 10, 15, 20], &config)?;
    println!("{}", sweep_table(&sweep));
    Ok(())
}

/// The trainer variants compared with scikit-learn: MATLAB's
/// `trainbfg`/`srchbac` settings (line search β = 0.1, early stopping,
/// ≤ 500 epochs, max_fail 20); the protocols' default (β = 0.9, early
/// stopping, ≤ 200 epochs: [`ProtocolConfig::default`]); and scikit-learn's
/// budget without a validation split (all rows train, ≤ 200 epochs) with
/// dense BFGS at β 0.1 and 0.9 and with L-BFGS(10) at β 0.1.
fn trainer_variants(config: &ProtocolConfig) -> Vec<(String, TrainerConfig)> {
    let with = |beta: f64, epochs: usize, split: Option<ValidationSplit>| {
        let mut t = config.trainer.clone();
        t.options.line_search.beta = beta;
        t.options.stop.max_epochs = epochs;
        if let Some(s) = split {
            t.split = s;
        }
        t
    };
    let mut lbfgs = with(0.1, 200, Some(ValidationSplit::None));
    lbfgs.optimiser = Optimiser::Lbfgs { memory: 10 };
    vec![
        (
            "bfgs β 0.1 (srchbac), early stop, ≤ 500 epochs".into(),
            with(0.1, 500, None),
        ),
        (
            "bfgs β 0.9, early stop, ≤ 200 epochs (default)".into(),
            config.trainer.clone(),
        ),
        (
            "bfgs β 0.1, all rows, ≤ 200 epochs".into(),
            with(0.1, 200, Some(ValidationSplit::None)),
        ),
        (
            "bfgs β 0.9, all rows, ≤ 200 epochs".into(),
            with(0.9, 200, Some(ValidationSplit::None)),
        ),
        ("lbfgs(10) β 0.1, all rows, ≤ 200 epochs".into(), lbfgs),
    ]
}

fn export(out: &String, data: Option<&String>) -> hand_nn::Result<()> {
    let recordings = load(data)?;
    let config = ProtocolConfig::default();
    let variants = trainer_variants(&config);
    let mut splits: Vec<(String, String, Split)> = Vec::new();
    for r in &recordings {
        let split = per_session_split(r, &config, None)?;
        splits.push((format!("a_{}", r.name), "a".into(), split));
    }
    let remedies = Remedies {
        per_session_normalisation: true,
        ..Remedies::default()
    };
    for (k, fold) in leave_one_subject_out(&recordings, 3)?.iter().enumerate() {
        let split = cross_session_split(&recordings, fold, &remedies, &config)?;
        splits.push((
            format!("b_fold{}", k + 1),
            format!("b ({})", remedies.label()),
            split,
        ));
    }
    let mut entries = Vec::new();
    for (tag, protocol, split) in &splits {
        let ours = variants
            .iter()
            .map(|(label, trainer)| Ok(OursResult::new(label, &fit_and_score(split, trainer)?)))
            .collect::<hand_nn::Result<Vec<_>>>()?;
        eprintln!(
            "{tag}: {:?}",
            ours.iter().map(|o| o.test_mae).collect::<Vec<_>>()
        );
        entries.push(ExportEntry {
            tag: tag.clone(),
            protocol: protocol.clone(),
            split,
            ours,
        });
    }
    let manifest = export_splits(out, &entries)?;
    println!("wrote {} splits and splits.json to {out}", manifest.len());
    Ok(())
}

/// Per fold of protocol (b) (the exported splits) and trainer variant:
/// epochs, evaluations, how many epochs took 1, 2, 3 or more evaluations,
/// seconds, time per evaluation and test MAE, to see where the training
/// time goes.
fn profile(data: Option<&String>) -> hand_nn::Result<()> {
    let recordings = load(data)?;
    let config = ProtocolConfig::default();
    let remedies = Remedies {
        per_session_normalisation: true,
        ..Remedies::default()
    };
    println!(
        "| split | train rows | variant | epochs | evaluations | epochs with 1/2/3/≥4 evaluations | wall s | CPU s | CPU ms/evaluation | test MAE |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (k, fold) in leave_one_subject_out(&recordings, 3)?.iter().enumerate() {
        let split = cross_session_split(&recordings, fold, &remedies, &config)?;
        for (label, trainer) in trainer_variants(&config) {
            let t = DMatrix::from_column_slice(split.y_train.len(), 1, split.y_train.as_slice());
            let cpu_start = thread_cpu_seconds();
            let start = Instant::now();
            let (model, record) = train(&trainer, &split.x_train, &t)?;
            let seconds = start.elapsed().as_secs_f64();
            let cpu = cpu_start
                .zip(thread_cpu_seconds())
                .map_or(f64::NAN, |(a, b)| b - a);
            let pred = model.predict_batch(&split.x_test)?;
            let mae = hand_nn::mae(split.y_test.as_slice(), pred.as_slice())?;
            let mut hist = [0usize; 4];
            for &e in &record.epoch_evaluations[1..] {
                hist[e.clamp(1, 4) - 1] += 1;
            }
            println!(
                "| b_fold{} | {} | {label} | {} | {} | {}/{}/{}/{} | {seconds:.3} | {cpu:.3} | {:.3} | {mae:.4} |",
                k + 1,
                split.x_train.nrows(),
                record.epochs,
                record.evaluations,
                hist[0],
                hist[1],
                hist[2],
                hist[3],
                1e3 * cpu / record.evaluations.max(1) as f64,
            );
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        None | Some("report") => report(args.get(1)),
        Some("profile") => profile(args.get(1)),
        Some("export") => match args.get(1) {
            Some(out) => export(out, args.get(2)),
            None => {
                eprintln!("usage: emg_force export OUT_DIR [DATA_DIR]");
                return ExitCode::FAILURE;
            }
        },
        Some(other) => {
            eprintln!(
                "unknown command {other:?}; use `report [DATA_DIR]` or `export OUT_DIR [DATA_DIR]`"
            );
            return ExitCode::FAILURE;
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
