//! From one recording's EMG to its network inputs, reading no force.

use nalgebra::DMatrix;

use super::normalisation::ColumnAffine;
use super::settings::PipelineSettings;
use crate::emg::alignment::{activation_pattern, rotate_channels};
use crate::emg::windowed::check_emg;
use crate::emg::{process_batch, Features, EMG_CHANNELS};
use crate::error::{NnError, Result};

/// The EMG feature windows of one recording before rotation and selection.
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureBlocks {
    /// W × 32, channel-major [MAV, RMS, WL, ZC].
    pub blocks: DMatrix<f64>,
    /// First EMG row of each window.
    pub window_starts: Vec<usize>,
    /// [`activation_pattern`] of the blocks.
    pub pattern: [f64; EMG_CHANNELS],
}

/// Runs the EMG chain of `settings` over `emg` (N × 8) of recording `name`
/// sampled at `sample_rate_hz`; errors name the recording.
pub fn feature_blocks(
    settings: &PipelineSettings,
    name: &str,
    emg: &DMatrix<f64>,
    sample_rate_hz: f64,
) -> Result<FeatureBlocks> {
    settings.validate()?;
    check_emg(name, emg, sample_rate_hz, &settings.features)?;
    let batch = process_batch(&settings.features.emg, emg, None)?;
    let w = settings.features.emg.window;
    if batch.features.nrows() == 0 {
        return Err(NnError::InsufficientData {
            what: format!("EMG of recording {name}"),
            reason: format!("{} rows, a window needs {w}", emg.nrows()),
        });
    }
    let pattern = activation_pattern(&batch.features)?;
    Ok(FeatureBlocks {
        window_starts: batch.window_ends.iter().map(|&e| e + 1 - w).collect(),
        blocks: batch.features,
        pattern,
    })
}

/// The activity a_j = Σ_c RMS_{j,c} of each window of `blocks`.
pub fn window_activity(blocks: &DMatrix<f64>) -> Vec<f64> {
    blocks
        .row_iter()
        .map(|r| (0..EMG_CHANNELS).map(|c| r[Features::COUNT * c + 1]).sum())
        .collect()
}

/// The chosen features of `blocks` rotated by `rotation` channels and
/// their window activity (of the rotated blocks).
fn rotated_features(
    settings: &PipelineSettings,
    blocks: &FeatureBlocks,
    rotation: usize,
) -> Result<(DMatrix<f64>, Vec<f64>)> {
    let rotated = rotate_channels(&blocks.blocks, rotation)?;
    Ok((
        settings.feature_set.select(&rotated)?,
        window_activity(&rotated),
    ))
}

/// The input normalisation `settings.normalisation` fitted on the windows
/// of `blocks` rotated by `rotation` channels, features of
/// `settings.feature_set`.
pub fn fit_normalisation(
    settings: &PipelineSettings,
    blocks: &FeatureBlocks,
    rotation: usize,
) -> Result<ColumnAffine> {
    let (x, activity) = rotated_features(settings, blocks, rotation)?;
    settings
        .normalisation
        .fit(&x, settings.feature_set.per_channel(), &activity)
}

/// The network inputs of a recording: its blocks rotated by `rotation`
/// channels, the features of `settings.feature_set`, normalised with
/// `settings.normalisation` fitted ([`fit_normalisation`]) on the windows
/// of `calibration` (a separate rest / maximal-contraction recording of
/// the same person, its channels rotated alike) or, when `None`, on the
/// recording's own windows.
pub fn model_inputs(
    settings: &PipelineSettings,
    blocks: &FeatureBlocks,
    rotation: usize,
    calibration: Option<&FeatureBlocks>,
) -> Result<DMatrix<f64>> {
    let (x, _) = rotated_features(settings, blocks, rotation)?;
    fit_normalisation(settings, calibration.unwrap_or(blocks), rotation)?.apply(&x)
}
