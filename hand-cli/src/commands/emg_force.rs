//! `dexhand emg-force train|evaluate`: EMG → grip-force estimation on a
//! folder of recordings (`NN.csv`, the layout of
//! `shared/data/emg_grip_force/raw`), thin wrappers over
//! `hand_nn::experiments`.
//!
//! * `evaluate` prints the reports of the `emg_force` example of hand-nn:
//!   protocol (a) per-session calibration (first 70 % of each recording's
//!   windows train, last 30 % test) with lag 0 and with a searched lag,
//!   protocol (b) leave-one-subject-out (subjects taken as consecutive
//!   triples of files, 01–03, 04–06, …: an assumption, the data set states
//!   three recordings per subject but not which) with and without the
//!   remedies, a
//!   summary, and the hidden-size sweep 5/10/15/20 (protocol (a)).
//! * `train` fits ONE network and saves it (JSON with its scalers,
//!   `hand_nn::save_json`). With `--protocol per-session` (default) it
//!   trains on the pooled first 70 % of every recording (features min–max
//!   scaled per recording on that 70 %, force normalised per recording) and
//!   scores each recording's last 30 %; with `--protocol cross-session` it
//!   trains on every subject but the last (features normalised per session)
//!   and scores the held-out subject's recordings. The saved network maps
//!   those scaled features to normalised force.
//!
//! `train --synthetic` uses no recordings: it generates one session per
//! grasp of the source study (power grasp, two-finger pinch, three-finger
//! pinch, lateral pinch) with seed `--seed` for training and one with seed
//! `--seed + 1` for testing (`hand_nn::emg::synthetic`), trains one network
//! on the four training sessions, prints accuracy % and MAE per grasp and
//! the hidden-size sweep 5/10/15/20 (train and test MAE), and saves the
//! network.
//!
//! `train --plot FILE.png` draws the measured and predicted force of the
//! test windows (up to four test recordings or grasps as time series, all
//! of them as a scatter); `evaluate --plot FILE.png` the same for the
//! protocol (a) networks of the first four recordings.
//!
//! `--quick` keeps tests fast: the first 3 recordings, one recording per
//! "subject" in (b), at most 25 training epochs (with `--synthetic`:
//! sessions of [`QUICK_SYNTHETIC_S`] s).

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, Subcommand, ValueEnum};
use hand_nn::emg::{load_recordings, LoadOptions, Recording};
use hand_nn::experiments::{
    cross_session, cross_session_split, cross_session_table, hidden_size_sweep,
    leave_one_subject_out, per_fold_table, per_session, per_session_split, per_session_table,
    summary_table, sweep_table, synthetic_grasp_split, synthetic_hidden_size_sweep, Metrics,
    ProtocolConfig, RecordingResult, Remedies, Split,
};
use hand_nn::SyntheticConfig;
use hand_nn::{train, NnError};
use nalgebra::{DMatrix, DVector};

use crate::error::{CliError, CliResult};
use crate::plot::{plot_force_prediction, ForceSeries};

/// The shared recordings, relative to a folder beside the checkout.
pub const SHARED_DATA: &str = "shared/data/emg_grip_force/raw";

/// Candidate EMG → force delays in rows (0–400 ms at 200 Hz), as in the example.
pub const LAGS: [usize; 6] = [0, 10, 20, 40, 60, 80];

/// Recordings used by `--quick`.
pub const QUICK_RECORDINGS: usize = 3;

/// Maximum training epochs with `--quick`.
pub const QUICK_EPOCHS: usize = 25;

/// Session length of `train --synthetic --quick`, s.
pub const QUICK_SYNTHETIC_S: f64 = 12.0;

/// Hidden-layer sizes of the sweep.
pub const SWEEP_SIZES: [usize; 4] = [5, 10, 15, 20];

/// Arguments of `dexhand emg-force`.
#[derive(Debug, Args)]
pub struct EmgForceArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: EmgForceCommand,
}

/// Subcommands of `dexhand emg-force`.
#[derive(Debug, Subcommand)]
pub enum EmgForceCommand {
    /// Train one network (protocol (a) or (b)), score it and save it as JSON.
    Train(TrainArgs),
    /// Print the protocol (a) and (b) reports and the hidden-size sweep.
    Evaluate(EvaluateArgs),
}

/// Which evaluation protocol.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Protocol {
    /// (a) per-session calibration: first 70 % trains, last 30 % tests.
    PerSession,
    /// (b) leave-one-subject-out.
    CrossSession,
}

/// Options shared by `train` and `evaluate`.
#[derive(Debug, Args)]
pub struct DataArgs {
    /// Folder of NN.csv recordings; default `shared/data/emg_grip_force/raw`
    /// in the first ancestor of the current directory or of the executable
    /// that has it.
    #[arg(long)]
    pub data: Option<PathBuf>,
    /// Sigmoid neurons of the hidden layer.
    #[arg(long, default_value_t = 10)]
    pub hidden: usize,
    /// Few recordings and epochs (for tests and a first look).
    #[arg(long)]
    pub quick: bool,
}

/// Arguments of `dexhand emg-force train`.
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// Data, hidden size, quick mode.
    #[command(flatten)]
    pub data: DataArgs,
    /// Protocol whose training set is used.
    #[arg(long, value_enum, default_value_t = Protocol::PerSession)]
    pub protocol: Protocol,
    /// Output model file (JSON).
    #[arg(short, long, default_value = "emg_force_model.json")]
    pub out: PathBuf,
    /// Also draw measured vs predicted test force into this PNG.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Train on generated sessions of the four grasps instead of recordings
    /// (`--data` and `--protocol` are then ignored).
    #[arg(long)]
    pub synthetic: bool,
    /// Seed of the synthetic training sessions (the test sessions use seed + 1).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Length of each synthetic session, s.
    #[arg(long, default_value_t = 37.0)]
    pub duration: f64,
}

/// Arguments of `dexhand emg-force evaluate`.
#[derive(Debug, Args)]
pub struct EvaluateArgs {
    /// Data, hidden size, quick mode.
    #[command(flatten)]
    pub data: DataArgs,
    /// Only this protocol (both, and the sweep, when absent; the sweep
    /// belongs to per-session).
    #[arg(long, value_enum)]
    pub protocol: Option<Protocol>,
    /// Also draw measured vs predicted test force of protocol (a) for the
    /// first four recordings into this PNG.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Runs `dexhand emg-force …`.
pub fn run(args: &EmgForceArgs, out: &mut dyn Write) -> CliResult<()> {
    match &args.command {
        EmgForceCommand::Train(a) => run_train(a, out),
        EmgForceCommand::Evaluate(a) => run_evaluate(a, out),
    }
}

/// The default data folder: `ancestor/shared/data/emg_grip_force/raw` for
/// the first ancestor of the current directory, then of the executable,
/// where it exists.
pub fn default_data_dir() -> CliResult<PathBuf> {
    let mut starts = Vec::new();
    if let Ok(dir) = std::env::current_dir() {
        starts.push(dir);
    }
    if let Ok(exe) = std::env::current_exe() {
        starts.push(exe);
    }
    starts
        .iter()
        .flat_map(|s| s.ancestors())
        .map(|a| a.join(SHARED_DATA))
        .find(|p| p.is_dir())
        .ok_or_else(|| {
            CliError::argument(
                "--data",
                format!(
                    "no {SHARED_DATA} found above {}; give the folder with --data",
                    starts
                        .iter()
                        .map(|s| s.display().to_string())
                        .collect::<Vec<_>>()
                        .join(" or ")
                ),
            )
        })
}

/// The recordings and the settings: [`ProtocolConfig::default`] with
/// `hidden` neurons; with `quick`, the first [`QUICK_RECORDINGS`] recordings
/// and at most [`QUICK_EPOCHS`] epochs. Also returns the folder and the
/// recordings per subject of protocol (b) (3, or 1 with `quick`).
pub fn prepare(args: &DataArgs) -> CliResult<(PathBuf, Vec<Recording>, ProtocolConfig, usize)> {
    if args.hidden == 0 {
        return Err(CliError::argument("--hidden", "0 neurons"));
    }
    let dir = match &args.data {
        Some(d) => d.clone(),
        None => default_data_dir()?,
    };
    let mut recordings =
        load_recordings(&dir, &LoadOptions::default()).map_err(|e| CliError::Read {
            what: "EMG recordings folder".into(),
            path: dir.display().to_string(),
            message: e.to_string(),
        })?;
    let mut config = ProtocolConfig::default().with_hidden(args.hidden);
    let per_subject = if args.quick {
        recordings.truncate(QUICK_RECORDINGS);
        config.trainer.options.stop.max_epochs = QUICK_EPOCHS;
        1
    } else {
        3
    };
    Ok((dir, recordings, config, per_subject))
}

/// An experiment error, naming the data folder it ran on.
fn failed(dir: &Path) -> impl Fn(NnError) -> CliError + '_ {
    move |e| CliError::argument("--data", format!("recordings in `{}`: {e}", dir.display()))
}

/// The remedy sets of protocol (b): none, per-session normalisation, then
/// adding channel alignment, a lag search, or both.
pub fn remedy_sets() -> Vec<Remedies> {
    let norm = Remedies {
        per_session_normalisation: true,
        ..Remedies::default()
    };
    vec![
        Remedies::default(),
        norm.clone(),
        Remedies {
            channel_alignment: true,
            ..norm.clone()
        },
        Remedies {
            lag_candidates: Some(LAGS.to_vec()),
            ..norm.clone()
        },
        Remedies {
            channel_alignment: true,
            lag_candidates: Some(LAGS.to_vec()),
            ..norm
        },
    ]
}

/// Prints the reports of the chosen protocols as markdown tables.
pub fn run_evaluate(args: &EvaluateArgs, out: &mut dyn Write) -> CliResult<()> {
    let (dir, recordings, config, per_subject) = prepare(&args.data)?;
    let err = failed(&dir);
    writeln!(
        out,
        "# EMG → grip force on {} recordings from {}\n",
        recordings.len(),
        dir.display()
    )?;
    writeln!(
        out,
        "Network: {} sigmoid hidden, BFGS ≤ {} epochs, line search β {}, max_fail {}. Errors on force normalised per recording.\n",
        args.data.hidden,
        config.trainer.options.stop.max_epochs,
        config.trainer.options.line_search.beta,
        config.trainer.options.stop.max_fail
    )?;
    let mut summary: Vec<(String, Vec<RecordingResult>)> = Vec::new();
    if args.protocol != Some(Protocol::CrossSession) {
        let a = per_session(&recordings, &config, None).map_err(&err)?;
        writeln!(
            out,
            "## (a) per-session calibration (first 70 % → last 30 %), lag 0\n"
        )?;
        writeln!(out, "{}", per_session_table(&a))?;
        let a_lag = per_session(&recordings, &config, Some(&LAGS)).map_err(&err)?;
        writeln!(
            out,
            "## (a) per-session calibration, lag searched on the training part\n"
        )?;
        writeln!(out, "{}", per_session_table(&a_lag))?;
        summary.push(("(a) per-session, lag 0".into(), a.results));
        summary.push(("(a) per-session, lag searched".into(), a_lag.results));
    }
    if args.protocol != Some(Protocol::PerSession) {
        let folds = leave_one_subject_out(&recordings, per_subject).map_err(&err)?;
        for remedies in remedy_sets() {
            let b = cross_session(&recordings, &folds, &remedies, &config).map_err(&err)?;
            writeln!(
                out,
                "## (b) leave-one-subject-out, remedies: {}\n",
                b.remedies
            )?;
            writeln!(out, "{}", cross_session_table(&b))?;
            writeln!(out, "By subject (mean ± sd over its recordings):\n")?;
            writeln!(out, "{}", per_fold_table(&b))?;
            summary.push((
                format!("(b) LOSO, {}", b.remedies),
                b.results().cloned().collect(),
            ));
        }
    }
    writeln!(out, "## Summary (mean ± sd over recordings)\n")?;
    writeln!(
        out,
        "{}",
        summary_table(
            "protocol / remedies",
            summary.iter().map(|(l, r)| (l.clone(), r.iter().collect()))
        )
    )?;
    if args.protocol != Some(Protocol::CrossSession) {
        writeln!(out, "## Hidden-size sweep, protocol (a), lag 0\n")?;
        let sweep = hidden_size_sweep(&recordings, &SWEEP_SIZES, &config).map_err(&err)?;
        writeln!(out, "{}", sweep_table(&sweep))?;
    }
    if let Some(path) = &args.plot {
        // The protocol (a) networks of the first four recordings, trained
        // again (training is deterministic: the same as in the table).
        let mut series = Vec::new();
        for r in recordings.iter().take(4) {
            let split = per_session_split(r, &config, None).map_err(&err)?;
            let t = DMatrix::from_column_slice(split.y_train.len(), 1, split.y_train.as_slice());
            let (model, _) = train(&config.trainer, &split.x_train, &t).map_err(&err)?;
            let predicted = model.predict_batch(&split.x_test).map_err(&err)?;
            series.push(ForceSeries {
                name: r.name.clone(),
                measured: split.y_test.as_slice().to_vec(),
                predicted: predicted.as_slice().to_vec(),
            });
        }
        let title = format!(
            "EMG → grip force, (a) per-session calibration, last 30 % of each recording ({} hidden)",
            args.data.hidden
        );
        plot_force_prediction(path, &title, &series)?;
        writeln!(out, "wrote plot {}", path.display())?;
    }
    Ok(())
}

/// Rows of `parts` stacked in order.
fn stack_rows(parts: &[&DMatrix<f64>]) -> DMatrix<f64> {
    let cols = parts.first().map_or(0, |m| m.ncols());
    let rows: Vec<_> = parts.iter().flat_map(|m| m.row_iter()).collect();
    if rows.is_empty() {
        return DMatrix::zeros(0, cols);
    }
    DMatrix::from_rows(&rows)
}

/// The training set of `train`: protocol (a) pooled over every recording,
/// or protocol (b) with the last subject held out.
pub fn training_split(
    recordings: &[Recording],
    config: &ProtocolConfig,
    protocol: Protocol,
    per_subject: usize,
) -> hand_nn::Result<Split> {
    match protocol {
        Protocol::PerSession => {
            let splits = recordings
                .iter()
                .map(|r| per_session_split(r, config, None))
                .collect::<hand_nn::Result<Vec<_>>>()?;
            let mut tests = Vec::new();
            let mut start = 0;
            for s in &splits {
                let n = s.y_test.len();
                tests.push((s.name.clone(), start..start + n, 0, s.tests[0].3));
                start += n;
            }
            let cat = |f: fn(&Split) -> &DVector<f64>| {
                DVector::from_iterator(
                    splits.iter().map(|s| f(s).len()).sum(),
                    splits.iter().flat_map(|s| f(s).iter().copied()),
                )
            };
            Ok(Split {
                name: "all recordings, first 70 %".into(),
                x_train: stack_rows(&splits.iter().map(|s| &s.x_train).collect::<Vec<_>>()),
                y_train: cat(|s| &s.y_train),
                x_test: stack_rows(&splits.iter().map(|s| &s.x_test).collect::<Vec<_>>()),
                y_test: cat(|s| &s.y_test),
                tests,
                lag: config.features.lag,
            })
        }
        Protocol::CrossSession => {
            let folds = leave_one_subject_out(recordings, per_subject)?;
            let remedies = Remedies {
                per_session_normalisation: true,
                ..Remedies::default()
            };
            let last = folds.last().ok_or_else(|| NnError::InsufficientData {
                what: "leave-one-subject-out folds".into(),
                reason: "none".into(),
            })?;
            cross_session_split(recordings, last, &remedies, config)
        }
    }
}

/// Trains one network on [`training_split`] (or, with `--synthetic`, on
/// [`synthetic_grasp_split`]), prints its test metrics per recording or
/// grasp (and with `--synthetic` the hidden-size sweep), saves it to
/// `--out` and, with `--plot`, draws its test predictions.
pub fn run_train(args: &TrainArgs, out: &mut dyn Write) -> CliResult<()> {
    let (split, config, err_dir) = if args.synthetic {
        if !(args.duration.is_finite() && args.duration > 0.0) {
            return Err(CliError::argument(
                "--duration",
                format!("{} s is not a positive length", args.duration),
            ));
        }
        if args.data.hidden == 0 {
            return Err(CliError::argument("--hidden", "0 neurons"));
        }
        let mut config = ProtocolConfig::default().with_hidden(args.data.hidden);
        let duration_s = if args.data.quick {
            config.trainer.options.stop.max_epochs = QUICK_EPOCHS;
            QUICK_SYNTHETIC_S.min(args.duration)
        } else {
            args.duration
        };
        let synthetic = SyntheticConfig {
            duration_s,
            ..SyntheticConfig::default()
        };
        let split = synthetic_grasp_split(&synthetic, args.seed, args.seed.wrapping_add(1))
            .map_err(|e| CliError::argument("--synthetic", e.to_string()))?;
        (split, config, None)
    } else {
        let (dir, recordings, config, per_subject) = prepare(&args.data)?;
        let split = training_split(&recordings, &config, args.protocol, per_subject)
            .map_err(failed(&dir))?;
        (split, config, Some(dir))
    };
    let err = |e: NnError| match &err_dir {
        Some(dir) => failed(dir)(e),
        None => CliError::argument("--synthetic", e.to_string()),
    };
    let targets = DMatrix::from_column_slice(split.y_train.len(), 1, split.y_train.as_slice());
    let (model, record) = train(&config.trainer, &split.x_train, &targets).map_err(err)?;
    let predicted = model.predict_batch(&split.x_test).map_err(err)?;
    let fit = model.predict_batch(&split.x_train).map_err(err)?;
    let train_mae = hand_nn::mae(split.y_train.as_slice(), fit.as_slice()).map_err(err)?;
    writeln!(
        out,
        "trained {} → {} sigmoid → 1 on {} windows ({}), {} epochs ({:?}), train MAE {:.3}\n",
        split.x_train.ncols(),
        args.data.hidden,
        split.x_train.nrows(),
        split.name,
        record.epochs,
        record.stop_reason,
        train_mae
    )?;
    let what = if args.synthetic {
        "test grasp"
    } else {
        "test recording"
    };
    writeln!(
        out,
        "| {what} | test windows | accuracy % | MAE | RMSE | R² |"
    )?;
    writeln!(out, "|---|---|---|---|---|---|")?;
    let mut series = Vec::new();
    for (name, rows, _, _) in &split.tests {
        let measured = &split.y_test.as_slice()[rows.clone()];
        let p = &predicted.as_slice()[rows.clone()];
        let m = Metrics::compute(measured, p).map_err(err)?;
        writeln!(
            out,
            "| {name} | {} | {:.1} | {:.3} | {:.3} | {:.3} |",
            m.n_test, m.accuracy_percent, m.mae, m.rmse, m.r_squared
        )?;
        series.push(ForceSeries {
            name: name.clone(),
            measured: measured.to_vec(),
            predicted: p.to_vec(),
        });
    }
    if args.synthetic {
        writeln!(
            out,
            "\n## Hidden-size sweep (one network per size, test MAE and accuracy over the 4 grasps)\n"
        )?;
        let sweep =
            synthetic_hidden_size_sweep(&split, &SWEEP_SIZES, &config.trainer).map_err(err)?;
        write!(out, "{}", sweep_table(&sweep))?;
    }
    hand_nn::save_json(&model, &args.out).map_err(|e| CliError::Write {
        what: "EMG force model".into(),
        path: args.out.display().to_string(),
        message: e.to_string(),
    })?;
    writeln!(out, "\nsaved model to {}", args.out.display())?;
    if let Some(path) = &args.plot {
        let title = format!(
            "EMG → grip force: {} ({} hidden)",
            split.name, args.data.hidden
        );
        plot_force_prediction(path, &title, &series)?;
        writeln!(out, "wrote plot {}", path.display())?;
    }
    Ok(())
}
