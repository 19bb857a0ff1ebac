//! The single-state algorithms, Pinocchio's names, numpy in and out. Each
//! checks its arguments, then calls the Rust function of the same name on
//! the Model's own working buffer.

use hand_dynamics::{DynamicsData, Result as DynamicsResult};
use hand_kinematics::{Model, Pose};
use nalgebra::Matrix6xX;
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::prelude::*;

use crate::arrays::{checked, matrix, vector, write_row_major, Access, Input};
use crate::errors::{from_dynamics, from_kinematics};
use crate::model::PyModel;

/// A checked (nq,) float64 argument.
pub fn state<'py>(model: &PyModel, arg: &Bound<'py, PyAny>, what: &str) -> PyResult<Input<'py>> {
    checked(arg, what, &[Some(model.model.nq())], Access::GilHeld)
}

/// A pose as a 4×4 homogeneous matrix in row-major order.
fn write_pose(pose: &Pose, out: &mut [f64]) {
    write_row_major(&pose.to_homogeneous(), out);
}

/// Forward kinematics: the world pose ⁰T_f of every named frame at q,
/// ⁰T_f = ⁰T_λ · placement_f with ⁰T_j = ⁰T_λ(j) · placement_j · motion_j(θ_j)
/// and θ = ratio·q + offset. Returns shape (nframes, 4, 4), in the order of
/// `model.frame_names`.
#[pyfunction]
pub fn forward_kinematics<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let handle = model.get();
    let q = state(handle, q, "q")?;
    let mut data = handle.data();
    hand_kinematics::forward_kinematics(&handle.model, &mut data.kinematics, &q.values())
        .map_err(from_kinematics)?;
    let poses = &data.kinematics.frame_poses;
    let array = PyArray3::<f64>::zeros(py, [poses.len(), 4, 4], false);
    {
        // SAFETY: the array was just created and is referenced nowhere else.
        let out = unsafe { array.as_slice_mut() }.expect("a new array is contiguous");
        for (pose, block) in poses.iter().zip(out.chunks_exact_mut(16)) {
            write_pose(pose, block);
        }
    }
    Ok(array)
}

/// The world pose ⁰T_f of one frame (name or index) at q, shape (4, 4).
#[pyfunction]
pub fn frame_placement<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    frame: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let handle = model.get();
    let q = state(handle, q, "q")?;
    let frame = handle.frame(frame)?;
    let mut data = handle.data();
    hand_kinematics::forward_kinematics(&handle.model, &mut data.kinematics, &q.values())
        .map_err(from_kinematics)?;
    Ok(matrix(
        py,
        &data.kinematics.frame_poses[frame].to_homogeneous(),
    ))
}

/// The 6 × nq Jacobian of a frame (name or index) at q, rows
/// `[linear; angular]`, world-aligned at the frame origin (Pinocchio's
/// LOCAL_WORLD_ALIGNED): column c sums, over the joints j on the frame's
/// chain driven by q_c, ratio_j · [ẑ_j × (p_f − p_j); ẑ_j] (revolute) or
/// ratio_j · [ẑ_j; 0] (prismatic).
#[pyfunction]
pub fn compute_frame_jacobian<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    frame: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let handle = model.get();
    let q = state(handle, q, "q")?;
    let frame = handle.frame(frame)?;
    let mut data = handle.data();
    let mut jacobian = Matrix6xX::zeros(handle.model.nq());
    hand_kinematics::forward_kinematics(&handle.model, &mut data.kinematics, &q.values())
        .and_then(|()| {
            hand_kinematics::frame_jacobian(&handle.model, &data.kinematics, frame, &mut jacobian)
        })
        .map_err(from_kinematics)?;
    Ok(matrix(py, &jacobian))
}

/// J̇ of a frame (name or index) at (q, q̇), 6 × nq, same convention as
/// `compute_frame_jacobian`. For a revolute joint j, with ż_j = ω_j × ẑ_j
/// and v_f the velocity of the frame origin:
/// d/dt [ẑ × (p_f − p_j); ẑ] = [ż × (p_f − p_j) + ẑ × (v_f − v_j); ż].
/// J̇ q̇ is the velocity-product acceleration of the frame.
#[pyfunction]
pub fn frame_jacobian_time_variation<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    frame: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let handle = model.get();
    let q = state(handle, q, "q")?;
    let qd = state(handle, qd, "qd")?;
    let frame = handle.frame(frame)?;
    let mut data = handle.data();
    let mut jacobian_dot = Matrix6xX::zeros(handle.model.nq());
    hand_kinematics::forward_kinematics_velocity(
        &handle.model,
        &mut data.kinematics,
        &q.values(),
        &qd.values(),
    )
    .and_then(|()| {
        hand_kinematics::frame_jacobian_time_variation(
            &handle.model,
            &data.kinematics,
            frame,
            &mut jacobian_dot,
        )
    })
    .map_err(from_kinematics)?;
    Ok(matrix(py, &jacobian_dot))
}

/// Runs `algorithm` on the Model's buffer and returns its vector result.
fn vector_call<'py>(
    py: Python<'py>,
    handle: &PyModel,
    algorithm: impl for<'d> FnOnce(&Model, &'d mut DynamicsData) -> DynamicsResult<&'d [f64]>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let mut data = handle.data();
    let result = algorithm(&handle.model, &mut data).map_err(from_dynamics)?;
    Ok(vector(py, result))
}

/// A per-state algorithm of (q, q̇, x) with a vector result in its buffer
/// (RNEA with x = q̈, ABA and forward dynamics with x = τ).
pub type StateAlgorithm =
    for<'d> fn(&Model, &'d mut DynamicsData, &[f64], &[f64], &[f64]) -> DynamicsResult<&'d [f64]>;

/// Checks the three (nq,) arguments `args` (value, name) and runs
/// `algorithm` on them with the Model's buffer.
fn state_algorithm_call<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    args: [(&Bound<'py, PyAny>, &str); 3],
    algorithm: StateAlgorithm,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let handle = model.get();
    let [a, b, c] = args.map(|(arg, what)| state(handle, arg, what));
    let (a, b, c) = (a?, b?, c?);
    vector_call(py, handle, |m, d| {
        algorithm(m, d, &a.values(), &b.values(), &c.values())
    })
}

/// Inverse dynamics τ = M(q) q̈ + C(q, q̇) q̇ + G(q) by the recursive
/// Newton–Euler algorithm (Featherstone §5.3): forward,
/// v_j = v_λ + S_j θ̇_j, a_j = a_λ + S_j θ̈_j + v_j × S_j θ̇_j with
/// a_0 = (0, −g); f_j = I_j a_j + v_j ×* I_j v_j; backward, τ_j = S_jᵀ f_j,
/// f_λ += f_j; τ_q = Sᵀ τ_θ through the couplings. Shape (nq,).
#[pyfunction]
pub fn rnea<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    qdd: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    state_algorithm_call(
        py,
        model,
        [(q, "q"), (qd, "qd"), (qdd, "qdd")],
        hand_dynamics::rnea,
    )
}

/// The joint-space mass matrix M(q) by the composite-rigid-body algorithm
/// (Featherstone §6.2): from the leaves, I^c_λ += ^λX*_j I^c_j ^jX_λ,
/// M(i, j) = S_iᵀ ^iX*_j I^c_j S_j for i an ancestor of j, reduced through
/// the couplings as Sᵀ M_θ S. Shape (nq, nq), both triangles.
#[pyfunction]
pub fn crba<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let handle = model.get();
    let q = state(handle, q, "q")?;
    let mut data = handle.data();
    let m = hand_dynamics::crba(&handle.model, &mut data, &q.values()).map_err(from_dynamics)?;
    Ok(matrix(py, m))
}

/// Forward dynamics q̈ = M⁻¹ (τ − C q̇ − G) by the articulated-body
/// algorithm (Featherstone §7.3), for models without couplings (others
/// raise `UnsupportedError`: use `forward_dynamics`). τ is the actuation
/// only (no passive damping). Shape (nq,).
#[pyfunction]
pub fn aba<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    state_algorithm_call(
        py,
        model,
        [(q, "q"), (qd, "qd"), (tau, "tau")],
        hand_dynamics::aba,
    )
}

/// q̈ for the actuation τ plus the passive joint torques τ_p (damping,
/// friction), for any model: by ABA without couplings, otherwise
/// q̈ = M_r⁻¹ (τ + τ_p − C q̇ − G) with M_r = Sᵀ M S by Cholesky. Shape (nq,).
#[pyfunction]
pub fn forward_dynamics<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    state_algorithm_call(
        py,
        model,
        [(q, "q"), (qd, "qd"), (tau, "tau")],
        hand_dynamics::forward_dynamics,
    )
}

/// (∂τ/∂q, ∂τ/∂q̇) of `rnea` at (q, q̇, q̈) (∂τ/∂q̈ is `crba`'s M), by the
/// recursive derivative pass in world coordinates (Carpentier & Mansard
/// 2018), reduced through the couplings: ∂τ_c/∂q_c' = Σ r_j r_k ∂τ_j/∂θ_k.
/// Two arrays of shape (nq, nq).
#[pyfunction]
pub fn rnea_derivatives<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    qdd: &Bound<'py, PyAny>,
) -> PyResult<DerivativePair<'py>> {
    let handle = model.get();
    let (q, qd, qdd) = (
        state(handle, q, "q")?,
        state(handle, qd, "qd")?,
        state(handle, qdd, "qdd")?,
    );
    let mut data = handle.data();
    let (dq, dqd) = hand_dynamics::rnea_derivatives(
        &handle.model,
        &mut data,
        &q.values(),
        &qd.values(),
        &qdd.values(),
    )
    .map_err(from_dynamics)?;
    Ok((matrix(py, dq), matrix(py, dqd)))
}

/// (∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ) of `forward_dynamics` (passive damping and
/// friction included; on a model without couplings or passive torques,
/// those of `aba`): ∂q̈/∂q = −M⁻¹ ∂τ/∂q, ∂q̈/∂q̇ = −M⁻¹ (∂τ/∂q̇ + Sᵀ B S),
/// ∂q̈/∂τ = M⁻¹, with the `rnea_derivatives` at the q̈ it returns and B the
/// joint damping. Three arrays of shape (nq, nq).
#[pyfunction]
pub fn aba_derivatives<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
) -> PyResult<DerivativeTriple<'py>> {
    let handle = model.get();
    let (q, qd, tau) = (
        state(handle, q, "q")?,
        state(handle, qd, "qd")?,
        state(handle, tau, "tau")?,
    );
    let mut data = handle.data();
    let (dq, dqd, dtau) = hand_dynamics::forward_dynamics_derivatives(
        &handle.model,
        &mut data,
        &q.values(),
        &qd.values(),
        &tau.values(),
    )
    .map_err(from_dynamics)?;
    Ok((matrix(py, dq), matrix(py, dqd), matrix(py, dtau)))
}

/// Two (nq, nq) arrays: ∂τ/∂q, ∂τ/∂q̇.
pub type DerivativePair<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// Three (nq, nq) arrays: ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ.
pub type DerivativeTriple<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
);

/// The Coriolis matrix C(q, q̇) with C q̇ = RNEA(q, q̇, 0) − G(q) and
/// Ṁ − 2C skew-symmetric (Pinocchio's `computeCoriolisMatrix`):
/// C = Σ_k J_kᵀ (I_k J̇_k + B_k(v_k) J_k). Shape (nq, nq).
#[pyfunction]
pub fn coriolis_matrix<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let handle = model.get();
    let (q, qd) = (state(handle, q, "q")?, state(handle, qd, "qd")?);
    let mut data = handle.data();
    let c = hand_dynamics::coriolis_matrix(&handle.model, &mut data, &q.values(), &qd.values())
        .map_err(from_dynamics)?;
    Ok(matrix(py, c))
}

/// The generalised gravity G(q) = RNEA(q, 0, 0) = −Σ_k J_kᵀ m_k g (the
/// torques that hold the hand still at q). Shape (nq,).
#[pyfunction]
pub fn gravity<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let handle = model.get();
    let q = state(handle, q, "q")?;
    vector_call(py, handle, |m, d| hand_dynamics::gravity(m, d, &q.values()))
}

/// The nonlinear effects C(q, q̇) q̇ + G(q) = RNEA(q, q̇, 0). Shape (nq,).
#[pyfunction]
pub fn nonlinear_effects<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let handle = model.get();
    let (q, qd) = (state(handle, q, "q")?, state(handle, qd, "qd")?);
    vector_call(py, handle, |m, d| {
        hand_dynamics::nonlinear_effects(m, d, &q.values(), &qd.values())
    })
}

/// Kinetic energy T = ½ Σ_k v_kᵀ I_k v_k = ½ q̇ᵀ M(q) q̇ (rotor armature
/// included: + ½ Σ armature_j θ̇_j²), in joules.
#[pyfunction]
pub fn kinetic_energy(
    model: &Bound<'_, PyModel>,
    q: &Bound<'_, PyAny>,
    qd: &Bound<'_, PyAny>,
) -> PyResult<f64> {
    let handle = model.get();
    let (q, qd) = (state(handle, q, "q")?, state(handle, qd, "qd")?);
    let mut data = handle.data();
    hand_dynamics::kinetic_energy(&handle.model, &mut data, &q.values(), &qd.values())
        .map_err(from_dynamics)
}

/// Potential energy of gravity V = −Σ_k m_k gᵀ c_k (zero at the base
/// origin), in joules.
#[pyfunction]
pub fn potential_energy(model: &Bound<'_, PyModel>, q: &Bound<'_, PyAny>) -> PyResult<f64> {
    let handle = model.get();
    let q = state(handle, q, "q")?;
    let mut data = handle.data();
    hand_dynamics::potential_energy(&handle.model, &mut data, &q.values()).map_err(from_dynamics)
}
