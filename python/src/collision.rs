//! `dexhand.collision_distances`: the signed distance of every checked
//! self-collision pair of a model (hand-kinematics' `CollisionModel`, parry).

use hand_kinematics::{CollisionModel, CollisionOptions};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::algorithms::state;
use crate::arrays::shaped;
use crate::errors::{error, from_kinematics, Kind};
use crate::model::PyModel;

/// Self-collision check at q: for every checked geometry pair (the default
/// pairs: not on the same or adjacent bodies) the signed distance d (m;
/// the minimum distance ‖p_A − p_B‖ when apart, minus the penetration
/// depth when overlapping), the world witness points p_A, p_B and whether
/// it collides (d < tolerance, m). A dict with keys first, second (lists of
/// geometry names), distance (P,), colliding (P,) bool, witness_first and
/// witness_second (P, 3).
#[pyfunction]
#[pyo3(signature = (model, q, tolerance=5e-4))]
pub fn collision_distances<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    tolerance: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let handle = model.get();
    let q = state(handle, q, "q")?;
    if !(tolerance.is_finite() && tolerance >= 0.0) {
        return Err(error(
            Kind::Input,
            format!("tolerance must be finite and ≥ 0, got {tolerance}"),
        ));
    }
    let mut data = handle.data();
    hand_kinematics::forward_kinematics(&handle.model, &mut data.kinematics, &q.values())
        .map_err(from_kinematics)?;
    let mut cached = handle.collision();
    if cached.is_none() {
        *cached = Some(CollisionModel::new(&handle.model).map_err(from_kinematics)?);
    }
    let collision = cached.as_mut().expect("built above");
    let options = CollisionOptions::with_tolerance(tolerance);
    let report = collision
        .self_collision(&handle.model, &data.kinematics, &options)
        .map_err(from_kinematics)?
        .clone();
    let pairs = report.pairs();
    let mut first = Vec::with_capacity(pairs.len());
    let mut second = Vec::with_capacity(pairs.len());
    let mut distance = Vec::with_capacity(pairs.len());
    let mut colliding = Vec::with_capacity(pairs.len());
    let mut witness_first = Vec::with_capacity(3 * pairs.len());
    let mut witness_second = Vec::with_capacity(3 * pairs.len());
    for pair in pairs {
        first.push(
            collision
                .label(pair.first)
                .map_err(from_kinematics)?
                .name
                .to_string(),
        );
        second.push(
            collision
                .label(pair.second)
                .map_err(from_kinematics)?
                .name
                .to_string(),
        );
        distance.push(pair.separation.distance);
        colliding.push(pair.colliding);
        witness_first.extend(pair.separation.point_first.coords.iter());
        witness_second.extend(pair.separation.point_second.coords.iter());
    }
    let n = pairs.len();
    let out = PyDict::new(py);
    out.set_item("first", first)?;
    out.set_item("second", second)?;
    out.set_item("distance", PyArray1::from_vec(py, distance))?;
    out.set_item("colliding", PyArray1::from_vec(py, colliding))?;
    out.set_item("witness_first", shaped(py, witness_first, &[n, 3])?)?;
    out.set_item("witness_second", shaped(py, witness_second, &[n, 3])?)?;
    Ok(out)
}
