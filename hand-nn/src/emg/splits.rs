//! Training and test sets of EMG → force windows: [`Split`] (the matrices
//! of one train → test pair), [`Fold`]s of held-out recordings
//! ([`leave_one_subject_out`]) and [`stack`] to pool windows.

use hand_check::InputError;
use std::ops::Range;

use nalgebra::{DMatrix, DVector};

use crate::emg::Recording;
use crate::error::{NnError, Result};

/// A training set and one or more test recordings, as matrices.
#[derive(Debug, Clone, PartialEq)]
pub struct Split {
    /// Split label.
    pub name: String,
    /// Training features (rows = windows).
    pub x_train: DMatrix<f64>,
    /// Training targets (normalised force).
    pub y_train: DVector<f64>,
    /// Test features.
    pub x_test: DMatrix<f64>,
    /// Test targets.
    pub y_test: DVector<f64>,
    /// (recording name, its rows in the test matrices, rotation, dropped windows).
    pub tests: Vec<(String, Range<usize>, usize, usize)>,
    /// EMG → force delay used, rows.
    pub lag: usize,
}

/// A set of test recordings (indices into the recordings); all others train.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Fold {
    /// Label, e.g. `subject 3 (07, 08, 09)`.
    pub name: String,
    /// Indices of the test recordings.
    pub test: Vec<usize>,
}

/// Leave-one-subject-out folds for recordings stored in subject order,
/// `per_subject` consecutive recordings per subject.
///
/// For the shared data set (24 files) this is an **assumption**: its
/// README (`shared/data/README.md`) states three recordings per subject but
/// not which files belong to which subject, and the files carry no subject
/// field; the folds take 01–03 as subject 1, 04–06 as subject 2, … 22–24 as
/// subject 8. If the true grouping differs, a held-out "subject" may share
/// a person with the training recordings and the cross-subject errors are
/// optimistic.
pub fn leave_one_subject_out(recordings: &[Recording], per_subject: usize) -> Result<Vec<Fold>> {
    let n = recordings.len();
    if per_subject == 0 || n < 2 * per_subject || !n.is_multiple_of(per_subject) {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: "recordings per subject".into(),
            reason: format!("{per_subject} does not split {n} recordings into ≥ 2 subjects"),
        }));
    }
    Ok((0..n / per_subject)
        .map(|s| {
            let test: Vec<usize> = (s * per_subject..(s + 1) * per_subject).collect();
            let names: Vec<&str> = test.iter().map(|&i| recordings[i].name.as_str()).collect();
            Fold {
                name: format!("subject {} ({})", s + 1, names.join(", ")),
                test,
            }
        })
        .collect())
}

/// The (features, targets) parts one under the other, in order.
pub fn stack<'a>(
    parts: impl Iterator<Item = &'a (DMatrix<f64>, DVector<f64>)> + Clone,
) -> (DMatrix<f64>, DVector<f64>) {
    let n: usize = parts.clone().map(|p| p.0.nrows()).sum();
    let k = parts.clone().next().map_or(0, |p| p.0.ncols());
    let mut x = DMatrix::zeros(n, k);
    let mut y = DVector::zeros(n);
    let mut at = 0;
    for (px, py) in parts {
        x.rows_mut(at, px.nrows()).copy_from(px);
        y.rows_mut(at, py.len()).copy_from(py);
        at += px.nrows();
    }
    (x, y)
}
