//! Contact detection from the drive current: the jump of the motor current
//! when a closing finger meets an object (the detector of paper 003's
//! grasp loop, [`super::CurrentFeedbackGrasp`]).

use hand_check::{check_finite_value, check_positive, invalid};
use serde::{Deserialize, Serialize};

use crate::error::Result;

/// What [`ContactDetector::update`] concluded from a current sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum DetectorState {
    /// Still learning the free-motion current from the first samples.
    Warmup,
    /// Moving freely: no jump above the free-motion current.
    FreeMotion,
    /// Contact: the current jumped above the free-motion current (latched).
    Contact,
}

/// Contact detection from the drive current, as the paper's grasp loop
/// does: while the finger closes freely the current sits at its no-load
/// level Ī; touching an object loads the motor and the current jumps.
///
/// - The first `warmup_samples` samples are skipped (the inrush current of
///   the motor start; state [`DetectorState::Warmup`]); the next one sets Ī.
/// - Afterwards a sample I_k is a jump when I_k − Ī > ΔI (`jump_threshold`,
///   A). Samples that are not jumps update the free-motion estimate
///   Ī ← Ī + λ (I_k − Ī) with `smoothing` λ ∈ (0, 1], so a slow drift of the
///   no-load current (voltage, temperature) is followed; jumps do not.
/// - Contact is declared after `confirm_samples` consecutive jumps (a
///   debounce against single noisy samples) and stays latched until
///   [`ContactDetector::reset`].
///
/// ```
/// use hand_control::current_feedback::{ContactDetector, DetectorState};
/// let mut d = ContactDetector::new(0.05, 0.1, 3, 2).unwrap();
/// let stream = [0.30, 0.16, 0.16, 0.16, 0.17, 0.26, 0.27];
/// let states: Vec<_> = stream.iter().map(|&i| d.update(i).unwrap()).collect();
/// assert_eq!(states[4], DetectorState::FreeMotion);
/// assert_eq!(states[5], DetectorState::FreeMotion); // first jump, not confirmed
/// assert_eq!(states[6], DetectorState::Contact);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactDetector {
    jump_threshold: f64,
    smoothing: f64,
    warmup_samples: usize,
    confirm_samples: usize,
    baseline: f64,
    initialised: bool,
    seen: usize,
    consecutive_jumps: usize,
    contact: bool,
}

impl ContactDetector {
    /// A detector with jump threshold ΔI (A, > 0), smoothing λ ∈ (0, 1],
    /// `warmup_samples` ≥ 1 and `confirm_samples` ≥ 1.
    pub fn new(
        jump_threshold: f64,
        smoothing: f64,
        warmup_samples: usize,
        confirm_samples: usize,
    ) -> Result<Self> {
        check_positive("contact jump threshold", jump_threshold)?;
        if !(smoothing > 0.0 && smoothing <= 1.0) {
            return Err(invalid(
                "contact baseline smoothing",
                format!("{smoothing} is not in (0, 1]"),
            )
            .into());
        }
        if warmup_samples == 0 {
            return Err(invalid("contact warmup samples", "must be at least 1").into());
        }
        if confirm_samples == 0 {
            return Err(invalid("contact confirm samples", "must be at least 1").into());
        }
        Ok(Self {
            jump_threshold,
            smoothing,
            warmup_samples,
            confirm_samples,
            baseline: 0.0,
            initialised: false,
            seen: 0,
            consecutive_jumps: 0,
            contact: false,
        })
    }

    /// Feeds one current sample (A); errors on NaN/∞.
    pub fn update(&mut self, current: f64) -> Result<DetectorState> {
        check_finite_value("drive current sample", current)?;
        if self.contact {
            return Ok(DetectorState::Contact);
        }
        if self.seen < self.warmup_samples {
            self.seen += 1;
            return Ok(DetectorState::Warmup);
        }
        if !self.initialised {
            self.initialised = true;
            self.baseline = current;
            return Ok(DetectorState::FreeMotion);
        }
        if current - self.baseline > self.jump_threshold {
            self.consecutive_jumps += 1;
            if self.consecutive_jumps >= self.confirm_samples {
                self.contact = true;
                return Ok(DetectorState::Contact);
            }
        } else {
            self.consecutive_jumps = 0;
            self.baseline += self.smoothing * (current - self.baseline);
        }
        Ok(DetectorState::FreeMotion)
    }

    /// The free-motion current estimate Ī (A; 0 until set after the warm-up).
    pub fn baseline(&self) -> f64 {
        self.baseline
    }

    /// True once contact has been declared.
    pub fn in_contact(&self) -> bool {
        self.contact
    }

    /// Forgets the baseline and the contact (start of a new closing motion).
    pub fn reset(&mut self) {
        self.baseline = 0.0;
        self.initialised = false;
        self.seen = 0;
        self.consecutive_jumps = 0;
        self.contact = false;
    }
}
