//! The training sets of one network over many recordings (`dexhand
//! emg-force train`): protocol (a) pooled over every recording
//! ([`pooled_per_session_split`]) and protocol (b) with the last subject
//! held out ([`last_subject_split`]).

use hand_nn::emg::{leave_one_subject_out, stack, Recording, Split};
use hand_nn::{NnError, Result};

use super::protocols::{cross_session_split, per_session_split, ProtocolConfig, Remedies};

/// Protocol (a) on every recording, pooled: the training windows are the
/// first 70 % of each recording (features min–max scaled per recording on
/// that part, force normalised per recording) one under the other, the
/// test windows their last 30 %, each recording's test rows named in
/// `tests` in order.
pub fn pooled_per_session_split(
    recordings: &[Recording],
    config: &ProtocolConfig,
) -> Result<Split> {
    let splits = recordings
        .iter()
        .map(|r| per_session_split(r, config, None))
        .collect::<Result<Vec<_>>>()?;
    let mut tests = Vec::new();
    let mut start = 0;
    for s in &splits {
        let n = s.y_test.len();
        tests.push((s.name.clone(), start..start + n, 0, s.tests[0].3));
        start += n;
    }
    let train: Vec<_> = splits
        .iter()
        .map(|s| (s.x_train.clone(), s.y_train.clone()))
        .collect();
    let test: Vec<_> = splits
        .iter()
        .map(|s| (s.x_test.clone(), s.y_test.clone()))
        .collect();
    let (x_train, y_train) = stack(train.iter());
    let (x_test, y_test) = stack(test.iter());
    Ok(Split {
        name: "all recordings, first 70 %".into(),
        x_train,
        y_train,
        x_test,
        y_test,
        tests,
        lag: config.features.lag,
    })
}

/// Protocol (b) with per-session normalisation on the last of the
/// leave-one-subject-out folds of `recordings` (consecutive groups of
/// `per_subject`): trained on every subject but the last, tested on it.
pub fn last_subject_split(
    recordings: &[Recording],
    config: &ProtocolConfig,
    per_subject: usize,
) -> Result<Split> {
    let folds = leave_one_subject_out(recordings, per_subject)?;
    let remedies = Remedies {
        per_session_normalisation: true,
        ..Remedies::default()
    };
    let last = folds.last().ok_or_else(|| NnError::InsufficientData {
        what: "leave-one-subject-out folds".into(),
        reason: "none".into(),
    })?;
    cross_session_split(recordings, last, &remedies, config)
}
