//! Inverse kinematics and finger dexterity: `dexhand.inverse_kinematics`,
//! `dexhand.finger_jacobian`, `dexhand.dexterity`.

use hand_kinematics::{
    finger_dexterity, finger_jacobian, Data, IkOptions, IkSolver, IkTarget, JacobianPart, Model,
    Pose, Result as KinematicsResult,
};
use nalgebra::{Matrix3, Matrix4, Rotation3, Translation3, Vector3};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::algorithms::state;
use crate::arrays::{checked, matrix, vector, Access};
use crate::errors::{error, from_kinematics, Kind};
use crate::model::PyModel;

/// Largest deviation of a target pose's rotation block from a rotation
/// (‖RᵀR − I‖ entrywise, |det R − 1|), and of its last row from (0, 0, 0, 1).
const POSE_TOLERANCE: f64 = 1e-9;

/// A 4×4 homogeneous target as a pose, refused unless its rotation block is
/// a rotation and its last row (0, 0, 0, 1).
fn pose_of(values: &[f64], what: &str) -> PyResult<Pose> {
    let m = Matrix4::from_row_slice(values);
    let rotation: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
    let orthogonality = (rotation.transpose() * rotation - Matrix3::identity())
        .abs()
        .max();
    let last_row_error = (m[(3, 0)].abs())
        .max(m[(3, 1)].abs())
        .max(m[(3, 2)].abs())
        .max((m[(3, 3)] - 1.0).abs());
    if orthogonality > POSE_TOLERANCE
        || (rotation.determinant() - 1.0).abs() > POSE_TOLERANCE
        || last_row_error > POSE_TOLERANCE
    {
        return Err(error(
            Kind::Input,
            format!("{what} is not a homogeneous pose (rotation block RᵀR = I, det R = 1, last row 0 0 0 1)"),
        ));
    }
    Ok(Pose::from_parts(
        Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]),
        Rotation3::from_matrix_unchecked(rotation),
    ))
}

/// The targets of `inverse_kinematics`: each `(frame, position (3,))` or
/// `(frame, pose (4, 4))`.
fn targets_of(handle: &PyModel, targets: &Bound<'_, PyAny>) -> PyResult<Vec<IkTarget>> {
    let mut out = Vec::new();
    for (k, item) in targets.try_iter()?.enumerate() {
        let what = format!("targets[{k}]");
        let (frame, goal): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item?
            .extract()
            .map_err(|_| error(Kind::Dtype, format!("{what} must be a (frame, array) pair")))?;
        let frame = handle.frame(&frame)?;
        let is_pose = goal
            .getattr("shape")
            .ok()
            .and_then(|s| s.extract::<Vec<usize>>().ok())
            .is_some_and(|s| s == [4, 4]);
        out.push(if is_pose {
            let goal = checked(&goal, &what, &[Some(4), Some(4)], Access::GilHeld)?;
            IkTarget::pose(frame, &pose_of(&goal.values(), &what)?)
        } else {
            let goal = checked(&goal, &what, &[Some(3)], Access::GilHeld)?;
            let p = goal.values();
            IkTarget::position(frame, Vector3::new(p[0], p[1], p[2]))
        });
    }
    Ok(out)
}

/// Damped-least-squares (Levenberg–Marquardt) inverse kinematics inside the
/// joint limits: from the warm start `q0`, minimises
/// C(q) = ½ Σ_t w_t (‖p*_t − p_t(q)‖² + s² ‖log(R*_t R_t(q)ᵀ)‖²) over
/// q ∈ [lower, upper] with steps (A + μ I) Δq = g from the frame Jacobians.
/// `targets` is a list of `(frame, position)` pairs (position shape (3,))
/// or `(frame, pose)` pairs (4×4 homogeneous pose, shape (4, 4)), `weights`
/// their w_t (default 1 each). Returns `(q, report)` with report keys
/// converged, iterations, cost, initial_cost, max_position_error (m) and
/// max_orientation_error (rad). Unreachable targets are not errors: the
/// report says converged False and q is the best posture met.
#[pyfunction]
#[pyo3(signature = (model, q0, targets, weights=None, max_iterations=100, position_tolerance=1e-9, orientation_tolerance=1e-8, orientation_weight=0.05))]
#[allow(clippy::too_many_arguments)]
pub fn inverse_kinematics<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q0: &Bound<'py, PyAny>,
    targets: &Bound<'py, PyAny>,
    weights: Option<&Bound<'py, PyAny>>,
    max_iterations: usize,
    position_tolerance: f64,
    orientation_tolerance: f64,
    orientation_weight: f64,
) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyDict>)> {
    let handle = model.get();
    let mut q = state(handle, q0, "q0")?.values().into_owned();
    let mut targets = targets_of(handle, targets)?;
    if let Some(weights) = weights {
        let weights = checked(weights, "weights", &[Some(targets.len())], Access::GilHeld)?;
        for (target, &w) in targets.iter_mut().zip(weights.values().iter()) {
            target.weight = w;
        }
    }
    let mut options = IkOptions::default();
    options.max_iterations = max_iterations;
    options.position_tolerance = position_tolerance;
    options.orientation_tolerance = orientation_tolerance;
    options.orientation_weight = orientation_weight;
    let mut solver = IkSolver::new(&handle.model, targets.len());
    let report = {
        let mut data = handle.data();
        solver
            .solve(
                &handle.model,
                &mut data.kinematics,
                &targets,
                &mut q,
                &options,
            )
            .map_err(from_kinematics)?
    };
    let summary = PyDict::new(py);
    summary.set_item("converged", report.converged)?;
    summary.set_item("iterations", report.iterations)?;
    summary.set_item("cost", report.cost)?;
    summary.set_item("initial_cost", report.initial_cost)?;
    summary.set_item("max_position_error", report.max_position_error)?;
    summary.set_item("max_orientation_error", report.max_orientation_error)?;
    Ok((vector(py, &q), summary))
}

/// The index of a finger given by name (str) or index (int).
fn finger_index(handle: &PyModel, finger: &Bound<'_, PyAny>) -> PyResult<usize> {
    let fingers = handle.model.fingers();
    if let Ok(name) = finger.extract::<String>() {
        return fingers.iter().position(|f| f.name == name).ok_or_else(|| {
            let names: Vec<&str> = fingers.iter().map(|f| f.name.as_str()).collect();
            error(
                Kind::UnknownName,
                format!(
                    "unknown finger `{name}` (the model has {})",
                    names.join(", ")
                ),
            )
        });
    }
    if let Ok(index) = finger.extract::<i64>() {
        return usize::try_from(index)
            .ok()
            .filter(|&i| i < fingers.len())
            .ok_or_else(|| {
                error(
                    Kind::UnknownName,
                    format!(
                        "finger index {index} out of range (the model has {} fingers)",
                        fingers.len()
                    ),
                )
            });
    }
    Err(error(
        Kind::Dtype,
        "finger must be a finger name (str) or index (int)",
    ))
}

/// Checks q and the finger, runs forward kinematics on the Model's buffer
/// and then `measure(model, data, finger)`.
fn at_posture<T>(
    handle: &PyModel,
    q: &Bound<'_, PyAny>,
    finger: &Bound<'_, PyAny>,
    measure: impl FnOnce(&Model, &Data, usize) -> KinematicsResult<T>,
) -> PyResult<T> {
    let q = state(handle, q, "q")?;
    let finger = finger_index(handle, finger)?;
    let mut data = handle.data();
    hand_kinematics::forward_kinematics(&handle.model, &mut data.kinematics, &q.values())
        .and_then(|()| measure(&handle.model, &data.kinematics, finger))
        .map_err(from_kinematics)
}

/// The Jacobian rows of `full` (all six) or of the translation (three).
fn part(full: bool) -> JacobianPart {
    if full {
        JacobianPart::Full
    } else {
        JacobianPart::Translational
    }
}

/// The Jacobian of a finger's tip frame (world-aligned at the tip,
/// couplings included) at q, restricted to the finger's own coordinates
/// (in q's order) and to the 3 linear rows, or all 6 [linear; angular]
/// rows when `full`. Shape (3 or 6, the finger's coordinate count).
#[pyfunction]
#[pyo3(name = "finger_jacobian", signature = (model, q, finger, full=false))]
pub fn finger_jacobian_at<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    finger: &Bound<'py, PyAny>,
    full: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let jacobian = at_posture(model.get(), q, finger, |m, data, finger| {
        finger_jacobian(m, data, finger, part(full))
    })?;
    Ok(matrix(py, &jacobian))
}

/// Dexterity of a finger at q from its Jacobian J (`finger_jacobian`):
/// the singular values σ₁ ≥ … ≥ σ_r, the inverse condition number
/// η = 1/κ(J) = σ_r / σ₁ ∈ [0, 1] and Yoshikawa's manipulability
/// w = √det(J Jᵀ) = Π σᵢ (Π σᵢ = √det(Jᵀ J) when J has more rows than
/// columns). A dict with keys singular_values, inverse_condition,
/// manipulability.
#[pyfunction]
#[pyo3(signature = (model, q, finger, full=false))]
pub fn dexterity<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    finger: &Bound<'py, PyAny>,
    full: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let measures = at_posture(model.get(), q, finger, |m, data, finger| {
        finger_dexterity(m, data, finger, part(full))
    })?;
    let out = PyDict::new(py);
    out.set_item("singular_values", vector(py, &measures.singular_values))?;
    out.set_item("inverse_condition", measures.inverse_condition)?;
    out.set_item("manipulability", measures.manipulability)?;
    Ok(out)
}
