//! RNEA, CRBA and ABA of many states at once, SIMD lanes across states.
//!
//! The states are rows of row-major (N, nq) slices (state i is
//! `q[i * nq..(i + 1) * nq]`); blocks of [`LANES`] states run through the
//! algorithms of the crate with one f64 lane per state, the model's
//! topology (parents, axes, placements, couplings) the same in every lane.
//! A last block of fewer states repeats its last state in the spare lanes.
//! The results equal the per-state calls ([`crate::rnea()`],
//! [`crate::crba()`], [`crate::aba()`]) to rounding: the same formulas,
//! with the world poses composed as ⁰R_λ (R_p R(a, θ)) instead of
//! (⁰R_λ R_p) R(a, θ) and ABA dividing by D through 1/D.
//!
//! On x86-64 with AVX2 and FMA (detected at run time,
//! `is_x86_feature_detected!`) the kernels run in a copy compiled for them,
//! otherwise in the baseline build; neither fuses a multiply and an add, so
//! both give the same bits. The calls allocate nothing once a
//! [`BatchData`] exists.
//!
//! ```
//! use hand_dynamics::batch::{self, BatchData};
//! let model = hand_kinematics::builtin::seed_finger().unwrap();
//! let mut data = BatchData::new(&model);
//! // Three states of the 4-coordinate finger, one row each.
//! let q = [0.1, 0.5, 0.4, 0.2, 0.0, 0.3, 0.2, 0.1, -0.2, 0.1, 0.6, 0.3];
//! let (qd, qdd) = ([0.5; 12], [1.0; 12]);
//! let mut tau = [0.0; 12];
//! batch::rnea(&model, &mut data, &q, &qd, &qdd, &mut tau).unwrap();
//! let mut one = hand_dynamics::DynamicsData::new(&model);
//! let expected = hand_dynamics::rnea(&model, &mut one, &q[4..8], &[0.5; 4], &[1.0; 4]).unwrap();
//! assert!((tau[4] - expected[0]).abs() < 1e-12);
//! ```

mod aba;
mod buffers;
mod crba;
mod lane_sin_cos;
mod lane_spatial;
mod lanes;
mod local_pose;
mod position_terms;
mod rnea;

use hand_check::InputError;
use hand_kinematics::Model;

use crate::error::{DynamicsError, Result};
use buffers::Buffers;
use lanes::Lanes;

/// States per block: the SIMD width, f64 lanes of one AVX2 register.
pub const LANES: usize = 4;

/// The instructions the batch kernels run with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum InstructionSet {
    /// The build's target (SSE2 on baseline x86-64): two 2-lane registers
    /// per block operation.
    Baseline,
    /// AVX2 and FMA (x86-64, detected at run time): one 4-lane register.
    Avx2Fma,
}

impl InstructionSet {
    /// The best set this processor supports.
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
                return InstructionSet::Avx2Fma;
            }
        }
        InstructionSet::Baseline
    }

    fn supported(self) -> bool {
        match self {
            InstructionSet::Baseline => true,
            InstructionSet::Avx2Fma => InstructionSet::detect() == InstructionSet::Avx2Fma,
        }
    }
}

/// Working memory of the batch algorithms for one [`Model`]: the buffers of
/// one block of [`LANES`] states, and the [`InstructionSet`] the calls use.
#[derive(Debug, Clone)]
pub struct BatchData {
    buffers: Buffers<LANES>,
    instruction_set: InstructionSet,
}

impl BatchData {
    /// Buffers sized for `model`, running with [`InstructionSet::detect`].
    pub fn new(model: &Model) -> Self {
        Self {
            buffers: Buffers::new(model),
            instruction_set: InstructionSet::detect(),
        }
    }

    /// Buffers sized for `model` that run with `instruction_set` (to compare
    /// the baseline build with AVX2 on one machine); an error when this
    /// processor lacks it.
    pub fn with_instruction_set(model: &Model, instruction_set: InstructionSet) -> Result<Self> {
        if !instruction_set.supported() {
            return Err(DynamicsError::Unsupported(format!(
                "batch: this processor does not support {instruction_set:?}"
            )));
        }
        Ok(Self {
            buffers: Buffers::new(model),
            instruction_set,
        })
    }

    /// The instruction set the calls run with.
    pub fn instruction_set(&self) -> InstructionSet {
        self.instruction_set
    }

    fn check_model(&self, model: &Model) -> Result<()> {
        if self.buffers.fits(model) {
            return Ok(());
        }
        Err(InputError::InvalidParameter {
            what: "batch data".into(),
            reason: format!(
                "sized for another model ({} joints, {} coordinates; model `{}` has {}, {})",
                self.buffers.rotations.len(),
                self.buffers.q.len(),
                model.name,
                model.nj(),
                model.nq()
            ),
        }
        .into())
    }
}

/// τ_i = RNEA(q_i, q̇_i, q̈_i) ([`crate::rnea()`]) of every state i: `q`,
/// `qd`, `qdd` and `tau` are N rows of nq (row-major). Errors name the
/// argument (and the state) of a length that is not N rows of nq or of a
/// value that is not finite.
pub fn rnea(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) -> Result<()> {
    let n = checked_states(model, data, [("q", q), ("qd", qd), ("qdd", qdd)])?;
    hand_check::check_len("tau (output)", n * model.nq(), tau.len())?;
    run::<RneaKernel>(model, data, [q, qd, qdd], tau).map_err(|e| e.into_error(model))
}

/// M(q_i) ([`crate::crba()`]) of every state i: `q` is N rows of nq,
/// `mass_matrices` N blocks of nq × nq (symmetric, both triangles; row-major
/// and column-major alike). Errors as [`rnea()`].
pub fn crba(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    mass_matrices: &mut [f64],
) -> Result<()> {
    let n = checked_states(model, data, [("q", q)])?;
    let nq = model.nq();
    hand_check::check_len("mass_matrices (output)", n * nq * nq, mass_matrices.len())?;
    run::<CrbaKernel>(model, data, [q, &[], &[]], mass_matrices).map_err(|e| e.into_error(model))
}

/// q̈_i = ABA(q_i, q̇_i, τ_i) ([`crate::aba()`]: actuation only, armature
/// included) of every state i, for a model without couplings (others get
/// [`DynamicsError::Unsupported`]); rows as [`rnea()`]. A state whose
/// articulated inertia is singular is an error naming the joint and state.
pub fn aba(
    model: &Model,
    data: &mut BatchData,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    qdd: &mut [f64],
) -> Result<()> {
    if model.has_couplings() {
        return Err(DynamicsError::Unsupported(format!(
            "batch::aba: model `{}` has coupled joints; use forward_dynamics (reduced M⁻¹)",
            model.name
        )));
    }
    let n = checked_states(model, data, [("q", q), ("qd", qd), ("tau", tau)])?;
    hand_check::check_len("qdd (output)", n * model.nq(), qdd.len())?;
    run::<AbaKernel>(model, data, [q, qd, tau], qdd).map_err(|e| e.into_error(model))
}

/// The number of states N of the first argument (its length a multiple of
/// nq), every argument N rows of nq and finite.
fn checked_states<const K: usize>(
    model: &Model,
    data: &BatchData,
    args: [(&str, &[f64]); K],
) -> Result<usize> {
    data.check_model(model)?;
    let nq = model.nq();
    let (first, values) = args[0];
    if nq == 0 || values.len() % nq != 0 {
        return Err(hand_check::invalid(
            first,
            format!(
                "length {} is not a whole number of rows of nq = {nq} (one row per state)",
                values.len()
            ),
        )
        .into());
    }
    let n = values.len() / nq;
    for (what, values) in args {
        if values.len() != n * nq {
            return Err(InputError::LengthMismatch {
                what: format!("{what} ({n} states of nq = {nq}, as {first})"),
                unit: None,
                expected: n * nq,
                got: values.len(),
            }
            .into());
        }
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            let state = k / nq;
            hand_check::check_finite(
                &format!("{what} of state {state}"),
                &values[state * nq..(state + 1) * nq],
            )?;
        }
    }
    Ok(n)
}

/// One algorithm's kernel on a block of lanes, and the length of its result
/// row. Each kernel is compiled on its own (one function per kernel and
/// instruction set): one function holding all three kernels, everything
/// inlined, took the optimiser several times as long to compile.
trait Kernel {
    /// The result entries per state.
    fn row(nq: usize) -> usize;
    /// The kernel on one block: `b.out` from `b.q`, `b.qd`, `b.x`; a
    /// singular articulated inertia as (joint, lane, D).
    fn block<const N: usize>(
        model: &Model,
        b: &mut Buffers<N>,
    ) -> std::result::Result<(), (usize, usize, f64)>;
}

/// τ of the RNEA.
struct RneaKernel;
/// M of the CRBA (nq × nq, row-major).
struct CrbaKernel;
/// q̈ of the ABA.
struct AbaKernel;

impl Kernel for RneaKernel {
    fn row(nq: usize) -> usize {
        nq
    }
    #[inline(always)]
    fn block<const N: usize>(
        model: &Model,
        b: &mut Buffers<N>,
    ) -> std::result::Result<(), (usize, usize, f64)> {
        rnea::rnea_block(model, b);
        Ok(())
    }
}

impl Kernel for CrbaKernel {
    fn row(nq: usize) -> usize {
        nq * nq
    }
    #[inline(always)]
    fn block<const N: usize>(
        model: &Model,
        b: &mut Buffers<N>,
    ) -> std::result::Result<(), (usize, usize, f64)> {
        crba::crba_block(model, b);
        Ok(())
    }
}

impl Kernel for AbaKernel {
    fn row(nq: usize) -> usize {
        nq
    }
    #[inline(always)]
    fn block<const N: usize>(
        model: &Model,
        b: &mut Buffers<N>,
    ) -> std::result::Result<(), (usize, usize, f64)> {
        aba::aba_block(model, b)
    }
}

/// A state whose ABA found a singular articulated inertia: (state, joint, D).
struct SingularState(usize, usize, f64);

impl SingularState {
    fn into_error(self, model: &Model) -> DynamicsError {
        DynamicsError::Singular(format!(
            "articulated inertia about joint `{}` in state {} (D = {})",
            model.joints()[self.1].name,
            self.0,
            self.2
        ))
    }
}

/// Runs kernel `K` on every block with the data's instruction set.
fn run<K: Kernel>(
    model: &Model,
    data: &mut BatchData,
    inputs: [&[f64]; 3],
    out: &mut [f64],
) -> std::result::Result<(), SingularState> {
    match data.instruction_set {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `BatchData` holds `Avx2Fma` only where the processor has
        // AVX2 and FMA (`InstructionSet::detect`).
        InstructionSet::Avx2Fma => unsafe {
            run_avx2_fma::<K>(model, &mut data.buffers, inputs, out)
        },
        _ => run_baseline::<K>(model, &mut data.buffers, inputs, out),
    }
}

#[inline(never)]
fn run_baseline<K: Kernel>(
    model: &Model,
    buffers: &mut Buffers<LANES>,
    inputs: [&[f64]; 3],
    out: &mut [f64],
) -> std::result::Result<(), SingularState> {
    run_blocks::<LANES, K>(model, buffers, inputs, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn run_avx2_fma<K: Kernel>(
    model: &Model,
    buffers: &mut Buffers<LANES>,
    inputs: [&[f64]; 3],
    out: &mut [f64],
) -> std::result::Result<(), SingularState> {
    run_blocks::<LANES, K>(model, buffers, inputs, out)
}

/// Every block of [`LANES`] states: its rows into lanes (the last state
/// repeated in a short block's spare lanes), the kernel, its lanes back
/// into the rows of `out`.
#[inline(always)]
fn run_blocks<const N: usize, K: Kernel>(
    model: &Model,
    b: &mut Buffers<N>,
    inputs: [&[f64]; 3],
    out: &mut [f64],
) -> std::result::Result<(), SingularState> {
    let nq = model.nq();
    let n = inputs[0].len() / nq;
    let row = K::row(nq);
    for first in (0..n).step_by(N) {
        let count = N.min(n - first);
        for (lanes, values) in [&mut b.q, &mut b.qd, &mut b.x].into_iter().zip(inputs) {
            if !values.is_empty() {
                load(lanes, values, first, count, nq);
            }
        }
        K::block(model, b).map_err(|(joint, lane, d)| SingularState(first + lane, joint, d))?;
        for lane in 0..count {
            let state = &mut out[(first + lane) * row..(first + lane + 1) * row];
            for (o, v) in state.iter_mut().zip(&b.out) {
                *o = v.0[lane];
            }
        }
    }
    Ok(())
}

/// Rows first..first + count of `values` (rows of nq) into one lane each.
#[inline(always)]
fn load<const N: usize>(
    lanes: &mut [Lanes<N>],
    values: &[f64],
    first: usize,
    count: usize,
    nq: usize,
) {
    for lane in 0..N {
        let state = first + lane.min(count - 1);
        let row = &values[state * nq..(state + 1) * nq];
        for (l, v) in lanes.iter_mut().zip(row) {
            l.0[lane] = *v;
        }
    }
}
