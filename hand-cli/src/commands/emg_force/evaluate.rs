//! `dexhand emg-force evaluate`: the reports of the `emg_force` example of
//! hand-nn: protocol (a) per-session calibration (first 70 % of each
//! recording's windows train, last 30 % test) with lag 0 and with a
//! searched lag, protocol (b) leave-one-subject-out (subjects taken as
//! consecutive triples of files, 01–03, 04–06, …: an assumption, the data
//! set states three recordings per subject but not which) with and without
//! the remedies, a summary, and the hidden-size sweep 5/10/15/20
//! (protocol (a)). `--plot FILE.png` draws the measured and predicted
//! force of the protocol (a) networks of the first four recordings.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_experiments::emg_protocols::{
    cross_session, cross_session_table, hidden_size_sweep, per_fold_table, per_session,
    per_session_split, per_session_table, summary_table, sweep_table, RecordingResult, Remedies,
};
use hand_nn::emg::leave_one_subject_out;
use hand_nn::emg_force::LAG_CANDIDATES;
use hand_nn::train;
use nalgebra::DMatrix;

use super::{failed, prepare, DataArgs, Protocol, SWEEP_SIZES};
use crate::error::CliResult;
use hand_plot::ForceSeries;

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
            lag_candidates: Some(LAG_CANDIDATES.to_vec()),
            ..norm.clone()
        },
        Remedies {
            channel_alignment: true,
            lag_candidates: Some(LAG_CANDIDATES.to_vec()),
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
        let a_lag = per_session(&recordings, &config, Some(&LAG_CANDIDATES)).map_err(&err)?;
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
        draw_png!(path, hand_plot::plot_force_prediction, &title, &series)?;
        writeln!(out, "wrote plot {}", path.display())?;
    }
    Ok(())
}
