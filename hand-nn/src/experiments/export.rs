//! CSV export of the exact matrices of a [`Split`] for the scikit-learn
//! comparison (`scripts/emg/sklearn_compare.py`).
//!
//! For each split two files `<tag>_train.csv` and `<tag>_test.csv`, header
//! `f0,…,f31,target`, one row per window, floats in shortest round-trip
//! form; and `splits.json`, a list of [`ExportedSplit`] with our own test
//! MAE and training time on that split.

use std::fmt::Write;
use std::path::Path;

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use super::protocols::{RecordingResult, Split};
use crate::error::{NnError, Result};

/// One exported split and our result on it.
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
    /// Our pooled test MAE over the split's test rows:
    /// Σᵢ MAEᵢ nᵢ / Σᵢ nᵢ over its test recordings.
    pub ours_test_mae: f64,
    /// Our training MAE.
    pub ours_train_mae: f64,
    /// Our training wall-clock time, seconds.
    pub ours_train_seconds: f64,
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
        message: e.to_string(),
    })
}

/// Writes each (tag, protocol, split, our results on it) to `dir` (created
/// if missing) and the manifest `dir/splits.json`; returns the manifest.
pub fn export_splits(
    dir: impl AsRef<Path>,
    entries: &[(String, String, &Split, &[RecordingResult])],
) -> Result<Vec<ExportedSplit>> {
    let dir = dir.as_ref();
    std::fs::create_dir_all(dir).map_err(|e| NnError::Io {
        path: dir.display().to_string(),
        message: e.to_string(),
    })?;
    let mut manifest = Vec::with_capacity(entries.len());
    for (tag, protocol, split, results) in entries {
        let (train_csv, test_csv) = (format!("{tag}_train.csv"), format!("{tag}_test.csv"));
        write(&dir.join(&train_csv), &csv(&split.x_train, &split.y_train))?;
        write(&dir.join(&test_csv), &csv(&split.x_test, &split.y_test))?;
        let n: usize = results.iter().map(|r| r.metrics.n_test).sum();
        let pooled = results
            .iter()
            .map(|r| r.metrics.mae * r.metrics.n_test as f64)
            .sum::<f64>()
            / n.max(1) as f64;
        manifest.push(ExportedSplit {
            tag: tag.clone(),
            protocol: protocol.clone(),
            name: split.name.clone(),
            train_csv,
            test_csv,
            n_train: split.y_train.len(),
            n_test: split.y_test.len(),
            ours_test_mae: pooled,
            ours_train_mae: results.first().map_or(f64::NAN, |r| r.train_mae),
            ours_train_seconds: results.first().map_or(f64::NAN, |r| r.train_seconds),
        });
    }
    let json = serde_json::to_string_pretty(&manifest).map_err(|e| NnError::Parse {
        source_name: "split manifest (serialising)".into(),
        message: e.to_string(),
    })?;
    write(&dir.join("splits.json"), &json)?;
    Ok(manifest)
}
