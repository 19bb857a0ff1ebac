//! Batched evaluation (`dexhand.batch`): the per-state algorithms over the
//! rows of (N, nq) arrays, on rayon's threads with the GIL released; RNEA,
//! CRBA and ABA by `hand_dynamics::batch` (SIMD lanes across states).

use std::time::Instant;

use hand_dynamics::batch::{self, BatchData};
use hand_dynamics::{DynamicsData, DynamicsError};
use hand_kinematics::Model;
use numpy::PyArrayDyn;
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::algorithms::StateAlgorithm;
use crate::arrays::{checked, shaped, write_row_major, Access, Input};
use crate::errors::{error, from_dynamics, Kind};
use crate::model::PyModel;

/// Fewest states per rayon task: one task allocates one `DynamicsData`.
const MIN_STATES_PER_TASK: usize = 64;

/// States per rayon task of the SIMD batch (a multiple of `batch::LANES`):
/// one task allocates one `BatchData`.
const SIMD_STATES_PER_TASK: usize = 256;

/// One task of a SIMD batch: the rows of its states of up to three (N, nq)
/// inputs (unused ones empty) → its rows of the result.
type BatchKernel = fn(&Model, &mut BatchData, [&[f64]; 3], &mut [f64]) -> Result<(), DynamicsError>;

/// A per-state call with the same inputs, which names the failing state of
/// a task whose batch call failed.
type StateCall = fn(&Model, &mut DynamicsData, [&[f64]; 3]) -> Result<(), DynamicsError>;

/// Evaluates `kernel` on tasks of [`SIMD_STATES_PER_TASK`] states (with
/// `inputs` checked, the GIL released) and returns the results as an array
/// of `shape` (N rows of `row_len` in C order). A task that fails is run
/// again state by state with `state_call` to name its failing state.
#[allow(clippy::too_many_arguments)]
fn run_simd_batch<'py>(
    py: Python<'py>,
    handle: &PyModel,
    n: usize,
    row_len: usize,
    shape: &[usize],
    inputs: [&[f64]; 3],
    kernel: BatchKernel,
    state_call: StateCall,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let model = &handle.model;
    let nq = model.nq();
    let mut out = vec![0.0; n * row_len];
    if row_len > 0 {
        py.detach(|| {
            out.par_chunks_mut(SIMD_STATES_PER_TASK * row_len)
                .enumerate()
                .try_for_each_init(
                    || BatchData::new(model),
                    |data, (task, rows)| {
                        let first = task * SIMD_STATES_PER_TASK;
                        let states = first..first + rows.len() / row_len;
                        let slices = inputs.map(|values| {
                            values
                                .get(states.start * nq..states.end * nq)
                                .unwrap_or(&[])
                        });
                        kernel(model, data, slices, rows)
                            .map_err(|e| failing_state(model, states, inputs, state_call, e))
                    },
                )
        })
        .map_err(state_error)?;
    }
    shaped(py, out, shape)
}

/// The first state of `states` whose per-state call fails, and its error
/// (the first state and `batch_error` if none does).
fn failing_state(
    model: &Model,
    states: std::ops::Range<usize>,
    inputs: [&[f64]; 3],
    state_call: StateCall,
    batch_error: DynamicsError,
) -> (usize, DynamicsError) {
    let nq = model.nq();
    let mut data = DynamicsData::new(model);
    for i in states.clone() {
        let rows = inputs.map(|values| values.get(i * nq..(i + 1) * nq).unwrap_or(&[]));
        if let Err(e) = state_call(model, &mut data, rows) {
            return (i, e);
        }
    }
    (states.start, batch_error)
}

/// A checked (N, nq) argument; `rows` fixes N (the first argument's).
fn states<'py>(
    handle: &PyModel,
    arg: &Bound<'py, PyAny>,
    what: &str,
    rows: Option<usize>,
) -> PyResult<Input<'py>> {
    checked(arg, what, &[rows, Some(handle.model.nq())], Access::Tracked)
}

/// The number of rows of a checked (N, nq) argument.
fn row_count(input: &Input<'_>, nq: usize) -> usize {
    input.values().len() / nq.max(1)
}

/// Fills `out` (N rows of `row_len`) by `per_state(model, data, i, row)` on
/// rayon's threads, each task with its own `DynamicsData`. On failure, the
/// failing state's index and error.
fn run_rows(
    model: &Model,
    out: &mut [f64],
    row_len: usize,
    per_state: impl Fn(&Model, &mut DynamicsData, usize, &mut [f64]) -> Result<(), DynamicsError> + Sync,
) -> Result<(), (usize, DynamicsError)> {
    if row_len == 0 {
        return Ok(());
    }
    out.par_chunks_mut(row_len)
        .with_min_len(MIN_STATES_PER_TASK)
        .enumerate()
        .try_for_each_init(
            || DynamicsData::new(model),
            |data, (i, row)| per_state(model, data, i, row).map_err(|e| (i, e)),
        )
}

/// The error of state `i` as a Python exception naming the state.
fn state_error((i, e): (usize, DynamicsError)) -> PyErr {
    let named = from_dynamics(e);
    Python::attach(|py| {
        let message = format!("state {i}: {}", named.value(py));
        PyErr::from_type(named.get_type(py), message)
    })
}

/// Evaluates `per_state(model, data, i, row)` for every state i (with
/// `inputs` checked, the GIL released) and returns the results as an array
/// of `shape` (N rows of `row_len` in C order).
fn run_batch<'py>(
    py: Python<'py>,
    handle: &PyModel,
    n: usize,
    row_len: usize,
    shape: &[usize],
    per_state: impl Fn(&Model, &mut DynamicsData, usize, &mut [f64]) -> Result<(), DynamicsError> + Sync,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let model = &handle.model;
    let mut out = vec![0.0; n * row_len];
    py.detach(|| run_rows(model, &mut out, row_len, &per_state))
        .map_err(state_error)?;
    shaped(py, out, shape)
}

/// Row `i` of a (N, nq) array's C-order entries.
fn row(values: &[f64], i: usize, nq: usize) -> &[f64] {
    &values[i * nq..(i + 1) * nq]
}

/// Checks the three (N, nq) arguments `args` (value, name) and runs the
/// per-state `algorithm` on every row; (N, nq) result.
fn batch_state_algorithm<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    args: [(&Bound<'py, PyAny>, &str); 3],
    algorithm: StateAlgorithm,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let handle = model.get();
    let inputs = checked_states(handle, &args)?;
    let nq = handle.model.nq();
    let n = row_count(&inputs[0], nq);
    let (a, b, c) = (inputs[0].values(), inputs[1].values(), inputs[2].values());
    run_batch(py, handle, n, nq, &[n, nq], |m, d, i, out| {
        out.copy_from_slice(algorithm(
            m,
            d,
            row(&a, i, nq),
            row(&b, i, nq),
            row(&c, i, nq),
        )?);
        Ok(())
    })
}

/// The checked (N, nq) arguments named `names`, all with the first's N.
fn checked_states<'py>(
    handle: &PyModel,
    args: &[(&Bound<'py, PyAny>, &str)],
) -> PyResult<Vec<Input<'py>>> {
    let mut inputs: Vec<Input<'py>> = Vec::with_capacity(args.len());
    for (arg, what) in args {
        let rows = inputs
            .first()
            .map(|first| row_count(first, handle.model.nq()));
        inputs.push(states(handle, arg, what, rows)?);
    }
    Ok(inputs)
}

/// The checked (N, nq) arguments `args` and N.
fn checked_rows<'py>(
    handle: &PyModel,
    args: &[(&Bound<'py, PyAny>, &str)],
) -> PyResult<(Vec<Input<'py>>, usize)> {
    let inputs = checked_states(handle, args)?;
    let n = row_count(&inputs[0], handle.model.nq());
    Ok((inputs, n))
}

/// `dexhand.rnea` on every row: τ_i = RNEA(Q_i, QD_i, QDD_i), shape (N, nq),
/// by `hand_dynamics::batch::rnea`.
#[pyfunction]
pub fn batch_rnea<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    qdd: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let handle = model.get();
    let (inputs, n) = checked_rows(handle, &[(q, "Q"), (qd, "QD"), (qdd, "QDD")])?;
    let nq = handle.model.nq();
    let (a, b, c) = (inputs[0].values(), inputs[1].values(), inputs[2].values());
    run_simd_batch(
        py,
        handle,
        n,
        nq,
        &[n, nq],
        [&*a, &*b, &*c],
        |m, d, [q, qd, qdd], out| batch::rnea(m, d, q, qd, qdd, out),
        |m, d, [q, qd, qdd]| hand_dynamics::rnea(m, d, q, qd, qdd).map(|_| ()),
    )
}

/// `dexhand.crba` on every row: M(Q_i), shape (N, nq, nq), by
/// `hand_dynamics::batch::crba`.
#[pyfunction]
pub fn batch_crba<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let handle = model.get();
    let (inputs, n) = checked_rows(handle, &[(q, "Q")])?;
    let nq = handle.model.nq();
    let q = inputs[0].values();
    run_simd_batch(
        py,
        handle,
        n,
        nq * nq,
        &[n, nq, nq],
        [&*q, &[], &[]],
        |m, d, [q, _, _], out| batch::crba(m, d, q, out),
        |m, d, [q, _, _]| hand_dynamics::crba(m, d, q).map(|_| ()),
    )
}

/// `dexhand.aba` on every row: q̈_i = ABA(Q_i, QD_i, TAU_i), shape (N, nq),
/// by `hand_dynamics::batch::aba`.
#[pyfunction]
pub fn batch_aba<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let handle = model.get();
    let (inputs, n) = checked_rows(handle, &[(q, "Q"), (qd, "QD"), (tau, "TAU")])?;
    let nq = handle.model.nq();
    let (a, b, c) = (inputs[0].values(), inputs[1].values(), inputs[2].values());
    run_simd_batch(
        py,
        handle,
        n,
        nq,
        &[n, nq],
        [&*a, &*b, &*c],
        |m, d, [q, qd, tau], out| batch::aba(m, d, q, qd, tau, out),
        |m, d, [q, qd, tau]| hand_dynamics::aba(m, d, q, qd, tau).map(|_| ()),
    )
}

/// `dexhand.forward_dynamics` on every row (passive torques included, any
/// model), shape (N, nq).
#[pyfunction]
pub fn batch_forward_dynamics<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    batch_state_algorithm(
        py,
        model,
        [(q, "Q"), (qd, "QD"), (tau, "TAU")],
        hand_dynamics::forward_dynamics,
    )
}

/// `dexhand.gravity` on every row: G(Q_i), shape (N, nq).
#[pyfunction]
pub fn batch_gravity<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let handle = model.get();
    let inputs = checked_states(handle, &[(q, "Q")])?;
    let nq = handle.model.nq();
    let n = row_count(&inputs[0], nq);
    let q = inputs[0].values();
    run_batch(py, handle, n, nq, &[n, nq], |m, d, i, out| {
        out.copy_from_slice(hand_dynamics::gravity(m, d, row(&q, i, nq))?);
        Ok(())
    })
}

/// `dexhand.nonlinear_effects` on every row: C(Q_i, QD_i) QD_i + G(Q_i),
/// shape (N, nq).
#[pyfunction]
pub fn batch_nonlinear_effects<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let handle = model.get();
    let inputs = checked_states(handle, &[(q, "Q"), (qd, "QD")])?;
    let nq = handle.model.nq();
    let n = row_count(&inputs[0], nq);
    let (q, qd) = (inputs[0].values(), inputs[1].values());
    run_batch(py, handle, n, nq, &[n, nq], |m, d, i, out| {
        out.copy_from_slice(hand_dynamics::nonlinear_effects(
            m,
            d,
            row(&q, i, nq),
            row(&qd, i, nq),
        )?);
        Ok(())
    })
}

/// A batched result: an array of shape (N, …).
type Batched<'py> = Bound<'py, PyArrayDyn<f64>>;

/// Runs `per_state`, which writes `COUNT` (nq, nq) matrices in C order one
/// after the other into its row, on every state and returns them as `COUNT`
/// arrays of shape (N, nq, nq).
fn run_batch_matrices<'py, const COUNT: usize>(
    py: Python<'py>,
    handle: &PyModel,
    n: usize,
    per_state: impl Fn(&Model, &mut DynamicsData, usize, &mut [f64]) -> Result<(), DynamicsError> + Sync,
) -> PyResult<[Batched<'py>; COUNT]> {
    let nq = handle.model.nq();
    let block = nq * nq;
    let mut out = vec![0.0; n * COUNT * block];
    let model = &handle.model;
    py.detach(|| run_rows(model, &mut out, COUNT * block, &per_state))
        .map_err(state_error)?;
    let mut arrays = Vec::with_capacity(COUNT);
    for m in 0..COUNT {
        let values = if block == 0 {
            Vec::new()
        } else {
            out.chunks_exact(COUNT * block)
                .flat_map(|row| &row[m * block..(m + 1) * block])
                .copied()
                .collect()
        };
        arrays.push(shaped(py, values, &[n, nq, nq])?);
    }
    Ok(arrays
        .try_into()
        .unwrap_or_else(|_| unreachable!("COUNT arrays were pushed")))
}

/// `dexhand.rnea_derivatives` on every row: (∂τ/∂q, ∂τ/∂q̇) of state i,
/// two arrays of shape (N, nq, nq).
#[pyfunction]
pub fn batch_rnea_derivatives<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    qdd: &Bound<'py, PyAny>,
) -> PyResult<(Batched<'py>, Batched<'py>)> {
    let handle = model.get();
    let inputs = checked_states(handle, &[(q, "Q"), (qd, "QD"), (qdd, "QDD")])?;
    let nq = handle.model.nq();
    let n = row_count(&inputs[0], nq);
    let (a, b, c) = (inputs[0].values(), inputs[1].values(), inputs[2].values());
    let [dq, dqd] = run_batch_matrices(py, handle, n, |m, d, i, out| {
        let (dq, dqd) =
            hand_dynamics::rnea_derivatives(m, d, row(&a, i, nq), row(&b, i, nq), row(&c, i, nq))?;
        let (first, second) = out.split_at_mut(nq * nq);
        write_row_major(dq, first);
        write_row_major(dqd, second);
        Ok(())
    })?;
    Ok((dq, dqd))
}

/// `dexhand.aba_derivatives` on every row: (∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ) of
/// state i, three arrays of shape (N, nq, nq).
#[pyfunction]
pub fn batch_aba_derivatives<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
) -> PyResult<(Batched<'py>, Batched<'py>, Batched<'py>)> {
    let handle = model.get();
    let inputs = checked_states(handle, &[(q, "Q"), (qd, "QD"), (tau, "TAU")])?;
    let nq = handle.model.nq();
    let n = row_count(&inputs[0], nq);
    let (a, b, c) = (inputs[0].values(), inputs[1].values(), inputs[2].values());
    let [dq, dqd, dtau] = run_batch_matrices(py, handle, n, |m, d, i, out| {
        let (dq, dqd, dtau) = hand_dynamics::forward_dynamics_derivatives(
            m,
            d,
            row(&a, i, nq),
            row(&b, i, nq),
            row(&c, i, nq),
        )?;
        let (first, rest) = out.split_at_mut(nq * nq);
        let (second, third) = rest.split_at_mut(nq * nq);
        write_row_major(dq, first);
        write_row_major(dqd, second);
        write_row_major(dtau, third);
        Ok(())
    })?;
    Ok((dq, dqd, dtau))
}

/// One timed state of `_rust_seconds_per_state`: (model, data, q, q̇, x) →
/// one entry of the result, kept so the loop is not optimised away.
type StateStep = fn(&Model, &mut DynamicsData, &[f64], &[f64], &[f64]) -> f64;

/// For bench/python_bench.py: the best over `repeats` of the time of one
/// single-threaded Rust loop of `algorithm` ("rnea", "crba" or "aba") over
/// the rows (one `DynamicsData`, the GIL released), divided by N, in
/// seconds; the Rust side of the per-call overhead comparison.
#[pyfunction]
pub fn _rust_seconds_per_state<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    algorithm: &str,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    x: &Bound<'py, PyAny>,
    repeats: usize,
) -> PyResult<f64> {
    let handle = model.get();
    let inputs = checked_states(handle, &[(q, "Q"), (qd, "QD"), (x, "X")])?;
    let nq = handle.model.nq();
    let n = row_count(&inputs[0], nq);
    let columns: Vec<_> = inputs.iter().map(|input| input.values()).collect();
    let (q, qd, x) = (&columns[0][..], &columns[1][..], &columns[2][..]);
    let model = &handle.model;
    let step: StateStep = match algorithm {
        "rnea" => |m, d, q, qd, x| hand_dynamics::rnea(m, d, q, qd, x).map_or(f64::NAN, |t| t[0]),
        "crba" => |m, d, q, _, _| hand_dynamics::crba(m, d, q).map_or(f64::NAN, |t| t[(0, 0)]),
        "aba" => |m, d, q, qd, x| hand_dynamics::aba(m, d, q, qd, x).map_or(f64::NAN, |t| t[0]),
        other => {
            return Err(error(
                Kind::Input,
                format!("algorithm must be rnea, crba or aba, got {other:?}"),
            ))
        }
    };
    let best = py.detach(|| {
        let mut data = DynamicsData::new(model);
        let mut best = f64::INFINITY;
        let mut sink = 0.0;
        for _ in 0..repeats.max(1) {
            let start = Instant::now();
            for i in 0..n {
                let row = i * nq..(i + 1) * nq;
                sink += step(model, &mut data, &q[row.clone()], &qd[row.clone()], &x[row]);
            }
            best = best.min(start.elapsed().as_secs_f64());
        }
        std::hint::black_box(sink);
        best
    });
    Ok(best / n.max(1) as f64)
}
