//! `dexhand emg-force score`: trains on every recording of `--train` and
//! scores on every recording of `--test`, or, with `--loso`, leaves one
//! subject out over `--data` (consecutive groups of `--per-subject`
//! recordings, for the shared recordings an assumption of their README's
//! "three recordings per subject"). Test inputs come from each test
//! recording's EMG alone; its force is read only to score, normalised by
//! its own min–max. Prints a table per recording with each test set's
//! pooled row and a table per test set; `--steps` runs every improvement
//! step of `hand_nn::emg_force::improvement_steps` instead of the one
//! pipeline of the options and prints one row per step. `--export DIR`
//! writes the matrices of every split for `scripts/emg/sklearn_compare.py`.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_experiments::emg_protocols::{
    export_splits, folds_table, report_recordings_table, steps_table, ExportEntry, OursResult,
    ScoreEvaluation,
};
use hand_nn::emg_force::{
    improvement_steps, PipelineSettings, TestCalibration, TrainTestReport, TrainedAndScored,
};

use super::pipeline_args::PipelineArgs;
use super::{default_data_dir, load_data, trainer, QUICK_RECORDINGS};
use crate::error::{CliError, CliResult};

/// Arguments of `dexhand emg-force score`.
#[derive(Debug, Args)]
pub struct ScoreArgs {
    /// Training recordings A (a CSV or a folder).
    #[arg(long, requires = "test", conflicts_with = "loso")]
    pub train: Option<PathBuf>,
    /// Test recordings B (a CSV or a folder); only B's EMG makes its inputs.
    #[arg(long, requires = "train")]
    pub test: Option<PathBuf>,
    /// Leave one subject out over `--data` instead.
    #[arg(long)]
    pub loso: bool,
    /// Folder of `--loso`; default the shared recordings.
    #[arg(long, requires = "loso")]
    pub data: Option<PathBuf>,
    /// Consecutive recordings per subject in `--loso`.
    #[arg(long, default_value_t = 3)]
    pub per_subject: usize,
    /// The input pipeline and network size.
    #[command(flatten)]
    pub pipeline: PipelineArgs,
    /// Score every improvement step (ignores the pipeline options but `--hidden`).
    #[arg(long)]
    pub steps: bool,
    /// Normalise each test recording on its first T seconds only (a short
    /// calibration at the start of the session) instead of all of it.
    #[arg(long, value_name = "T")]
    pub calibration_s: Option<f64>,
    /// Print JSON instead of markdown.
    #[arg(long)]
    pub json: bool,
    /// Save the model trained on `--train` (not with `--loso` or `--steps`).
    #[arg(long, requires = "train", conflicts_with = "steps")]
    pub save: Option<PathBuf>,
    /// Write every split's matrices and our results for the scikit-learn comparison.
    #[arg(long)]
    pub export: Option<PathBuf>,
    /// The first 3 recordings, one per subject, at most 25 epochs.
    #[arg(long)]
    pub quick: bool,
}

/// The evaluation of the arguments: `--train`/`--test`, or `--loso` over
/// `--data` (the first recordings, one per subject, with `--quick`).
fn evaluation(args: &ScoreArgs) -> CliResult<ScoreEvaluation> {
    match (&args.train, &args.test) {
        (Some(a), Some(b)) => Ok(ScoreEvaluation::TrainTest {
            train: load_data("--train", a)?,
            test: load_data("--test", b)?,
            test_name: b.display().to_string(),
        }),
        _ if args.loso => {
            let dir = match &args.data {
                Some(d) => d.clone(),
                None => default_data_dir()?,
            };
            let mut recordings = load_data("--data", &dir)?;
            let mut per_subject = args.per_subject;
            if args.quick {
                recordings.truncate(QUICK_RECORDINGS);
                per_subject = 1;
            }
            Ok(ScoreEvaluation::LeaveOneSubjectOut {
                recordings,
                per_subject,
            })
        }
        _ => Err(CliError::argument(
            "--train/--test/--loso",
            "give --train A --test B, or --loso",
        )),
    }
}

/// Our result on one split for the export manifest.
fn ours(label: &str, r: &TrainTestReport) -> OursResult {
    OursResult {
        label: label.to_string(),
        test_mae: r.pooled.mae,
        test_r_squared: Some(r.pooled.r_squared),
        train_mae: r.training.train_mae,
        train_seconds: r.training.seconds,
        train_cpu_seconds: r.training.cpu_seconds.unwrap_or(f64::NAN),
        epochs: r.training.epochs,
        evaluations: r.training.evaluations,
    }
}

/// Runs the evaluation for the pipeline of the options (or every step) and
/// prints the tables or JSON.
pub fn run_score(args: &ScoreArgs, out: &mut dyn Write) -> CliResult<()> {
    let settings = args.pipeline.settings()?;
    let trainer = trainer(args.pipeline.hidden, args.quick);
    let evaluation = evaluation(args)?;
    let calibration = match args.calibration_s {
        Some(t) if !(t.is_finite() && t > 0.0) => {
            return Err(CliError::argument(
                "--calibration-s",
                format!("{t} s is not a positive time"),
            ))
        }
        Some(t) => TestCalibration::FirstSeconds(t),
        None => TestCalibration::WholeRecording,
    };
    let pipelines: Vec<(String, PipelineSettings)> = if args.steps {
        improvement_steps()
    } else {
        vec![(settings.label(), settings)]
    };
    let failed = |e: hand_nn::NnError| CliError::argument("--train/--test/--data", e.to_string());
    let mut runs: Vec<(String, PipelineSettings, Vec<TrainedAndScored>)> = Vec::new();
    for (label, s) in pipelines {
        let scored = evaluation.run(&s, &trainer, calibration).map_err(failed)?;
        runs.push((label, s, scored));
    }
    if let Some(dir) = &args.export {
        let entries: Vec<ExportEntry> = runs
            .iter()
            .enumerate()
            .flat_map(|(k, (label, _, scored))| {
                scored.iter().enumerate().map(move |(j, t)| ExportEntry {
                    tag: format!("step{}_set{}", k + 1, j + 1),
                    protocol: label.clone(),
                    split: &t.split,
                    ours: vec![ours("bfgs, early stop, ≤ 200 epochs", &t.report)],
                })
            })
            .collect();
        export_splits(dir, &entries).map_err(|e| CliError::Write {
            what: "scikit-learn comparison export".into(),
            path: dir.display().to_string(),
            source: e.into(),
        })?;
    }
    if let Some(path) = &args.save {
        if let Some(t) = runs.first().and_then(|r| r.2.first()) {
            t.model.save(path).map_err(|e| CliError::Write {
                what: "EMG force model".into(),
                path: path.display().to_string(),
                source: e.into(),
            })?;
        }
    }
    let steps: Vec<(String, Vec<TrainTestReport>)> = runs
        .iter()
        .map(|(label, _, scored)| {
            (
                label.clone(),
                scored.iter().map(|t| t.report.clone()).collect(),
            )
        })
        .collect();
    if args.json {
        let json: Vec<serde_json::Value> = runs
            .iter()
            .zip(&steps)
            .map(|((label, s, _), (_, reports))| {
                serde_json::json!({
                    "pipeline": label,
                    "settings": s.label(),
                    "test_sets": reports,
                })
            })
            .collect();
        crate::output::print_json(out, &json)?;
    } else {
        writeln!(out, "# EMG → grip force, {}\n", evaluation.title())?;
        if let TestCalibration::FirstSeconds(t) = calibration {
            writeln!(
                out,
                "Test inputs normalised on the first {t} s of each test recording.\n"
            )?;
        }
        let tables =
            |e: hand_nn::NnError| CliError::argument("--train/--test/--data", e.to_string());
        if args.steps {
            for (label, s, _) in &runs {
                writeln!(out, "- {label}: {}", s.label())?;
            }
            writeln!(out, "\n{}", steps_table(&steps).map_err(tables)?)?;
        } else {
            let (label, reports) = &steps[0];
            writeln!(out, "Pipeline: {label}\n")?;
            writeln!(out, "{}", report_recordings_table(reports))?;
            writeln!(out, "{}", folds_table(reports).map_err(tables)?)?;
        }
    }
    if let Some(path) = &args.save {
        if !args.json {
            writeln!(out, "saved model to {}", path.display())?;
        }
    }
    Ok(())
}
