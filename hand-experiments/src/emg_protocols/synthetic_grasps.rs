//! The per-grasp experiment on synthetic recordings
//! ([`hand_nn::emg::synthetic`]): one network learns the thumb fingertip force
//! of the four grasps of the source study (power grasp, two-finger pinch,
//! three-finger pinch, lateral pinch) from one generated session per grasp
//! and is scored, grasp by grasp, on another session of each (different
//! seed: other motor-unit pools, electrode noise and firing times).
//!
//! Features: [`hand_nn::emg::process_batch`] with the recording's
//! [`SyntheticRecording::emg_config`] (windows of 200 ms every 50 ms);
//! target: the mean force over each window, normalised per recording,
//! F* = (F − min F)/(max F − min F) as for the real recordings
//! ([`hand_nn::emg::normalise_force`]); the trainer's min–max scaler is fitted on
//! the pooled training windows. Score it with [`super::fit_and_score`].

use nalgebra::{DMatrix, DVector};

use hand_nn::emg::synthetic::{generate, Grasp, SyntheticConfig, SyntheticRecording};
use hand_nn::emg::{normalise_force, process_batch, stack, Split};
use hand_nn::{Activation, LayerSpec, Result, TrainerConfig};

use super::mean_sd::MeanSd;
use super::protocols::{fit_and_score, SweepRow};

/// Window features of `recording` and the normalised mean force over each
/// window.
pub fn synthetic_dataset(recording: &SyntheticRecording) -> Result<(DMatrix<f64>, DVector<f64>)> {
    let config = recording.emg_config();
    let batch = process_batch(&config, &recording.emg, None)?;
    let force = DVector::from_iterator(
        batch.window_ends.len(),
        batch.window_ends.iter().map(|&end| {
            recording
                .force
                .rows(end + 1 - config.window, config.window)
                .mean()
        }),
    );
    Ok((batch.features, normalise_force(&force)?))
}

/// The split of the per-grasp experiment: training windows of every grasp's
/// session `train_seed` stacked, test windows of every grasp's session
/// `test_seed`, one test entry per grasp (named [`Grasp::name`]).
pub fn synthetic_grasp_split(
    config: &SyntheticConfig,
    train_seed: u64,
    test_seed: u64,
) -> Result<Split> {
    let mut train = Vec::new();
    let mut test = Vec::new();
    for grasp in Grasp::ALL {
        train.push(synthetic_dataset(&generate(config, grasp, train_seed)?)?);
        test.push((
            grasp,
            synthetic_dataset(&generate(config, grasp, test_seed)?)?,
        ));
    }
    let (x_train, y_train) = stack(train.iter());
    let (x_test, y_test) = stack(test.iter().map(|(_, d)| d));
    let mut tests = Vec::new();
    let mut at = 0;
    for (grasp, (_, y)) in &test {
        tests.push((grasp.name().to_string(), at..at + y.len(), 0, 0));
        at += y.len();
    }
    Ok(Split {
        name: format!("synthetic, 4 grasps, train seed {train_seed}, test seed {test_seed}"),
        x_train,
        y_train,
        x_test,
        y_test,
        tests,
        lag: 0,
    })
}

/// The hidden-size sweep on the per-grasp split: for each size one
/// network of that many sigmoid neurons; train MAE over the pooled training
/// windows (sd 0), test MAE and accuracy as mean ± sd over the four grasps.
pub fn synthetic_hidden_size_sweep(
    split: &Split,
    sizes: &[usize],
    trainer: &TrainerConfig,
) -> Result<Vec<SweepRow>> {
    sizes
        .iter()
        .map(|&h| {
            let mut config = trainer.clone();
            config.hidden = vec![LayerSpec::new(h, Activation::Sigmoid)];
            let r = fit_and_score(split, &config)?;
            Ok(SweepRow {
                hidden: h,
                train_mae: MeanSd::of(r.iter().take(1).map(|x| x.train_mae)),
                test_mae: MeanSd::of(r.iter().map(|x| x.metrics.mae)),
                accuracy_percent: MeanSd::of(r.iter().map(|x| x.metrics.accuracy_percent)),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_has_one_test_entry_per_grasp_covering_the_test_rows() {
        let mut config = SyntheticConfig::myo_200hz();
        config.duration_s = 3.0;
        let split = synthetic_grasp_split(&config, 1, 2).unwrap();
        let names: Vec<&str> = split.tests.iter().map(|t| t.0.as_str()).collect();
        assert_eq!(
            names,
            Grasp::ALL.iter().map(|g| g.name()).collect::<Vec<_>>()
        );
        assert_eq!(split.tests.last().unwrap().1.end, split.y_test.len());
        assert_eq!(split.x_train.nrows(), split.y_train.len());
        assert_eq!(split.x_train.ncols(), 32);
        // Force normalised per recording: each grasp's test force spans [0, 1].
        for (_, rows, _, _) in &split.tests {
            let y = split.y_test.rows(rows.start, rows.len());
            assert_eq!((y.min(), y.max()), (0.0, 1.0));
        }
    }
}
