//! Paper 001's accuracy figure: the RMSE of each simulated fingertip
//! against the forward kinematics of the reference posture,
//! RMSE_f = √(1/K Σ_k ‖p_f(q_k) − p_f(q_d(t_k))‖²) over the K recorded
//! samples.

use hand_control::trajectory::JointTrajectory;
use hand_dynamics::Trajectory;
use hand_kinematics::{forward_kinematics, Data, Model};

use crate::error::{CliError, CliResult};

/// RMSE_f (m) per finger, in the model's finger order, of `run` against
/// `reference` sampled at the run's times.
pub fn fingertip_rmse(
    model: &Model,
    run: &Trajectory,
    reference: &JointTrajectory,
) -> CliResult<Vec<f64>> {
    let n = model.nq();
    let (mut q_d, mut qd_d, mut qdd_d) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut simulated, mut desired) = (Data::new(model), Data::new(model));
    let mut sums = vec![0.0; model.fingers().len()];
    for (&t, q) in run.time.iter().zip(&run.q) {
        reference
            .trajectory()
            .sample(t, &mut q_d, &mut qd_d, &mut qdd_d)
            .map_err(|e| CliError::control("--min-jerk", e))?;
        forward_kinematics(model, &mut simulated, q)?;
        forward_kinematics(model, &mut desired, &q_d)?;
        for (sum, finger) in sums.iter_mut().zip(model.fingers()) {
            let f = finger.tip_frame;
            *sum += (simulated.frame_poses[f].translation.vector
                - desired.frame_poses[f].translation.vector)
                .norm_squared();
        }
    }
    let samples = run.time.len().max(1) as f64;
    Ok(sums.iter().map(|s| (s / samples).sqrt()).collect())
}
