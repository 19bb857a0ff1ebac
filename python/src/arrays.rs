//! Checks of numpy arguments (type, dtype, shape, finiteness) before any
//! Rust algorithm sees them, and the float64 arrays handed back.

use std::borrow::Cow;

use numpy::{
    dtype, PyArray, PyArray1, PyArray2, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods,
    PyReadonlyArrayDyn, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::prelude::*;

use crate::errors::{error, Kind};

/// How a checked argument's buffer is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    /// Through rust-numpy's borrow tracking: for the batched calls, which
    /// release the GIL while they read (another thread could then try to
    /// write the array; the tracking refuses a writer while we read).
    Tracked,
    /// Directly, for calls that hold the GIL from the check to the end and
    /// run no Python code in between (the single-state calls): no other
    /// thread can touch the array meanwhile. This saves the tracking's cost
    /// on every call.
    GilHeld,
}

/// A checked float64 array argument.
pub enum Input<'py> {
    Tracked(PyReadonlyArrayDyn<'py, f64>),
    GilHeld(Bound<'py, PyArrayDyn<f64>>),
}

impl Input<'_> {
    /// The entries in C order: borrowed when the array is C-contiguous,
    /// else copied.
    pub fn values(&self) -> Cow<'_, [f64]> {
        match self {
            Input::Tracked(array) => match array.as_slice() {
                Ok(slice) => Cow::Borrowed(slice),
                Err(_) => Cow::Owned(array.as_array().iter().copied().collect()),
            },
            // SAFETY: `Access::GilHeld` inputs are read only by calls that
            // hold the GIL throughout and run no Python code, so nothing
            // writes the array while this borrow lives. (The abi3 module
            // cannot load into a free-threaded interpreter.)
            Input::GilHeld(array) => match unsafe { array.as_slice() } {
                Ok(slice) => Cow::Borrowed(slice),
                Err(_) => Cow::Owned(unsafe { array.as_array() }.iter().copied().collect()),
            },
        }
    }
}

/// Checks that `arg` is a numpy float64 array of `shape` (`None` = any
/// length on that axis) holding only finite numbers; the errors name `what`.
/// `access` says how the caller will read it.
pub fn checked<'py>(
    arg: &Bound<'py, PyAny>,
    what: &str,
    shape: &[Option<usize>],
    access: Access,
) -> PyResult<Input<'py>> {
    let untyped = arg.cast::<PyUntypedArray>().map_err(|_| {
        let type_name = arg
            .get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_else(|_| "?".into());
        error(
            Kind::Dtype,
            format!("{what} must be a numpy float64 array, got {type_name}"),
        )
    })?;
    let py = arg.py();
    if !untyped.dtype().is_equiv_to(&dtype::<f64>(py)) {
        return Err(error(
            Kind::Dtype,
            format!(
                "{what} must have dtype float64, got {}",
                untyped
                    .dtype()
                    .str()
                    .map(|s| s.to_string())
                    .unwrap_or_default()
            ),
        ));
    }
    let actual = untyped.shape();
    let fits = actual.len() == shape.len()
        && actual
            .iter()
            .zip(shape)
            .all(|(&a, e)| e.is_none_or(|e| e == a));
    if !fits {
        return Err(error(
            Kind::Shape,
            format!(
                "{what} has shape {}, expected {}",
                shape_text(actual.iter().map(|&a| Some(a))),
                shape_text(shape.iter().copied())
            ),
        ));
    }
    let array = arg.cast::<PyArrayDyn<f64>>().map_err(PyErr::from)?;
    let input = match access {
        Access::Tracked => Input::Tracked(
            array
                .try_readonly()
                .map_err(|e| error(Kind::Input, format!("{what}: {e}")))?,
        ),
        Access::GilHeld => Input::GilHeld(array.clone()),
    };
    if let Some(index) = input.values().iter().position(|x| !x.is_finite()) {
        let value = input.values()[index];
        let position = unravel(index, actual);
        return Err(error(
            Kind::NonFinite,
            format!("{what}{position} is {value}: every entry must be finite"),
        ));
    }
    Ok(input)
}

/// `(a, b, …)` with `N` for a free axis length.
fn shape_text(axes: impl Iterator<Item = Option<usize>>) -> String {
    let parts: Vec<String> = axes
        .map(|a| a.map_or_else(|| "N".to_string(), |a| a.to_string()))
        .collect();
    if parts.len() == 1 {
        format!("({},)", parts[0])
    } else {
        format!("({})", parts.join(", "))
    }
}

/// `[i, j, …]` of the flat C-order `index` in an array of `shape`.
fn unravel(mut index: usize, shape: &[usize]) -> String {
    let mut parts = vec![0; shape.len()];
    for (axis, &len) in shape.iter().enumerate().rev() {
        parts[axis] = index % len.max(1);
        index /= len.max(1);
    }
    let parts: Vec<String> = parts.iter().map(|p| p.to_string()).collect();
    format!("[{}]", parts.join(", "))
}

/// A new (len,) array holding `values`.
pub fn vector<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, values)
}

/// A new C-order (rows, cols) array of a column-major nalgebra matrix.
pub fn matrix<'py, R: nalgebra::Dim, C: nalgebra::Dim, S>(
    py: Python<'py>,
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> Bound<'py, PyArray2<f64>>
where
    S: nalgebra::RawStorage<f64, R, C>,
{
    let (rows, cols) = m.shape();
    let array = PyArray2::<f64>::zeros(py, [rows, cols], false);
    {
        // SAFETY: the array was just created here and no other reference
        // to its buffer exists yet.
        let out = unsafe { array.as_slice_mut() }.expect("a new array is contiguous");
        write_row_major(m, out);
    }
    array
}

/// Writes `m` into `out` in row-major (C) order.
pub fn write_row_major<R: nalgebra::Dim, C: nalgebra::Dim, S>(
    m: &nalgebra::Matrix<f64, R, C, S>,
    out: &mut [f64],
) where
    S: nalgebra::RawStorage<f64, R, C>,
{
    let cols = m.ncols();
    for (r, row) in out.chunks_exact_mut(cols.max(1)).enumerate() {
        for (c, slot) in row.iter_mut().enumerate() {
            *slot = m[(r, c)];
        }
    }
}

/// A new C-order float64 array of `shape` filled from `values` (C order).
pub fn shaped<'py>(
    py: Python<'py>,
    values: Vec<f64>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    PyArray::from_vec(py, values).reshape(shape)
}
