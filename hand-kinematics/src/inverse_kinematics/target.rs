//! What the IK solver is asked to reach: a frame position, optionally a
//! frame orientation, with a weight.

use hand_check::InputError;
use nalgebra::{UnitQuaternion, Vector3};

use crate::Pose;

use crate::error::{check_finite, KinematicsError, Result};
use crate::model::Model;

/// One IK target: frame `frame` should reach `position` (world frame, m) and,
/// when `orientation` is set, the world orientation `orientation`.
///
/// Its share of the cost is
/// `w · (‖p* − p(q)‖² + s² ‖log(R* R(q)ᵀ)‖²) / 2`, with `w = weight` and
/// `s = IkOptions::orientation_weight` (the orientation term only for
/// full-pose targets). A zero weight removes the target's pull on the
/// solution and excludes it from the convergence test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkTarget {
    /// Index of the frame (e.g. a fingertip, [`crate::Finger::tip_frame`]).
    pub frame: usize,
    /// Desired world position of the frame origin (m).
    pub position: Vector3<f64>,
    /// Desired world orientation of the frame, `None` for a position-only target.
    pub orientation: Option<UnitQuaternion<f64>>,
    /// Relative weight w ≥ 0 of this target in the cost.
    pub weight: f64,
}

impl IkTarget {
    /// A position-only target of weight 1.
    pub fn position(frame: usize, position: Vector3<f64>) -> Self {
        Self {
            frame,
            position,
            orientation: None,
            weight: 1.0,
        }
    }

    /// A full-pose (position and orientation) target of weight 1.
    pub fn pose(frame: usize, pose: &Pose) -> Self {
        Self {
            frame,
            position: pose.translation.vector,
            orientation: Some(UnitQuaternion::from_rotation_matrix(&pose.rotation)),
            weight: 1.0,
        }
    }

    /// The same target with weight `weight`.
    pub fn with_weight(mut self, weight: f64) -> Self {
        self.weight = weight;
        self
    }

    /// Checks the target against `model`: an existing frame, finite
    /// position, a finite unit quaternion and a finite weight ≥ 0.
    /// `index` is the target's position in the slice, used in messages.
    pub(crate) fn validate(&self, model: &Model, index: usize) -> Result<()> {
        model.check_frame(self.frame)?;
        // Messages are formatted only on failure: validation runs inside the
        // allocation-free solve.
        if self.position.iter().any(|v| !v.is_finite()) {
            check_finite(
                &format!("position of IK target {index}"),
                self.position.as_slice(),
            )?;
        }
        if let Some(r) = &self.orientation {
            let norm = r.coords.norm();
            if !(norm - 1.0).abs().le(&1e-6) {
                let what = format!("orientation of IK target {index}");
                check_finite(&what, r.coords.as_slice())?;
                return Err(KinematicsError::Input(InputError::InvalidParameter {
                    what,
                    reason: format!("quaternion norm {norm} is not 1"),
                }));
            }
        }
        if !(self.weight.is_finite() && self.weight >= 0.0) {
            return Err(KinematicsError::Input(InputError::InvalidParameter {
                what: format!("weight of IK target {index}"),
                reason: format!("{} must be finite and ≥ 0", self.weight),
            }));
        }
        Ok(())
    }
}
