//! The task of one finger under the RBF controller and its nominal task
//! dynamics D_x, C_x, G_x (for the offline fit and the default gains).

use hand_dynamics::{coriolis_matrix, crba, gravity, DynamicsData, TaskDynamics, TaskSpace};
use hand_kinematics::Model;

use crate::error::{invalid, Result};

/// What the controller regulates on a finger of k coordinates.
///
/// - k ≥ 3: the fingertip position x ∈ ℝ³ (world frame, m), with
///   ẋ = J q̇ and τ_f = Jᵀ F_x over the linear rows J of the fingertip
///   Jacobian; for k > 3 the redundant coordinates are held by the
///   null-space posture term.
/// - k ≤ 2 (a one-motor coupled finger such as the biomimetic hand's
///   index, or a 2-DOF thumb): x is the finger's coordinates themselves,
///   x = q_f ∈ ℝᵏ (rad or m), J = 1, F_x = τ_f, and the reference is the
///   joint part (q_d, q̇_d, q̈_d) of [`crate::Reference`]. A 3-D tip task is
///   impossible there (J has rank k < 3), and the coordinate is exactly what
///   the paper's motor encoder measures (its 1-D tip path is a monotone
///   reparametrisation of it).
#[derive(Debug, Clone)]
pub(crate) enum Task {
    Tip(Box<TaskDynamics>),
    Joint,
}

impl Task {
    pub(crate) fn new(model: &Model, finger: usize) -> Result<Self> {
        let f = &model.fingers()[finger];
        Ok(if f.coordinates.len() >= 3 {
            Self::Tip(Box::new(TaskDynamics::new(
                model,
                &f.name,
                TaskSpace::Translation,
            )?))
        } else {
            Self::Joint
        })
    }

    /// Task dimension m (3, or k for a joint task).
    pub(crate) fn rows(&self, k: usize) -> usize {
        match self {
            Self::Tip(_) => 3,
            Self::Joint => k,
        }
    }

    /// The nominal D_x (m × m, row-major), C_x (m × m) and G_x (m) of the
    /// model at (q, q̇) into the three slices. For a tip task these are
    /// Khatib's dynamically consistent Λ, C_x = J̄ᵀ C J̄ − Λ J̇ J̄ and
    /// p = J̄ᵀ G of [`TaskDynamics`]; for a joint task the finger's blocks
    /// of M, C and G. Errors at singular postures.
    pub(crate) fn nominal(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        coords: &[usize],
        q: &[f64],
        qd: &[f64],
        out: (&mut [f64], &mut [f64], &mut [f64]),
    ) -> Result<()> {
        let (d, c, g) = out;
        match self {
            Self::Tip(task) => {
                let zeros = vec![0.0; model.nq()];
                task.compute(model, data, q, qd, &zeros)?;
                for r in 0..3 {
                    g[r] = task.gravity()[r];
                    for s in 0..3 {
                        d[3 * r + s] = task.mass()[(r, s)];
                        c[3 * r + s] = task.coriolis()[(r, s)];
                    }
                }
            }
            Self::Joint => {
                let k = coords.len();
                let m = crba(model, data, q)?;
                for (r, &a) in coords.iter().enumerate() {
                    for (s, &b) in coords.iter().enumerate() {
                        d[k * r + s] = m[(a, b)];
                    }
                }
                let cm = coriolis_matrix(model, data, q, qd)?;
                for (r, &a) in coords.iter().enumerate() {
                    for (s, &b) in coords.iter().enumerate() {
                        c[k * r + s] = cm[(a, b)];
                    }
                }
                let gv = gravity(model, data, q)?;
                for (r, &a) in coords.iter().enumerate() {
                    g[r] = gv[a];
                }
            }
        }
        if d.iter()
            .chain(c.iter())
            .chain(g.iter())
            .all(|v| v.is_finite())
        {
            Ok(())
        } else {
            Err(invalid("nominal task dynamics", "not finite").into())
        }
    }
}

/// Largest eigenvalue of a symmetric m × m matrix (m ≤ 3, row-major).
pub(crate) fn largest_eigenvalue(d: &[f64], m: usize) -> f64 {
    let matrix = nalgebra::DMatrix::from_row_slice(m, m, d);
    matrix.symmetric_eigenvalues().max()
}
