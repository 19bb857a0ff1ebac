//! Markdown tables of `predict` and `score`: per recording with the pooled
//! row of each test set, per test set (fold), and one row per improvement
//! step.

use std::fmt::Write;

use hand_nn::emg_force::{pooled, RecordingScore, TrainTestReport};
use hand_nn::Metrics;

/// `accuracy % | MAE | RMSE | R²` cells.
fn metric_cells(m: &Metrics) -> String {
    format!(
        "{:.1} | {:.3} | {:.3} | {:.3}",
        m.accuracy_percent, m.mae, m.rmse, m.r_squared
    )
}

/// One row per scored recording and a pooled row, under the header
/// `| test set | recording | windows | rotation | accuracy % | MAE | RMSE | R² |`.
pub fn recordings_table(sets: &[(&str, &[RecordingScore], Metrics)]) -> String {
    let mut t = String::from(
        "| test set | recording | windows | rotation | accuracy % | MAE | RMSE | R² |\n|---|---|---|---|---|---|---|---|\n",
    );
    for (set, scores, all) in sets {
        for s in scores.iter() {
            let _ = writeln!(
                t,
                "| {set} | {} | {} | {} | {} |",
                s.name,
                s.metrics.n_test,
                s.rotation,
                metric_cells(&s.metrics)
            );
        }
        let _ = writeln!(
            t,
            "| {set} | **pooled** | {} | | {} |",
            all.n_test,
            metric_cells(all)
        );
    }
    t
}

/// [`recordings_table`] of train/test reports.
pub fn report_recordings_table(reports: &[TrainTestReport]) -> String {
    let sets: Vec<(&str, &[RecordingScore], Metrics)> = reports
        .iter()
        .map(|r| (r.name.as_str(), r.recordings.as_slice(), r.pooled))
        .collect();
    recordings_table(&sets)
}

/// Metrics over every scored window of every report.
pub fn pooled_over(reports: &[TrainTestReport]) -> hand_nn::Result<Metrics> {
    let all: Vec<RecordingScore> = reports
        .iter()
        .flat_map(|r| r.recordings.iter().cloned())
        .collect();
    pooled(&all)
}

/// Training CPU seconds summed over the reports (wall seconds where the
/// CPU time is unavailable).
pub fn training_cpu_seconds(reports: &[TrainTestReport]) -> f64 {
    reports
        .iter()
        .map(|r| r.training.cpu_seconds.unwrap_or(r.training.seconds))
        .sum()
}

/// One row per test set with its pooled metrics and its training, and a
/// row pooled over all of them.
pub fn folds_table(reports: &[TrainTestReport]) -> hand_nn::Result<String> {
    let mut t = String::from(
        "| test set | recordings | windows | lag (rows) | train windows | epochs | train CPU s | accuracy % | MAE | RMSE | R² |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in reports {
        let _ = writeln!(
            t,
            "| {} | {} | {} | {} | {} | {} | {:.2} | {} |",
            r.name,
            r.recordings.len(),
            r.pooled.n_test,
            r.training.lag,
            r.training.windows,
            r.training.epochs,
            r.training.cpu_seconds.unwrap_or(r.training.seconds),
            metric_cells(&r.pooled)
        );
    }
    let all = pooled_over(reports)?;
    let _ = writeln!(
        t,
        "| **all** | {} | {} | | | | {:.2} | {} |",
        reports.iter().map(|r| r.recordings.len()).sum::<usize>(),
        all.n_test,
        training_cpu_seconds(reports),
        metric_cells(&all)
    );
    Ok(t)
}

/// One row per improvement step: the pooled R² and MAE of each test set,
/// the worst of them, the metrics pooled over all and the training time.
pub fn steps_table(steps: &[(String, Vec<TrainTestReport>)]) -> hand_nn::Result<String> {
    let Some((_, first)) = steps.first() else {
        return Ok(String::new());
    };
    let mut t = String::from("| step |");
    for r in first {
        let _ = write!(t, " {} R² / MAE |", r.name);
    }
    t.push_str(" min R² | max MAE | all R² | all MAE | train CPU s |\n|---|");
    t.push_str(&"---|".repeat(first.len() + 5));
    t.push('\n');
    for (label, reports) in steps {
        let _ = write!(t, "| {label} |");
        for r in reports {
            let _ = write!(t, " {:.2} / {:.3} |", r.pooled.r_squared, r.pooled.mae);
        }
        let min_r2 = reports
            .iter()
            .map(|r| r.pooled.r_squared)
            .fold(f64::INFINITY, f64::min);
        let max_mae = reports.iter().map(|r| r.pooled.mae).fold(0.0, f64::max);
        let all = pooled_over(reports)?;
        let _ = writeln!(
            t,
            " {min_r2:.2} | {max_mae:.3} | {:.2} | {:.3} | {:.2} |",
            all.r_squared,
            all.mae,
            training_cpu_seconds(reports)
        );
    }
    Ok(t)
}
