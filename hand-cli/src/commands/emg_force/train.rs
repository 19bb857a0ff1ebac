//! `dexhand emg-force train`: fits ONE network and saves it (JSON with its
//! scalers, `hand_nn::save_json`). With `--protocol per-session` (default)
//! it trains on the pooled first 70 % of every recording (features min–max
//! scaled per recording on that 70 %, force normalised per recording) and
//! scores each recording's last 30 %; with `--protocol cross-session` it
//! trains on every subject but the last (features normalised per session)
//! and scores the held-out subject's recordings. The saved network maps
//! those scaled features to normalised force (to apply a model to new
//! recordings, `fit` saves the whole input pipeline with it).
//!
//! `--synthetic` uses no recordings: it generates one session per grasp of
//! the source study (power grasp, two-finger pinch, three-finger pinch,
//! lateral pinch) with seed `--seed` for training and one with seed
//! `--seed + 1` for testing (`hand_nn::emg::synthetic`), trains one network
//! on the four training sessions, prints accuracy % and MAE per grasp and
//! the hidden-size sweep 5/10/15/20 (train and test MAE), and saves the
//! network. `--plot FILE.png` draws the measured and predicted force of
//! the test windows (up to four test recordings or grasps as time series,
//! all of them as a scatter).

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_experiments::emg_protocols::{
    last_subject_split, pooled_per_session_split, sweep_table, synthetic_grasp_split,
    synthetic_hidden_size_sweep, ProtocolConfig,
};
use hand_nn::Metrics;
use hand_nn::SyntheticConfig;
use hand_nn::{train, NnError};
use nalgebra::DMatrix;

use super::{failed, prepare, DataArgs, Protocol, QUICK_EPOCHS, QUICK_SYNTHETIC_S, SWEEP_SIZES};
use crate::error::{CliError, CliResult};
use hand_plot::ForceSeries;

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

/// Trains one network on the training set of `--protocol`
/// (`pooled_per_session_split` or `last_subject_split`; or, with `--synthetic`, on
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
        let mut synthetic = SyntheticConfig::default();
        synthetic.duration_s = duration_s;
        let split = synthetic_grasp_split(&synthetic, args.seed, args.seed.wrapping_add(1))
            .map_err(|e| CliError::argument("--synthetic", e.to_string()))?;
        (split, config, None)
    } else {
        let (dir, recordings, config, per_subject) = prepare(&args.data)?;
        let split = match args.protocol {
            Protocol::PerSession => pooled_per_session_split(&recordings, &config),
            Protocol::CrossSession => last_subject_split(&recordings, &config, per_subject),
        }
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
        source: e.into(),
    })?;
    writeln!(out, "\nsaved model to {}", args.out.display())?;
    if let Some(path) = &args.plot {
        let title = format!(
            "EMG → grip force: {} ({} hidden)",
            split.name, args.data.hidden
        );
        draw_png!(path, hand_plot::plot_force_prediction, &title, &series)?;
        writeln!(out, "wrote plot {}", path.display())?;
    }
    Ok(())
}
