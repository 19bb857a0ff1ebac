//! Khatib's dynamically consistent operational-space dynamics of one
//! fingertip, for any task of m ≤ k rows on a finger of k coordinates
//! (a 3-D position task on a 4-joint finger, say), with the null-space
//! projector of the redundant coordinates.

use hand_check::InputError;
use hand_kinematics::{
    cholesky_in_place, cholesky_solve_in_place, forward_kinematics_velocity, frame_jacobian,
    frame_jacobian_time_variation, Model,
};
use nalgebra::{DMatrix, DVector, Matrix6xX};

use crate::error::{check_vector, DynamicsError, Result};
use crate::operational_space::{find_finger, TaskSpace};
use crate::{coriolis_matrix, crba, gravity, DynamicsData};

/// Rank tolerance of [`TaskDynamics::compute`]: J counts as rank-deficient
/// when a pivot of the Cholesky factorisation of Λ⁻¹ = J D⁻¹ Jᵀ is
/// ≤ `RANK_TOLERANCE` × the largest diagonal entry of Λ⁻¹. The pivots lie
/// between the extreme eigenvalues of Λ⁻¹, which scale as the squared
/// singular values of J, so this is roughly σ_min / σ_max ≤ 10⁻⁶ of the
/// D-weighted J.
pub(crate) const RANK_TOLERANCE: f64 = 1e-12;

/// Buffers and results of the dynamically consistent task-space dynamics of
/// one fingertip; the formulas are below.
///
/// ```
/// use hand_dynamics::{DynamicsData, TaskDynamics, TaskSpace};
/// let model = hand_kinematics::builtin::seed_finger().unwrap();
/// let mut data = DynamicsData::new(&model);
/// // A 3-D position task on the 4-coordinate finger: one redundant coordinate.
/// let mut task = TaskDynamics::new(&model, "finger", TaskSpace::Translation).unwrap();
/// let q = [0.1, 0.5, 0.4, 0.3];
/// task.compute(&model, &mut data, &q, &[0.2; 4], &[0.01; 4]).unwrap();
/// let (j, n) = (task.jacobian(), task.null_space_projector());
/// assert!((j * n).amax() < 1e-12); // J N = 0
/// let lambda = task.mass();
/// assert!(lambda.clone().cholesky().is_some()); // Λ ≻ 0
/// ```
///
/// With the finger's blocks D, C, G of M ([`crate::crba()`]), C
/// ([`crate::coriolis_matrix()`]) and G ([`crate::gravity()`]), the task
/// Jacobian J (m × k: the task rows of the tip Jacobian, the finger's
/// columns) and its time derivative J̇, ẋ = J q̇_f and ẍ = J q̈_f + J̇ q̇_f,
/// the joint-space dynamics D q̈_f + C q̇_f + G = τ_f become
///
/// Λ ẍ + μ + p = F,
///
/// - Λ = (J D⁻¹ Jᵀ)⁻¹, the task-space inertia (m × m, symmetric positive
///   definite when J has full row rank m);
/// - J̄ = D⁻¹ Jᵀ Λ, the dynamically consistent generalised inverse of J
///   (k × m, J J̄ = 1);
/// - μ = J̄ᵀ C q̇_f − Λ J̇ q̇_f, the Coriolis and centrifugal force (length m);
/// - p = J̄ᵀ G, the gravity force (length m);
/// - F = J̄ᵀ τ_f, the task force of the joint torques (length m);
/// - N = 1 − J̄ J, the null-space projector (k × k): J N = 0 and N J̄ = 0,
///   and joint torques Nᵀ τ₀ give no task acceleration (J D⁻¹ Nᵀ = 0).
///
/// The equation follows by multiplying ẍ = J D⁻¹ (τ_f − C q̇_f − G) + J̇ q̇_f
/// by Λ and using Λ J D⁻¹ = J̄ᵀ; it holds for every τ_f and every q̇_f,
/// including velocities in the null space.
///
/// Besides the vector μ, [`TaskDynamics::coriolis`] gives the matrix
/// C_x = J̄ᵀ C J̄ − Λ J̇ J̄ (m × m). C_x ẋ = μ when q̇_f = J̄ ẋ (no null-space
/// velocity), and always when m = k; for m < k the null-space part of q̇_f
/// only enters μ. When m = k, J̄ = J⁻¹, N = 0 and the terms are those of
/// [`crate::operational_space()`]: Λ = D_x, C_x, p = G_x, F = F_x.
///
/// As there, D, C and G are the finger's whole dynamics when the finger is
/// its own branch of a fixed palm (every built-in hand); otherwise they
/// describe the finger with the other coordinates held.
///
/// Tasks with more rows than the finger has coordinates (m > k: a 6-D task
/// on a 4-joint finger) have no Λ (J D⁻¹ Jᵀ has rank ≤ k < m) and are refused
/// by [`TaskDynamics::new`].
///
/// Cost: [`TaskDynamics::new`] allocates every buffer (dynamic nalgebra
/// matrices sized m × k, k × k, m × m and a 6 × nq Jacobian pair, since k and
/// m are known only at run time); [`TaskDynamics::compute`] allocates
/// nothing (Cholesky factorisations and solves in place, no inverse of J
/// formed, no SVD).
#[derive(Debug, Clone)]
pub struct TaskDynamics {
    finger: String,
    tip_frame: usize,
    space: TaskSpace,
    coordinates: Vec<usize>,
    jacobian: DMatrix<f64>,
    jacobian_dot: DMatrix<f64>,
    mass: DMatrix<f64>,
    inverse: DMatrix<f64>,
    bias: DVector<f64>,
    coriolis: DMatrix<f64>,
    gravity: DVector<f64>,
    force: DVector<f64>,
    null_space: DMatrix<f64>,
    // Scratch, sized at `new`.
    d_factor: DMatrix<f64>,
    c_block: DMatrix<f64>,
    lambda_factor: DMatrix<f64>,
    d_inv_jt: DMatrix<f64>,
    c_jbar: DMatrix<f64>,
    jd_jbar: DMatrix<f64>,
    velocity: DVector<f64>,
    joint_vector: DVector<f64>,
    task_vector: DVector<f64>,
    j6: Matrix6xX<f64>,
    jd6: Matrix6xX<f64>,
}

impl TaskDynamics {
    /// Buffers for the task `space` (3 translational or 6 full rows) of
    /// finger `finger` of `model`.
    ///
    /// Errors: unknown finger (naming the model's fingers); a task with more
    /// rows m than the finger's coordinates k (naming the finger, m and k),
    /// for which Λ = (J D⁻¹ Jᵀ)⁻¹ does not exist.
    pub fn new(model: &Model, finger: &str, space: TaskSpace) -> Result<Self> {
        let f = find_finger(model, finger)?;
        let (m, k, nq) = (space.rows(), f.coordinates.len(), model.nq());
        if m > k {
            return Err(DynamicsError::Unsupported(format!(
                "task dynamics of finger `{}`: the {} task has {m} rows but the finger \
                 only {k} coordinates, so J D⁻¹ Jᵀ ({m} × {m}) has rank ≤ {k} and no \
                 inverse; use a task of at most {k} rows",
                f.name,
                space.name()
            )));
        }
        Ok(Self {
            finger: f.name.clone(),
            tip_frame: f.tip_frame,
            space,
            coordinates: f.coordinates.clone(),
            jacobian: DMatrix::zeros(m, k),
            jacobian_dot: DMatrix::zeros(m, k),
            mass: DMatrix::zeros(m, m),
            inverse: DMatrix::zeros(k, m),
            bias: DVector::zeros(m),
            coriolis: DMatrix::zeros(m, m),
            gravity: DVector::zeros(m),
            force: DVector::zeros(m),
            null_space: DMatrix::zeros(k, k),
            d_factor: DMatrix::zeros(k, k),
            c_block: DMatrix::zeros(k, k),
            lambda_factor: DMatrix::zeros(m, m),
            d_inv_jt: DMatrix::zeros(k, m),
            c_jbar: DMatrix::zeros(k, m),
            jd_jbar: DMatrix::zeros(m, m),
            velocity: DVector::zeros(k),
            joint_vector: DVector::zeros(k),
            task_vector: DVector::zeros(m),
            j6: Matrix6xX::zeros(nq),
            jd6: Matrix6xX::zeros(nq),
        })
    }

    /// Computes J, J̇, Λ, J̄, μ, C_x, p, F and N at (q, q̇) for the joint
    /// torques τ (all of length nq; only the finger's entries enter F).
    /// Allocates nothing.
    ///
    /// Steps: D = L Lᵀ (Cholesky); W = D⁻¹ Jᵀ by two triangular solves;
    /// Λ⁻¹ = J W (symmetrised) = L_Λ L_Λᵀ; Λ by solves against the identity
    /// (symmetrised); J̄ = W Λ; then the products of the module formulas.
    ///
    /// Errors: q, q̇, τ of wrong length or not finite; a model other than the
    /// one of [`TaskDynamics::new`] (coordinate count); D not positive definite
    /// (`Singular`, naming the finger); J rank-deficient (`Singular`, naming
    /// the finger and the task: a pivot of Λ⁻¹ ≤ 10⁻¹² of its largest
    /// diagonal entry). On error the results are unspecified.
    pub fn compute(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<()> {
        if self.j6.ncols() != model.nq() {
            return Err(InputError::InvalidParameter {
                what: format!("model of the task dynamics of finger `{}`", self.finger),
                reason: format!(
                    "built for {} coordinates, called with a model of {}",
                    self.j6.ncols(),
                    model.nq()
                ),
            }
            .into());
        }
        check_vector(model, "q", q)?;
        check_vector(model, "qd", qd)?;
        check_vector(model, "tau", tau)?;
        let (m, k) = (self.space.rows(), self.coordinates.len());
        let coords = &self.coordinates;

        let full = crba(model, data, q)?;
        for r in 0..k {
            for c in 0..k {
                self.d_factor[(r, c)] = full[(coords[r], coords[c])];
            }
        }
        let full = coriolis_matrix(model, data, q, qd)?;
        for r in 0..k {
            for c in 0..k {
                self.c_block[(r, c)] = full[(coords[r], coords[c])];
            }
        }
        let g = gravity(model, data, q)?;
        for r in 0..k {
            self.joint_vector[r] = g[coords[r]];
            self.velocity[r] = qd[coords[r]];
        }
        forward_kinematics_velocity(model, &mut data.kinematics, q, qd)?;
        frame_jacobian(model, &data.kinematics, self.tip_frame, &mut self.j6)?;
        frame_jacobian_time_variation(model, &data.kinematics, self.tip_frame, &mut self.jd6)?;
        for r in 0..m {
            for (c, &coordinate) in coords.iter().enumerate() {
                self.jacobian[(r, c)] = self.j6[(r, coordinate)];
                self.jacobian_dot[(r, c)] = self.jd6[(r, coordinate)];
            }
        }

        // D = L Lᵀ, W = D⁻¹ Jᵀ.
        if cholesky_relative(&mut self.d_factor, 0.0).is_err() {
            return Err(DynamicsError::Singular(format!(
                "the mass matrix block D of finger `{}`",
                self.finger
            )));
        }
        for r in 0..k {
            for c in 0..m {
                self.d_inv_jt[(r, c)] = self.jacobian[(c, r)];
            }
        }
        cholesky_solve_columns(&self.d_factor, &mut self.d_inv_jt);

        // Λ⁻¹ = J W, factorised; Λ = (Λ⁻¹)⁻¹ by solves against 1.
        self.lambda_factor
            .gemm(1.0, &self.jacobian, &self.d_inv_jt, 0.0);
        symmetrise(&mut self.lambda_factor);
        if let Err(pivot) = cholesky_relative(&mut self.lambda_factor, RANK_TOLERANCE) {
            return Err(DynamicsError::Singular(format!(
                "the {} task Jacobian of finger `{}` is rank-deficient: J D⁻¹ Jᵀ has the \
                 Cholesky pivot {pivot:e} relative to its largest diagonal entry (≤ {:e})",
                self.space.name(),
                self.finger,
                RANK_TOLERANCE
            )));
        }
        self.mass.fill_with_identity();
        cholesky_solve_columns(&self.lambda_factor, &mut self.mass);
        symmetrise(&mut self.mass);

        // J̄ = W Λ.
        self.inverse.gemm(1.0, &self.d_inv_jt, &self.mass, 0.0);

        // p = J̄ᵀ G, F = J̄ᵀ τ_f.
        self.gravity
            .gemv_tr(1.0, &self.inverse, &self.joint_vector, 0.0);
        for r in 0..k {
            self.joint_vector[r] = tau[coords[r]];
        }
        self.force
            .gemv_tr(1.0, &self.inverse, &self.joint_vector, 0.0);

        // μ = J̄ᵀ (C q̇) − Λ (J̇ q̇).
        self.joint_vector
            .gemv(1.0, &self.c_block, &self.velocity, 0.0);
        self.bias
            .gemv_tr(1.0, &self.inverse, &self.joint_vector, 0.0);
        self.task_vector
            .gemv(1.0, &self.jacobian_dot, &self.velocity, 0.0);
        self.bias.gemv(-1.0, &self.mass, &self.task_vector, 1.0);

        // C_x = J̄ᵀ (C J̄) − Λ (J̇ J̄).
        self.c_jbar.gemm(1.0, &self.c_block, &self.inverse, 0.0);
        self.coriolis.gemm_tr(1.0, &self.inverse, &self.c_jbar, 0.0);
        self.jd_jbar
            .gemm(1.0, &self.jacobian_dot, &self.inverse, 0.0);
        self.coriolis.gemm(-1.0, &self.mass, &self.jd_jbar, 1.0);

        // N = 1 − J̄ J.
        self.null_space.fill_with_identity();
        self.null_space
            .gemm(-1.0, &self.inverse, &self.jacobian, 1.0);
        Ok(())
    }

    /// Name of the finger.
    pub fn finger(&self) -> &str {
        &self.finger
    }

    /// The task rows.
    pub fn space(&self) -> TaskSpace {
        self.space
    }

    /// The finger's independent coordinates (ascending): the columns of J
    /// and the rows and columns of N.
    pub fn coordinates(&self) -> &[usize] {
        &self.coordinates
    }

    /// J: task rows of the tip Jacobian, finger columns (m × k).
    pub fn jacobian(&self) -> &DMatrix<f64> {
        &self.jacobian
    }

    /// J̇ at (q, q̇), same rows and columns (m × k).
    pub fn jacobian_dot(&self) -> &DMatrix<f64> {
        &self.jacobian_dot
    }

    /// Λ = (J D⁻¹ Jᵀ)⁻¹ (m × m, symmetrised: ½ (A + Aᵀ) of the computed A).
    pub fn mass(&self) -> &DMatrix<f64> {
        &self.mass
    }

    /// J̄ = D⁻¹ Jᵀ Λ (k × m).
    pub fn dynamically_consistent_inverse(&self) -> &DMatrix<f64> {
        &self.inverse
    }

    /// μ = J̄ᵀ C q̇_f − Λ J̇ q̇_f (length m), exact for every q̇_f.
    pub fn bias(&self) -> &DVector<f64> {
        &self.bias
    }

    /// C_x = J̄ᵀ C J̄ − Λ J̇ J̄ (m × m): C_x ẋ = μ when q̇_f = J̄ ẋ, and always
    /// when m = k.
    pub fn coriolis(&self) -> &DMatrix<f64> {
        &self.coriolis
    }

    /// p = J̄ᵀ G (length m).
    pub fn gravity(&self) -> &DVector<f64> {
        &self.gravity
    }

    /// F = J̄ᵀ τ_f (length m).
    pub fn force(&self) -> &DVector<f64> {
        &self.force
    }

    /// N = 1 − J̄ J (k × k); the torque projector is Nᵀ.
    pub fn null_space_projector(&self) -> &DMatrix<f64> {
        &self.null_space
    }
}

/// A = L Lᵀ in place (lower triangle L, upper triangle zeroed). Fails with
/// the relative pivot d / max diag(A) when a pivot d ≤ `tolerance` ·
/// max diag(A) (or d is not finite).
fn cholesky_relative(a: &mut DMatrix<f64>, tolerance: f64) -> std::result::Result<(), f64> {
    let n = a.nrows();
    let scale = (0..n).map(|i| a[(i, i)]).fold(0.0, f64::max);
    cholesky_in_place(a.as_mut_slice(), n, tolerance * scale).map_err(|pivot| {
        if scale > 0.0 {
            pivot.value / scale
        } else {
            pivot.value
        }
    })
}

/// X ← A⁻¹ X for A = L Lᵀ (L from [`cholesky_relative`]), column by column.
fn cholesky_solve_columns(l: &DMatrix<f64>, x: &mut DMatrix<f64>) {
    let n = l.nrows();
    for column in x.as_mut_slice().chunks_exact_mut(n) {
        cholesky_solve_in_place(l.as_slice(), n, column);
    }
}

/// A ← ½ (A + Aᵀ).
fn symmetrise(a: &mut DMatrix<f64>) {
    let n = a.nrows();
    for i in 0..n {
        for j in (i + 1)..n {
            let s = 0.5 * (a[(i, j)] + a[(j, i)]);
            a[(i, j)] = s;
            a[(j, i)] = s;
        }
    }
}
