//! Markdown tables of `hand_nn::emg_force`'s train/test scores (`dexhand
//! emg-force predict` and `score`): per recording with the pooled row of
//! each test set, per test set (fold), and one row per improvement step.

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
fn pooled_over(reports: &[TrainTestReport]) -> hand_nn::Result<Metrics> {
    let all: Vec<RecordingScore> = reports
        .iter()
        .flat_map(|r| r.recordings.iter().cloned())
        .collect();
    pooled(&all)
}

/// Training CPU seconds summed over the reports (wall seconds where the
/// CPU time is unavailable).
fn training_cpu_seconds(reports: &[TrainTestReport]) -> f64 {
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

#[cfg(test)]
mod tests {
    use hand_nn::emg_force::TrainingSummary;

    use super::*;

    fn metrics(r_squared: f64, mae: f64, n_test: usize) -> Metrics {
        Metrics {
            accuracy_percent: 100.0 * (1.0 - mae),
            mae,
            rmse: mae,
            r_squared,
            n_test,
        }
    }

    /// A test set of one recording whose prediction is the measured force
    /// plus `offset` (MAE = |offset|).
    fn report(name: &str, offset: f64, cpu: f64) -> TrainTestReport {
        let measured: Vec<f64> = (0..10).map(|k| 0.1 * k as f64).collect();
        let predicted: Vec<f64> = measured.iter().map(|m| m + offset).collect();
        let m = metrics(0.9, offset.abs(), measured.len());
        TrainTestReport {
            name: name.into(),
            recordings: vec![RecordingScore {
                name: format!("{name}.csv"),
                metrics: m,
                rotation: 0,
                windows: (0..measured.len()).collect(),
                measured,
                predicted,
            }],
            pooled: m,
            training: TrainingSummary {
                recordings: 2,
                windows: 100,
                lag: 3,
                epochs: 20,
                evaluations: 40,
                seconds: 2.0 * cpu,
                cpu_seconds: Some(cpu),
                train_mae: 0.05,
            },
        }
    }

    #[test]
    fn tables_have_a_row_per_recording_set_and_step() {
        let reports = [report("a", 0.1, 1.0), report("b", -0.2, 2.5)];
        let recordings = report_recordings_table(&reports);
        // Header, separator, then a recording row and a pooled row per set.
        assert_eq!(recordings.lines().count(), 2 + 2 * reports.len());
        assert!(recordings.contains("| a | a.csv | 10 | 0 | 90.0 | 0.100 | 0.100 | 0.900 |"));
        let folds = folds_table(&reports).unwrap();
        let all = folds.lines().last().unwrap();
        // The pooled MAE of all 20 windows is the mean |offset| = 0.15;
        // the CPU time is the sum 3.5 s.
        assert!(all.starts_with("| **all** | 2 | 20 |"), "{all}");
        assert!(all.contains("| 3.50 |"), "{all}");
        assert!(all.contains("| 0.150 |"), "{all}");
        let steps = steps_table(&[("step 1".into(), reports.to_vec())]).unwrap();
        let row = steps.lines().last().unwrap();
        assert!(
            row.starts_with("| step 1 | 0.90 / 0.100 | 0.90 / 0.200 | 0.90 | 0.200 |"),
            "{row}"
        );
        assert_eq!(steps_table(&[]).unwrap(), "");
    }
}
