//! Per-joint debouncing of glove targets against tremor jitter.

use crate::error::{check_non_negative, check_non_negative_entries, check_slice, Result};

/// Per joint, a target that changes only when the mapped reading moves
/// by more than a threshold from the last accepted value (paper 000: 5°):
///
/// accepted_j ← y_j  if |y_j − accepted_j| > threshold_j, else unchanged.
///
/// The first sample is accepted as is. A deliberate move is followed
/// within one sample once it exceeds the threshold; jitter below it never
/// moves the target. State lives in buffers allocated at construction.
///
/// ```
/// use hand_control::glove::Debounce;
///
/// let mut debounce = Debounce::new(1, Debounce::DEFAULT_THRESHOLD)?;
/// debounce.apply(&[0.50])?;
/// assert_eq!(debounce.apply(&[0.52])?, 0); // 1.1°: tremor, ignored
/// assert_eq!(debounce.accepted(), &[0.50]);
/// assert_eq!(debounce.apply(&[0.70])?, 1); // 11.5°: followed
/// assert_eq!(debounce.accepted(), &[0.70]);
/// # Ok::<(), hand_control::ControlError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Debounce {
    thresholds: Vec<f64>,
    accepted: Vec<f64>,
    primed: bool,
}

impl Debounce {
    /// The threshold of paper 000: 5° (in rad).
    pub const DEFAULT_THRESHOLD: f64 = 5.0 * std::f64::consts::PI / 180.0;

    /// `joints` joints sharing one `threshold` (rad, ≥ 0; 0 accepts every
    /// change).
    pub fn new(joints: usize, threshold: f64) -> Result<Self> {
        check_non_negative("debounce threshold", threshold)?;
        Self::with_thresholds(&vec![threshold; joints])
    }

    /// One threshold per joint (rad, each ≥ 0); errors name
    /// `debounce threshold[j]`.
    pub fn with_thresholds(thresholds: &[f64]) -> Result<Self> {
        check_non_negative_entries("debounce threshold", thresholds.len(), thresholds)?;
        Ok(Self {
            thresholds: thresholds.to_vec(),
            accepted: vec![0.0; thresholds.len()],
            primed: false,
        })
    }

    /// Feeds one mapped sample (one value per joint, finite); returns how
    /// many joints changed their accepted target. Does not allocate.
    pub fn apply(&mut self, mapped: &[f64]) -> Result<usize> {
        check_slice("debounced targets", self.accepted.len(), mapped)?;
        if !self.primed {
            self.accepted.copy_from_slice(mapped);
            self.primed = true;
            return Ok(mapped.len());
        }
        let mut changed = 0;
        for ((accepted, &y), &threshold) in
            self.accepted.iter_mut().zip(mapped).zip(&self.thresholds)
        {
            if (y - *accepted).abs() > threshold {
                *accepted = y;
                changed += 1;
            }
        }
        Ok(changed)
    }

    /// The accepted targets (zeros before the first sample).
    pub fn accepted(&self) -> &[f64] {
        &self.accepted
    }

    /// Whether a sample has been accepted yet.
    pub fn is_primed(&self) -> bool {
        self.primed
    }

    /// Forgets the accepted targets: the next sample is accepted as is.
    pub fn reset(&mut self) {
        self.primed = false;
        self.accepted.fill(0.0);
    }

    /// Number of joints.
    pub fn len(&self) -> usize {
        self.accepted.len()
    }

    /// Whether there are no joints.
    pub fn is_empty(&self) -> bool {
        self.accepted.is_empty()
    }
}
