//! The inputs of [`run_current_grasp`](super::run_current_grasp).

use super::CalibrationChoice;

/// The configuration of [`run_current_grasp`](super::run_current_grasp).
/// Errors name the field (`force`, `object_distance`, …) or the stage
/// (`calibration`, `simulation`).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct CurrentGraspConfig {
    /// The finger whose first joint closes.
    pub finger: String,
    /// Desired grasp force F_d (N), ≥ 0.
    pub force: f64,
    /// Object stiffness k (N/m), > 0.
    pub stiffness: f64,
    /// Object damping c (N·s/m), ≥ 0.
    pub damping: f64,
    /// Fingertip arc length (mm) from the start posture to the surface, > 0.
    pub object_distance_mm: f64,
    /// The force and speed laws of the loop.
    pub calibration: CalibrationChoice,
    /// Run length (s), > 0.
    pub duration: f64,
    /// When the release is commanded (s), > 0.
    pub release_at: f64,
    /// Current sensor noise σ (mA), ≥ 0.
    pub noise_ma: f64,
    /// Seed of the sensor noise.
    pub seed: u64,
    /// Gravity on (off: the finger runs at the calibration's no-load
    /// condition).
    pub gravity: bool,
}

impl Default for CurrentGraspConfig {
    /// The index finger, F_d = 1 N on a foam-like object (2·10³ N/m,
    /// 20 N·s/m) 40 mm away, the plant's calibration, 3 s with the release
    /// at 2.5 s, 3 mA of noise (seed 1), gravity on.
    fn default() -> Self {
        Self {
            finger: "index".into(),
            force: 1.0,
            stiffness: 2e3,
            damping: 20.0,
            object_distance_mm: 40.0,
            calibration: CalibrationChoice::Plant,
            duration: 3.0,
            release_at: 2.5,
            noise_ma: 3.0,
            seed: 1,
            gravity: true,
        }
    }
}
