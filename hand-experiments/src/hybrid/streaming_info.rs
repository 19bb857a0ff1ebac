//! [`StreamingInfo`]: a saved model's estimates over a whole recording,
//! scored.

use hand_nn::emg_force::StreamLatency;
use serde::Serialize;

/// A saved model streamed over a whole recording: its force
/// estimates scored against the recording's measured force.
#[derive(Debug, Clone, Serialize)]
pub struct StreamingInfo {
    /// The model's input pipeline.
    pub pipeline: String,
    /// What set the normalisation.
    pub calibration: String,
    /// Rows of the recording used to calibrate (0 for a calibration file).
    pub calibration_rows: usize,
    /// Windows estimated (those after the calibration).
    pub estimated_windows: usize,
    /// Estimated windows with measured force, scored.
    pub scored_windows: usize,
    /// MAE of the estimates against the measured force, both normalised
    /// (the measured force by the recording's own min–max over the scored
    /// windows).
    pub mae: f64,
    /// R² of the same.
    pub r_squared: f64,
    /// Accuracy (%) of the same, 100 (1 − MAE).
    pub accuracy_percent: f64,
    /// The target of issue 23 for a person the model never saw.
    pub mae_target: f64,
    /// max |streamed − batch `predict`| over the estimated windows, the
    /// batch path normalised on the same calibration EMG.
    pub max_stream_batch_difference: f64,
    /// Channel rotation used.
    pub rotation: usize,
    /// Delays of the stream.
    pub latency: StreamLatency,
}
