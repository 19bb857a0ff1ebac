//! Plain-text (markdown) tables of the experiment results.

use std::fmt::Write;

use super::mean_sd::MeanSd;
use super::protocols::{CrossSessionReport, PerSessionReport, RecordingResult, SweepRow};

const HEADER: &str = "| recording | test windows | dropped windows | lag (rows) | rotation | accuracy % | MAE | RMSE | R² | train MAE |\n|---|---|---|---|---|---|---|---|---|---|\n";

fn row(out: &mut String, label: &str, r: &RecordingResult) {
    let m = &r.metrics;
    let _ = writeln!(
        out,
        "| {label} | {} | {} | {} | {} | {:.1} | {:.3} | {:.3} | {:.3} | {:.3} |",
        m.n_test,
        r.dropped_windows,
        r.lag,
        r.rotation,
        m.accuracy_percent,
        m.mae,
        m.rmse,
        m.r_squared,
        r.train_mae
    );
}

fn overall(out: &mut String, results: &[&RecordingResult]) {
    let s = |f: fn(&RecordingResult) -> f64| MeanSd::of(results.iter().map(|r| f(r)));
    let _ = writeln!(
        out,
        "| **mean ± sd** | | | | | {} | {} | {} | {} | {} |",
        s(|r| r.metrics.accuracy_percent).show(1),
        s(|r| r.metrics.mae).show(3),
        s(|r| r.metrics.rmse).show(3),
        s(|r| r.metrics.r_squared).show(3),
        s(|r| r.train_mae).show(3),
    );
}

/// Protocol (a): one row per recording and the mean ± sd over recordings.
pub fn per_session_table(report: &PerSessionReport) -> String {
    let mut out = String::from(HEADER);
    for r in &report.results {
        row(&mut out, &r.name, r);
    }
    overall(&mut out, &report.results.iter().collect::<Vec<_>>());
    out
}

/// Protocol (b): one row per test recording (labelled with its fold) and
/// the mean ± sd over test recordings.
pub fn cross_session_table(report: &CrossSessionReport) -> String {
    let mut out = String::from(HEADER);
    for f in &report.folds {
        for r in &f.results {
            row(&mut out, &format!("{} [{}]", r.name, f.fold.name), r);
        }
    }
    overall(&mut out, &report.results().collect::<Vec<_>>());
    out
}

/// Protocol (b) by fold (e.g. by subject): mean ± sd over the fold's test
/// recordings, one row per fold.
pub fn per_fold_table(report: &CrossSessionReport) -> String {
    summary_table(
        "fold",
        report
            .folds
            .iter()
            .map(|f| (f.fold.name.clone(), f.results.iter().collect())),
    )
}

/// One row per labelled set of results (`first_column` heads the labels):
/// mean ± sd over recordings of accuracy, MAE, RMSE, R² and the training MAE.
pub fn summary_table<'a>(
    first_column: &str,
    rows: impl IntoIterator<Item = (String, Vec<&'a RecordingResult>)>,
) -> String {
    let mut out = format!(
        "| {first_column} | recordings | accuracy % | MAE | RMSE | R² | train MAE |\n|---|---|---|---|---|---|---|\n",
    );
    for (label, results) in rows {
        let s = |f: fn(&RecordingResult) -> f64| MeanSd::of(results.iter().map(|r| f(r)));
        let _ = writeln!(
            out,
            "| {label} | {} | {} | {} | {} | {} | {} |",
            results.len(),
            s(|r| r.metrics.accuracy_percent).show(1),
            s(|r| r.metrics.mae).show(3),
            s(|r| r.metrics.rmse).show(3),
            s(|r| r.metrics.r_squared).show(3),
            s(|r| r.train_mae).show(3),
        );
    }
    out
}

/// The hidden-size sweep: train and test MAE (mean ± sd over recordings).
pub fn sweep_table(rows: &[SweepRow]) -> String {
    let mut out = String::from(
        "| hidden neurons | train MAE | test MAE | test accuracy % |\n|---|---|---|---|\n",
    );
    for r in rows {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} |",
            r.hidden,
            r.train_mae.show(3),
            r.test_mae.show(3),
            r.accuracy_percent.show(1)
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_sample_sd() {
        let s = MeanSd::of([1.0, 2.0, 3.0, 4.0]);
        assert_eq!(s.mean, 2.5);
        assert!((s.sd - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(MeanSd::of([7.0]).sd, 0.0);
        assert!(MeanSd::of([]).mean.is_nan());
        assert_eq!(MeanSd::of([1.0, 3.0]).show(2), "2.00 ± 1.41");
    }
}
