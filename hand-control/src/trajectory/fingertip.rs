//! Minimum-jerk trajectories of a fingertip position in ℝ³.

use nalgebra::Vector3;

use super::minimum_jerk::MinimumJerk;
use crate::error::Result;

/// A fingertip's reference at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingertipState {
    /// Position p (m, in the frame of the waypoints, usually the palm).
    pub position: Vector3<f64>,
    /// Velocity ṗ (m/s).
    pub velocity: Vector3<f64>,
    /// Acceleration p̈ (m/s²).
    pub acceleration: Vector3<f64>,
}

/// A 3-D [`MinimumJerk`] path of a fingertip position, each axis an
/// independent minimum-jerk curve: p(s) = p₀ + (p₁ − p₀)(10 s³ − 15 s⁴ + 6 s⁵)
/// from rest to rest, a straight line in space; through via points the C⁴
/// quintic spline at the given times.
///
/// ```
/// use hand_control::trajectory::FingertipTrajectory;
/// use nalgebra::Vector3;
///
/// let start = Vector3::new(0.10, 0.0, 0.05);
/// let goal = Vector3::new(0.12, 0.01, 0.02);
/// let reach = FingertipTrajectory::rest_to_rest(&start, &goal, 0.0, 0.8)?;
/// let mid = reach.sample(0.4)?;
/// assert!((mid.position - (start + goal) / 2.0).norm() < 1e-12);
/// assert!(reach.sample(2.0)?.velocity.norm() < 1e-12); // at rest after the end
/// # Ok::<(), hand_control::ControlError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct FingertipTrajectory {
    trajectory: MinimumJerk,
}

impl FingertipTrajectory {
    /// From `start` at `t0` to `goal` at `t0 + duration`, rest to rest.
    pub fn rest_to_rest(
        start: &Vector3<f64>,
        goal: &Vector3<f64>,
        t0: f64,
        duration: f64,
    ) -> Result<Self> {
        Ok(Self {
            trajectory: MinimumJerk::rest_to_rest(start.as_slice(), goal.as_slice(), t0, duration)?,
        })
    }

    /// Through `waypoints[k]` at `times[k]`, at rest at both ends (errors as
    /// in [`MinimumJerk::through_waypoints`]).
    pub fn through_waypoints(times: &[f64], waypoints: &[Vector3<f64>]) -> Result<Self> {
        let points: Vec<[f64; 3]> = waypoints.iter().map(|p| [p.x, p.y, p.z]).collect();
        Ok(Self {
            trajectory: MinimumJerk::through_waypoints(times, &points)?,
        })
    }

    /// The reference at t (clamped into the trajectory's time span),
    /// without allocating.
    pub fn sample(&self, t: f64) -> Result<FingertipState> {
        let (mut p, mut v, mut a) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        self.trajectory.sample(t, &mut p, &mut v, &mut a)?;
        Ok(FingertipState {
            position: Vector3::from(p),
            velocity: Vector3::from(v),
            acceleration: Vector3::from(a),
        })
    }

    /// Refuses the path when the speed of an axis exceeds `v_max` (m/s) or
    /// its acceleration `a_max` (m/s²) (axes named `fingertip x/y/z`).
    pub fn check_limits(&self, v_max: f64, a_max: f64) -> Result<()> {
        let names = ["x", "y", "z"].map(|axis| format!("fingertip {axis}"));
        self.trajectory
            .check_limits_named(&[v_max; 3], &[a_max; 3], &names)
    }

    /// The underlying 3-D trajectory.
    pub fn trajectory(&self) -> &MinimumJerk {
        &self.trajectory
    }
}
