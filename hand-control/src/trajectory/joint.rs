//! Minimum-jerk trajectories over the coordinates of a hand model.

use hand_kinematics::Model;

use super::minimum_jerk::MinimumJerk;
use crate::error::{check_len, invalid, Result};

/// A [`MinimumJerk`] over the nq coordinates of a model whose postures
/// respect the model's joint limits, with errors naming coordinates.
///
/// Only the postures are checked at construction; the spline through via
/// points can overshoot between them, which [`Self::check_path_limits`]
/// detects from the exact extremes of each segment.
///
/// ```
/// use hand_control::trajectory::JointTrajectory;
/// use hand_kinematics::builtin;
///
/// let model = builtin::seed_hand()?;
/// let open = vec![0.0; model.nq()];
/// let mut closed = open.clone();
/// closed[5] = 1.2; // index_j2
/// let grasp = JointTrajectory::rest_to_rest(&model, &open, &closed, 0.0, 1.0)?;
/// let (mut q, mut qd, mut qdd) = (vec![0.0; 20], vec![0.0; 20], vec![0.0; 20]);
/// grasp.trajectory().sample(0.5, &mut q, &mut qd, &mut qdd)?;
/// assert!((q[5] - 0.6).abs() < 1e-12);
///
/// let mut too_far = open.clone();
/// too_far[5] = 2.0; // beyond 90°
/// let err = JointTrajectory::rest_to_rest(&model, &open, &too_far, 0.0, 1.0).unwrap_err();
/// assert!(err.to_string().contains("index_j2"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct JointTrajectory {
    trajectory: MinimumJerk,
    names: Vec<String>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    velocity_limits: Vec<f64>,
}

impl JointTrajectory {
    /// From posture `start` at `t0` to `goal` at `t0 + duration`, rest to
    /// rest.
    pub fn rest_to_rest(
        model: &Model,
        start: &[f64],
        goal: &[f64],
        t0: f64,
        duration: f64,
    ) -> Result<Self> {
        check_postures(model, &[start, goal])?;
        let trajectory = MinimumJerk::rest_to_rest(start, goal, t0, duration)?;
        Ok(Self::wrap(model, trajectory))
    }

    /// Through `postures[k]` (each of length nq, within the model's joint
    /// limits) at `times[k]`, at rest at both ends.
    pub fn through_postures<P: AsRef<[f64]>>(
        model: &Model,
        times: &[f64],
        postures: &[P],
    ) -> Result<Self> {
        let refs: Vec<&[f64]> = postures.iter().map(AsRef::as_ref).collect();
        check_postures(model, &refs)?;
        let trajectory = MinimumJerk::through_waypoints(times, &refs)?;
        Ok(Self::wrap(model, trajectory))
    }

    /// The trajectory with the model's coordinate names and limits.
    fn wrap(model: &Model, trajectory: MinimumJerk) -> Self {
        let coordinates = model.coordinates();
        Self {
            trajectory,
            names: coordinates
                .iter()
                .enumerate()
                .map(|(i, c)| format!("coordinate q{i} ({})", c.name))
                .collect(),
            lower: coordinates.iter().map(|c| c.limits.lower).collect(),
            upper: coordinates.iter().map(|c| c.limits.upper).collect(),
            velocity_limits: coordinates.iter().map(|c| c.limits.velocity).collect(),
        }
    }

    /// Refuses the trajectory when a coordinate's speed exceeds the model's
    /// velocity limit (`JointLimits::velocity`, ∞ when unknown) or its
    /// acceleration exceeds `a_max[i]` (> 0, ∞ for none); the error names
    /// the coordinate, the time and the value.
    pub fn check_limits(&self, a_max: &[f64]) -> Result<()> {
        self.trajectory
            .check_limits_named(&self.velocity_limits, a_max, &self.names)
    }

    /// Refuses the trajectory when a coordinate leaves its position limits
    /// anywhere between the postures (the exact extremes of each quintic).
    pub fn check_path_limits(&self) -> Result<()> {
        for (i, (lo, hi)) in self.trajectory.position_ranges().into_iter().enumerate() {
            if lo < self.lower[i] || hi > self.upper[i] {
                return Err(invalid(
                    format!("the path of {}", self.names[i]),
                    format!(
                        "it spans [{lo}, {hi}], outside its limits [{}, {}]",
                        self.lower[i], self.upper[i]
                    ),
                )
                .into());
            }
        }
        Ok(())
    }

    /// The underlying trajectory (d = nq) to sample.
    pub fn trajectory(&self) -> &MinimumJerk {
        &self.trajectory
    }
}

/// Every posture has nq entries within the model's joint limits; errors
/// name `posture k coordinate q{i} ({name})`.
fn check_postures(model: &Model, postures: &[&[f64]]) -> Result<()> {
    let coordinates = model.coordinates();
    for (k, posture) in postures.iter().enumerate() {
        check_len(&format!("posture {k}"), coordinates.len(), posture.len())?;
        for (i, (c, &q)) in coordinates.iter().zip(posture.iter()).enumerate() {
            let (lo, hi) = (c.limits.lower, c.limits.upper);
            if !(lo..=hi).contains(&q) {
                return Err(invalid(
                    format!("posture {k} coordinate q{i} ({})", c.name),
                    format!("{q} is outside its limits [{lo}, {hi}]"),
                )
                .into());
            }
        }
    }
    Ok(())
}
