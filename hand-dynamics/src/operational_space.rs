//! Operational-space (task-space) dynamics of one fingertip, for the
//! workspace controller.

use hand_check::InputError;
use hand_kinematics::{
    forward_kinematics_velocity, frame_jacobian, frame_jacobian_time_variation, Finger, Model,
};
use nalgebra::{DMatrix, DVector, Matrix6xX};

use crate::error::{check_vector, DynamicsError, Result};
use crate::{coriolis_matrix, crba, gravity, DynamicsData};

/// Relative singularity tolerance of the exact form: J counts as singular
/// when σ_min(J) ≤ `SINGULAR_TOLERANCE` · σ_max(J) (or J = 0).
pub(crate) const SINGULAR_TOLERANCE: f64 = 1e-9;

/// Which rows of the fingertip Jacobian form the task.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskSpace {
    /// The tip position: rows 0..3 (linear, world-aligned), x ∈ ℝ³.
    Translation,
    /// Position and orientation: all 6 rows [linear; angular].
    Full,
}

impl TaskSpace {
    /// Number of task coordinates (3 or 6).
    pub fn rows(self) -> usize {
        match self {
            TaskSpace::Translation => 3,
            TaskSpace::Full => 6,
        }
    }

    pub(crate) fn name(self) -> &'static str {
        match self {
            TaskSpace::Translation => "translational",
            TaskSpace::Full => "full",
        }
    }
}

/// How J⁻¹ is applied.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Inversion {
    /// J⁻¹ itself, through LU solves of J and Jᵀ (no inverse is formed);
    /// `Err(Singular)` when σ_min(J) ≤ 10⁻⁹ · σ_max(J).
    Exact,
    /// J⁻¹ replaced by the damped least-squares inverse
    /// J_λ⁺ = Jᵀ (J Jᵀ + λ² 1)⁻¹ (Cholesky solve), which maps each singular
    /// value σ of J to σ / (σ² + λ²) ≤ 1 / (2λ): finite at every posture,
    /// singular ones included, and → J⁻¹ as λ → 0 where J is regular.
    /// λ > 0 has the units of J's entries (m/rad for [`TaskSpace::Translation`]);
    /// a few mm (λ ≈ 1e-3..1e-2) suits a finger of ~0.1 m. The damped terms
    /// no longer satisfy Jᵀ D_x J = D exactly.
    Damped {
        /// Damping λ (> 0, finite).
        lambda: f64,
    },
}

/// What to compute: a finger, a task space and an inversion.
#[derive(Debug, Clone, PartialEq)]
pub struct OperationalTask {
    /// Name of the finger (its tip frame is the operational point).
    pub finger: String,
    /// Rows of the Jacobian that form the task.
    pub space: TaskSpace,
    /// Exact or damped J⁻¹.
    pub inversion: Inversion,
}

impl OperationalTask {
    /// The exact form for `finger`.
    pub fn exact(finger: &str, space: TaskSpace) -> Self {
        Self {
            finger: finger.to_string(),
            space,
            inversion: Inversion::Exact,
        }
    }

    /// The damped form for `finger` with damping `lambda`.
    pub fn damped(finger: &str, space: TaskSpace, lambda: f64) -> Self {
        Self {
            finger: finger.to_string(),
            space,
            inversion: Inversion::Damped { lambda },
        }
    }
}

/// Operational-space terms of one fingertip (k = the finger's coordinate
/// count = task dimension).
#[derive(Debug, Clone, PartialEq)]
pub struct OperationalSpace {
    /// The finger's independent coordinates (ascending), the columns of J.
    pub coordinates: Vec<usize>,
    /// J: task rows of the tip Jacobian, finger columns (k × k).
    pub jacobian: DMatrix<f64>,
    /// J̇ at (q, q̇), same rows and columns (k × k).
    pub jacobian_dot: DMatrix<f64>,
    /// D_x = J⁻ᵀ D J⁻¹ (k × k, symmetrised: ½ (A + Aᵀ) of the computed A).
    pub mass: DMatrix<f64>,
    /// C_x = J⁻ᵀ (C − D J⁻¹ J̇) J⁻¹ (k × k).
    pub coriolis: DMatrix<f64>,
    /// G_x = J⁻ᵀ G (length k).
    pub gravity: DVector<f64>,
    /// F_x = J⁻ᵀ τ_f (length k).
    pub force: DVector<f64>,
}

/// The operational-space terms D_x, C_x, G_x, F_x of `task` at (q, q̇) for
/// joint torques τ (all of length nq; only the finger's entries of τ enter F_x),
/// with J⁻¹ exact or damped (see [`Inversion`]).
///
/// Errors: unknown finger; a task Jacobian that is not square (task rows ≠
/// the finger's coordinate count), naming the finger and both sizes; q, q̇,
/// τ of wrong length or not finite; λ not finite and positive; and, for the
/// exact form, `Singular` naming the finger when σ_min(J) ≤
/// 10⁻⁹ · σ_max(J).
///
/// For a finger with k coordinates q_f and a square k × k tip Jacobian J
/// (translational, 3 rows, or full, 6 rows; restricted to q_f), the joint-space
/// dynamics D q̈_f + C q̇_f + G = τ_f become, with ẋ = J q̇_f and
/// ẍ = J q̈_f + J̇ q̇_f,
///
/// D_x ẍ + C_x ẋ + G_x = F_x,
///
/// D_x = J⁻ᵀ D J⁻¹, C_x = J⁻ᵀ (C − D J⁻¹ J̇) J⁻¹, G_x = J⁻ᵀ G, F_x = J⁻ᵀ τ_f.
///
/// D, C and G are the rows and columns of the finger's coordinates in M
/// ([`crate::crba()`]), C ([`crate::coriolis_matrix()`]) and G ([`crate::gravity()`]).
/// They are the finger's whole dynamics when the finger is its own branch of
/// a fixed palm (M and C have no entries between the finger's coordinates and
/// the others), as on every built-in hand; otherwise they describe the finger
/// with the other coordinates' accelerations and velocities ignored.
///
/// Not a hot path: every call allocates a few small k × k matrices and one
/// 6 × nq Jacobian pair.
///
/// Tasks of fewer rows than the finger has coordinates (a 3-D position task
/// on a 4-joint finger) are handled by [`crate::TaskDynamics`], Khatib's
/// dynamically consistent form, which equals this one when J is square.
pub fn operational_space(
    model: &Model,
    data: &mut DynamicsData,
    task: &OperationalTask,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<OperationalSpace> {
    let finger = find_finger(model, &task.finger)?;
    let rows = task.space.rows();
    let k = finger.coordinates.len();
    if rows != k {
        return Err(DynamicsError::Unsupported(format!(
            "operational space of finger `{}`: the {} Jacobian is {rows} × {k} \
             ({rows} task rows, {k} coordinates); it must be square \
             (TaskDynamics takes fewer task rows than coordinates)",
            finger.name,
            task.space.name()
        )));
    }
    if let Inversion::Damped { lambda } = task.inversion {
        if !(lambda.is_finite() && lambda > 0.0) {
            return Err(InputError::InvalidParameter {
                what: format!("damping λ of finger `{}`", finger.name),
                reason: format!("{lambda} is not finite and positive"),
            }
            .into());
        }
    }
    check_vector(model, "q", q)?;
    check_vector(model, "qd", qd)?;
    check_vector(model, "tau", tau)?;

    let coords = &finger.coordinates;
    let block = |m: &DMatrix<f64>| DMatrix::from_fn(k, k, |r, c| m[(coords[r], coords[c])]);
    let d = block(crba(model, data, q)?);
    let c = block(coriolis_matrix(model, data, q, qd)?);
    let g_full = gravity(model, data, q)?;
    let g = DVector::from_fn(k, |r, _| g_full[coords[r]]);
    let t = DVector::from_fn(k, |r, _| tau[coords[r]]);

    let nq = model.nq();
    let (mut j6, mut jd6) = (Matrix6xX::zeros(nq), Matrix6xX::zeros(nq));
    forward_kinematics_velocity(model, &mut data.kinematics, q, qd)?;
    frame_jacobian(model, &data.kinematics, finger.tip_frame, &mut j6)?;
    frame_jacobian_time_variation(model, &data.kinematics, finger.tip_frame, &mut jd6)?;
    let j = DMatrix::from_fn(k, k, |r, col| j6[(r, coords[col])]);
    let jd = DMatrix::from_fn(k, k, |r, col| jd6[(r, coords[col])]);

    let inverse = TaskInverse::new(&j, task, &finger.name)?;
    let a = inverse.left(&inverse.right(&d));
    let mass = (&a + a.transpose()) * 0.5;
    let coriolis = inverse.left(&inverse.right(&(&c - &d * inverse.apply(&jd))));
    let gravity = inverse.left(&DMatrix::from_column_slice(k, 1, g.as_slice()));
    let force = inverse.left(&DMatrix::from_column_slice(k, 1, t.as_slice()));
    Ok(OperationalSpace {
        coordinates: coords.clone(),
        jacobian: j,
        jacobian_dot: jd,
        mass,
        coriolis,
        gravity: gravity.column(0).into_owned(),
        force: force.column(0).into_owned(),
    })
}

pub(crate) fn find_finger<'m>(model: &'m Model, name: &str) -> Result<&'m Finger> {
    model
        .fingers()
        .iter()
        .find(|f| f.name == name)
        .ok_or_else(|| {
            let names: Vec<&str> = model.fingers().iter().map(|f| f.name.as_str()).collect();
            InputError::InvalidParameter {
                what: format!("finger `{name}`"),
                reason: format!("the model has the fingers [{}]", names.join(", ")),
            }
            .into()
        })
}

/// J⁻¹ (exact, by LU factors of J and Jᵀ) or J_λ⁺ (damped, formed once by a
/// Cholesky solve), applied as J⁻¹ X, X J⁻¹ and J⁻ᵀ X.
enum TaskInverse {
    Exact {
        lu: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
        lu_t: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    },
    Damped {
        pinv: DMatrix<f64>,
    },
}

impl TaskInverse {
    fn new(j: &DMatrix<f64>, task: &OperationalTask, finger: &str) -> Result<Self> {
        let singular = |detail: String| {
            DynamicsError::Singular(format!(
                "the {} Jacobian of finger `{finger}` ({detail})",
                task.space.name()
            ))
        };
        match task.inversion {
            Inversion::Exact => {
                let sv = j.singular_values();
                let (lo, hi) = (sv.min(), sv.max());
                if hi == 0.0 || lo <= SINGULAR_TOLERANCE * hi || !lo.is_finite() {
                    return Err(singular(format!("σ_min / σ_max = {:e}", lo / hi)));
                }
                Ok(TaskInverse::Exact {
                    lu: j.clone().lu(),
                    lu_t: j.transpose().lu(),
                })
            }
            Inversion::Damped { lambda } => {
                let k = j.nrows();
                let w = j * j.transpose() + DMatrix::identity(k, k) * (lambda * lambda);
                let chol = w
                    .cholesky()
                    .ok_or_else(|| singular(format!("J Jᵀ + λ² 1 with λ = {lambda}")))?;
                // J_λ⁺ = Jᵀ W⁻¹ = (W⁻¹ J)ᵀ, W symmetric.
                Ok(TaskInverse::Damped {
                    pinv: chol.solve(j).transpose(),
                })
            }
        }
    }

    /// J⁻¹ X.
    fn apply(&self, x: &DMatrix<f64>) -> DMatrix<f64> {
        match self {
            // `new` checked σ_min > 0, so the LU solve succeeds.
            TaskInverse::Exact { lu, .. } => lu.solve(x).unwrap_or_else(|| x * f64::NAN),
            TaskInverse::Damped { pinv } => pinv * x,
        }
    }

    /// J⁻ᵀ X.
    fn left(&self, x: &DMatrix<f64>) -> DMatrix<f64> {
        match self {
            TaskInverse::Exact { lu_t, .. } => lu_t.solve(x).unwrap_or_else(|| x * f64::NAN),
            TaskInverse::Damped { pinv } => pinv.transpose() * x,
        }
    }

    /// X J⁻¹ = (J⁻ᵀ Xᵀ)ᵀ.
    fn right(&self, x: &DMatrix<f64>) -> DMatrix<f64> {
        self.left(&x.transpose()).transpose()
    }
}
