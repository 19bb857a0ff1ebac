//! `dexhand emg-force train-features FEATURES.csv [--targets K] [--hidden N]
//! [--seed S] [--quick] -o NET.json`: trains ONE network on a table of
//! features and targets given as they are (no EMG pipeline: rows are
//! samples, the last K columns the targets, the others the features) with
//! the trainer of `fit` and `score` (`hand_nn::train` on
//! [`super::trainer`], seed S), prints its training report and saves it
//! (`hand_nn::save_json`, as `train -o`). `dexhand.EmgNetwork.train` in
//! Python trains the same network from the same arrays and seed.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use hand_nn::train;
use nalgebra::DMatrix;

use super::trainer;
use crate::error::{CliError, CliResult};

/// Arguments of `dexhand emg-force train-features`.
#[derive(Debug, Args)]
pub struct TrainFeaturesArgs {
    /// CSV file: an optional header line, then one sample a line, the
    /// features then the targets, comma-separated.
    pub features: PathBuf,
    /// Number of target columns (the last ones).
    #[arg(long, default_value_t = 1)]
    pub targets: usize,
    /// Sigmoid neurons of the hidden layer.
    #[arg(long, default_value_t = 10)]
    pub hidden: usize,
    /// Seed of the initial weights and of the random validation split.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// At most 25 training epochs (for tests and a first look).
    #[arg(long)]
    pub quick: bool,
    /// Output network file (JSON).
    #[arg(short, long, default_value = "emg_network.json")]
    pub out: PathBuf,
}

/// The rows of a numeric CSV table (a first line that does not parse is
/// taken as the header); errors name the line.
pub fn read_table(path: &Path) -> CliResult<Vec<Vec<f64>>> {
    let read_error = |reason: String| CliError::Read {
        what: "features table".into(),
        path: path.display().to_string(),
        source: reason.into(),
    };
    let text = std::fs::read_to_string(path).map_err(|e| read_error(e.to_string()))?;
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let parsed: Result<Vec<f64>, _> = line.split(',').map(|v| v.trim().parse()).collect();
        match parsed {
            Ok(row) => {
                if let Some(first) = rows.first() {
                    if first.len() != row.len() {
                        return Err(read_error(format!(
                            "line {}: {} columns, the first row has {}",
                            i + 1,
                            row.len(),
                            first.len()
                        )));
                    }
                }
                rows.push(row);
            }
            Err(_) if i == 0 => {}
            Err(e) => return Err(read_error(format!("line {}: {e}", i + 1))),
        }
    }
    Ok(rows)
}

/// Trains on the table, prints the report, saves the network.
pub fn run_train_features(args: &TrainFeaturesArgs, out: &mut dyn Write) -> CliResult<()> {
    if args.hidden == 0 {
        return Err(CliError::argument("--hidden", "0 neurons"));
    }
    let rows = read_table(&args.features)?;
    let columns = rows.first().map_or(0, Vec::len);
    if rows.is_empty() || args.targets == 0 || args.targets >= columns {
        return Err(CliError::argument(
            "--targets",
            format!(
                "{} target columns of a table of {} rows × {columns} columns \
                 (need ≥ 1 row, ≥ 1 feature and ≥ 1 target column)",
                args.targets,
                rows.len()
            ),
        ));
    }
    let d = columns - args.targets;
    let x = DMatrix::from_fn(rows.len(), d, |i, j| rows[i][j]);
    let y = DMatrix::from_fn(rows.len(), args.targets, |i, j| rows[i][d + j]);
    let mut config = trainer(args.hidden, args.quick);
    config.seed = args.seed;
    let failed = |e: hand_nn::NnError| {
        CliError::argument("FEATURES", format!("`{}`: {e}", args.features.display()))
    };
    let (model, record) = train(&config, &x, &y).map_err(failed)?;
    writeln!(
        out,
        "trained {d} → {} sigmoid → {} on {} samples ({} validation), seed {}: \
         {} epochs ({:?}), best epoch {}, train cost {:e}",
        args.hidden,
        args.targets,
        record.train_indices.len(),
        record.validation_indices.len(),
        args.seed,
        record.epochs,
        record.stop_reason,
        record.best_epoch,
        record.train_cost[record.best_epoch]
    )?;
    hand_nn::save_json(&model, &args.out).map_err(|e| CliError::Write {
        what: "EMG network".into(),
        path: args.out.display().to_string(),
        source: e.into(),
    })?;
    writeln!(out, "saved network to {}", args.out.display())?;
    Ok(())
}
