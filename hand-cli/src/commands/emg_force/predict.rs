//! `dexhand emg-force predict`: applies a model saved by `fit` (or
//! `score --save`) to new recordings (a CSV file or a folder, the format of
//! the shared recordings; an empty `Fz` column means no force was
//! measured). Each recording's inputs come from its own EMG, normalised on
//! it or, with `--calibration FILE.csv`, on a short rest / maximal-grip
//! recording of the same person. `--out`
//! writes one row per window, `recording,window,t_s,force_predicted,force_measured`
//! (t the centre of the force window the estimate is for; force in the
//! normalised unit, 0 = the recording's lowest and 1 = its highest grip;
//! `force_measured` empty where the window has too little measured force).
//! Recordings with measured force are scored (accuracy %, MAE, RMSE, R²,
//! per recording and pooled); `--plot` draws their measured and predicted
//! force.

use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_experiments::emg_protocols::recordings_table;
use hand_nn::emg_force::{pooled, score_prediction, ForcePrediction, RecordingScore};
use hand_nn::EmgForceModel;

use super::load_data;
use crate::error::{CliError, CliResult};
use hand_plot::ForceSeries;

/// Arguments of `dexhand emg-force predict`.
#[derive(Debug, Args)]
pub struct PredictArgs {
    /// Model file written by `fit` or `score --save`.
    #[arg(long)]
    pub model: PathBuf,
    /// A recording CSV or a folder of them.
    #[arg(long)]
    pub data: PathBuf,
    /// Write the predicted force per window to this CSV.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Draw measured and predicted force of the recordings with force into this PNG.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// A short calibration recording (rest, then maximal grip; EMG only)
    /// that sets the normalisation of every recording of `--data` instead
    /// of each recording's own EMG.
    #[arg(long)]
    pub calibration: Option<PathBuf>,
}

/// The CSV rows of one recording's prediction (scored windows carry the
/// measured normalised force).
fn csv_rows(
    text: &mut String,
    name: &str,
    prediction: &ForcePrediction,
    score: Option<&RecordingScore>,
) {
    let mut measured = vec![None; prediction.force.len()];
    if let Some(s) = score {
        for (&j, &m) in s.windows.iter().zip(&s.measured) {
            measured[j] = Some(m);
        }
    }
    for (j, (t, f)) in prediction.times_s.iter().zip(&prediction.force).enumerate() {
        let m = measured[j].map_or(String::new(), |m| m.to_string());
        let _ = writeln!(text, "{name},{j},{t},{f},{m}");
    }
}

/// Predicts every recording of `--data`, writes `--out`, prints the scores
/// of the recordings with measured force and draws `--plot`.
pub fn run_predict(args: &PredictArgs, out: &mut dyn Write) -> CliResult<()> {
    let model = EmgForceModel::load(&args.model).map_err(|e| CliError::Read {
        what: "EMG force model (--model)".into(),
        path: args.model.display().to_string(),
        source: e.into(),
    })?;
    let recordings = load_data("--data", &args.data)?;
    let calibration = match &args.calibration {
        Some(path) => {
            let mut c = load_data("--calibration", path)?;
            if c.len() != 1 {
                return Err(CliError::argument(
                    "--calibration",
                    format!(
                        "{} holds {} recordings, expected one",
                        path.display(),
                        c.len()
                    ),
                ));
            }
            c.pop()
        }
        None => None,
    };
    let fail =
        |e: hand_nn::NnError| CliError::argument("--data", format!("{}: {e}", args.data.display()));
    let mut csv = String::from("recording,window,t_s,force_predicted,force_measured\n");
    let mut scores = Vec::new();
    let mut windows = 0;
    for r in &recordings {
        let p = model
            .predict(
                &r.name,
                &r.emg,
                r.sample_rate_hz,
                calibration.as_ref().map(|c| &c.emg),
            )
            .map_err(fail)?;
        let score = score_prediction(r, &p, model.settings()).map_err(fail)?;
        csv_rows(&mut csv, &r.name, &p, score.as_ref());
        windows += p.force.len();
        scores.extend(score);
    }
    writeln!(
        out,
        "predicted {windows} windows of {} recordings with {} ({})\n",
        recordings.len(),
        args.model.display(),
        model.settings().label()
    )?;
    if scores.is_empty() {
        writeln!(out, "no recording has measured force: nothing to score")?;
    } else {
        let all = pooled(&scores).map_err(fail)?;
        let set = args.data.display().to_string();
        write!(out, "{}", recordings_table(&[(&set, &scores, all)]))?;
    }
    if let Some(path) = &args.out {
        std::fs::write(path, csv).map_err(|e| CliError::Write {
            what: "force predictions".into(),
            path: path.display().to_string(),
            source: e.into(),
        })?;
        writeln!(out, "\nwrote predictions to {}", path.display())?;
    }
    if let Some(path) = &args.plot {
        if scores.is_empty() {
            return Err(CliError::argument(
                "--plot",
                "no recording has measured force to draw against",
            ));
        }
        let series: Vec<ForceSeries> = scores
            .iter()
            .map(|s| ForceSeries {
                name: s.name.clone(),
                measured: s.measured.clone(),
                predicted: s.predicted.clone(),
            })
            .collect();
        let title = format!(
            "EMG → grip force, {} applied to new recordings",
            args.model.display()
        );
        draw_png!(path, hand_plot::plot_force_prediction, &title, &series)?;
        writeln!(out, "wrote plot {}", path.display())?;
    }
    Ok(())
}
