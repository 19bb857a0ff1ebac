//! CSV export of the exact matrices of a [`Split`] for the scikit-learn
//! comparison (`scripts/emg/sklearn_compare.py`).
//!
//! For each split two files `<tag>_train.csv` and `<tag>_test.csv`, header
//! `f0,…,f31,target`, one row per window, floats in shortest round-trip
//! form; and `splits.json`, a list of [`ExportedSplit`] with our own test
//! MAE, training time, epochs and evaluations on that split for one or
//! more trainer variants.

use std::fmt::Write;
use std::path::Path;

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use hand_nn::emg::Split;
use hand_nn::{NnError, Result};

use super::protocols::RecordingResult;

/// Our result on one exported split with one trainer variant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OursResult {
    /// Variant label (e.g. `bfgs, early stop, ≤ 500 epochs`).
    pub label: String,
    /// Pooled test MAE over the split's test rows:
    /// Σᵢ MAEᵢ nᵢ / Σᵢ nᵢ over its test recordings.
    pub test_mae: f64,
    /// R² over the split's pooled test rows, where known.
    pub test_r_squared: Option<f64>,
    /// Training MAE.
    pub train_mae: f64,
    /// Training wall-clock time, seconds.
    pub train_seconds: f64,
    /// Training CPU time of the training thread, seconds (NaN where
    /// unavailable).
    pub train_cpu_seconds: f64,
    /// Optimiser epochs.
    pub epochs: usize,
    /// Cost/gradient evaluations.
    pub evaluations: usize,
}

impl OursResult {
    /// Summarises `results` (the test recordings of one split).
    pub fn new(label: &str, results: &[RecordingResult]) -> Self {
        let n: usize = results.iter().map(|r| r.metrics.n_test).sum();
        let pooled = results
            .iter()
            .map(|r| r.metrics.mae * r.metrics.n_test as f64)
            .sum::<f64>()
            / n.max(1) as f64;
        let first = results.first();
        Self {
            label: label.to_string(),
            test_mae: pooled,
            test_r_squared: None,
            train_mae: first.map_or(f64::NAN, |r| r.train_mae),
            train_seconds: first.map_or(f64::NAN, |r| r.train_seconds),
            train_cpu_seconds: first.and_then(|r| r.train_cpu_seconds).unwrap_or(f64::NAN),
            epochs: first.map_or(0, |r| r.epochs),
            evaluations: first.map_or(0, |r| r.evaluations),
        }
    }
}

/// One exported split and our results on it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExportedSplit {
    /// File tag (`a_01`, `b_fold1`, …).
    pub tag: String,
    /// Protocol label.
    pub protocol: String,
    /// Split name.
    pub name: String,
    /// Training CSV file name (in the export folder).
    pub train_csv: String,
    /// Test CSV file name.
    pub test_csv: String,
    /// Training rows.
    pub n_train: usize,
    /// Test rows.
    pub n_test: usize,
    /// Our results, one per trainer variant.
    pub ours: Vec<OursResult>,
}

/// What [`export_splits`] writes for one split.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportEntry<'a> {
    /// File tag.
    pub tag: String,
    /// Protocol label.
    pub protocol: String,
    /// The matrices.
    pub split: &'a Split,
    /// Our results on it.
    pub ours: Vec<OursResult>,
}

fn csv(x: &DMatrix<f64>, y: &DVector<f64>) -> String {
    let mut out = String::new();
    let header: Vec<String> = (0..x.ncols()).map(|j| format!("f{j}")).collect();
    let _ = writeln!(out, "{},target", header.join(","));
    for i in 0..x.nrows() {
        for v in x.row(i).iter() {
            let _ = write!(out, "{v},");
        }
        let _ = writeln!(out, "{}", y[i]);
    }
    out
}

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|e| NnError::Io {
        path: path.display().to_string(),
        source: e,
    })
}

/// Writes each entry's matrices to `dir` (created if missing) and the
/// manifest `dir/splits.json`; returns the manifest.
pub fn export_splits(dir: impl AsRef<Path>, entries: &[ExportEntry]) -> Result<Vec<ExportedSplit>> {
    let dir = dir.as_ref();
    std::fs::create_dir_all(dir).map_err(|e| NnError::Io {
        path: dir.display().to_string(),
        source: e,
    })?;
    let mut manifest = Vec::with_capacity(entries.len());
    for e in entries {
        let (train_csv, test_csv) = (
            format!("{}_train.csv", e.tag),
            format!("{}_test.csv", e.tag),
        );
        write(
            &dir.join(&train_csv),
            &csv(&e.split.x_train, &e.split.y_train),
        )?;
        write(&dir.join(&test_csv), &csv(&e.split.x_test, &e.split.y_test))?;
        manifest.push(ExportedSplit {
            tag: e.tag.clone(),
            protocol: e.protocol.clone(),
            name: e.split.name.clone(),
            train_csv,
            test_csv,
            n_train: e.split.y_train.len(),
            n_test: e.split.y_test.len(),
            ours: e.ours.clone(),
        });
    }
    let json = serde_json::to_string_pretty(&manifest).map_err(|source| NnError::Syntax {
        source_name: "split manifest (serialising)".into(),
        source,
    })?;
    write(&dir.join("splits.json"), &json)?;
    Ok(manifest)
}
