//! Paper 001's accuracy figure ([`fingertip_rmse`]).

use hand_control::trajectory::JointTrajectory;
use hand_dynamics::Trajectory;
use hand_kinematics::{forward_kinematics, Data, Model};

use crate::error::{ExperimentError, Result};

/// The RMSE (m) of each simulated fingertip against the forward kinematics
/// of the reference posture,
/// RMSE_f = √(1/K Σ_k ‖p_f(q_k) − p_f(q_d(t_k))‖²) over the K samples of
/// `run`, `reference` sampled at the run's times; in the model's finger
/// order.
pub fn fingertip_rmse(
    model: &Model,
    run: &Trajectory,
    reference: &JointTrajectory,
) -> Result<Vec<f64>> {
    let n = model.nq();
    let (mut q_d, mut qd_d, mut qdd_d) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut simulated, mut desired) = (Data::new(model), Data::new(model));
    let mut sums = vec![0.0; model.fingers().len()];
    let kinematics = |source| ExperimentError::Kinematics {
        input: "trajectory",
        source,
    };
    for (&t, q) in run.time.iter().zip(&run.q) {
        reference
            .trajectory()
            .sample(t, &mut q_d, &mut qd_d, &mut qdd_d)
            .map_err(ExperimentError::control("min_jerk"))?;
        forward_kinematics(model, &mut simulated, q).map_err(kinematics)?;
        forward_kinematics(model, &mut desired, &q_d).map_err(kinematics)?;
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
