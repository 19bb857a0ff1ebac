//! The training objective of an MLP: the mean squared error over a fixed
//! data set and its back-propagation gradient, evaluated block by block of
//! rows so that every intermediate stays in the CPU caches.

use nalgebra::{DMatrix, DVector};

use crate::activation::Activation;
use crate::error::{check_count, check_finite, NnError, Result};
use crate::mlp::Architecture;
use crate::objective::Objective;

/// Rows per block: the block of a 32-input layer is 64 KiB.
pub(crate) const BLOCK_ROWS: usize = 256;

/// Independent partial sums of the dot products (fixed, so the result does
/// not depend on the SIMD width).
pub(crate) const LANES: usize = 8;

/// The mean-squared-error objective of an MLP on a fixed data set, as a
/// function of the flat parameter vector w (layout in [`crate::Mlp`]):
/// C(w) and ∇C(w) as below.
///
/// All buffers are allocated by [`MseObjective::new`]; evaluations allocate
/// nothing. One evaluation costs O(N·P) time (2 N·P multiply–adds for cost
/// and gradient) and O(B·Σ n_l) working memory besides the data.
///
/// # Cost and gradient
///
/// C(w) = 1/(N·m) · Σ_s Σ_k (y_k(x_s; w) − t_{sk})² (mean over the N samples
/// and m outputs, no ½: MATLAB's `mse`). With the layer outputs of a block
/// of samples as matrices A⁽ˡ⁾ (rows = samples) the forward pass is
/// A⁽ˡ⁾ = f_l(A⁽ˡ⁻¹⁾ W⁽ˡ⁾ᵀ + 1 b⁽ˡ⁾ᵀ), A⁽⁰⁾ = X, and back-propagation
/// Δ⁽ᴸ⁾ = 2/(N·m) (A⁽ᴸ⁾ − T) ⊙ f_L′, Δ⁽ˡ⁻¹⁾ = (Δ⁽ˡ⁾ W⁽ˡ⁾) ⊙ f_{l−1}′,
/// ∂C/∂W⁽ˡ⁾ = Σ_blocks Δ⁽ˡ⁾ᵀ A⁽ˡ⁻¹⁾, ∂C/∂b⁽ˡ⁾ = Σ_blocks Δ⁽ˡ⁾ᵀ 1
/// (f′ written through the outputs, [`Activation::derivative_from_output`]).
///
/// # Evaluation order
///
/// The N samples are processed in blocks of 256 rows; each block
/// goes forward through all layers and straight back, adding its share to
/// the gradient, so the training matrix is read once per evaluation and the
/// block buffers (B × n_l per layer) stay in L1/L2. Within a block the
/// products are column operations over the B rows (y ← y + w x) and dot
/// products with 8 independent partial sums, which the compiler
/// turns into SIMD code; on x86-64 CPUs with AVX2 the same code is compiled
/// a second time for AVX2 and chosen at run time. No fused multiply–add is
/// used and the order of every sum is fixed, so both versions give the same
/// bits.
#[derive(Debug, Clone)]
pub struct MseObjective {
    architecture: Architecture,
    /// N × n_0, column-major.
    inputs: DMatrix<f64>,
    /// N × m, column-major.
    targets: DMatrix<f64>,
    /// Per layer: the block of A⁽ˡ⁾, column j at `j * BLOCK_ROWS`.
    activations: Vec<Vec<f64>>,
    /// Per layer: the block of Δ⁽ˡ⁾, same layout.
    deltas: Vec<Vec<f64>>,
}

impl MseObjective {
    /// The objective of `architecture` on `inputs` (N × n_0) and `targets`
    /// (N × m). Errors name empty data, mismatched rows or columns and
    /// non-finite entries.
    pub fn new(
        architecture: Architecture,
        inputs: &DMatrix<f64>,
        targets: &DMatrix<f64>,
    ) -> Result<Self> {
        architecture.validate()?;
        if inputs.nrows() == 0 {
            return Err(NnError::InsufficientData {
                what: "MSE objective".into(),
                reason: "the input matrix has no rows".into(),
            });
        }
        check_count(
            "input matrix",
            "columns",
            architecture.inputs(),
            inputs.ncols(),
        )?;
        check_count(
            "target matrix",
            "columns",
            architecture.outputs(),
            targets.ncols(),
        )?;
        check_count("target matrix", "rows", inputs.nrows(), targets.nrows())?;
        check_finite("input matrix", inputs.as_slice())?;
        check_finite("target matrix", targets.as_slice())?;
        let buffers = || -> Vec<Vec<f64>> {
            architecture
                .layers()
                .iter()
                .map(|l| vec![0.0; l.neurons * BLOCK_ROWS])
                .collect()
        };
        Ok(Self {
            activations: buffers(),
            deltas: buffers(),
            architecture,
            inputs: inputs.clone(),
            targets: targets.clone(),
        })
    }

    /// The architecture.
    pub fn architecture(&self) -> &Architecture {
        &self.architecture
    }

    /// Number of samples N.
    pub fn samples(&self) -> usize {
        self.inputs.nrows()
    }

    /// C(w) only (forward pass, no back-propagation).
    /// Errors when `params` does not have the architecture's P entries.
    pub fn cost(&mut self, params: &DVector<f64>) -> Result<f64> {
        let p = self.architecture.n_params();
        check_count("MSE parameter vector", "entries", p, params.len())?;
        Ok(dispatch(self, params.as_slice(), None))
    }

    /// C(w), writing ∇C(w) into `grad`. Errors when `params` or `grad` does
    /// not have the architecture's P entries.
    pub fn cost_gradient(&mut self, params: &DVector<f64>, grad: &mut DVector<f64>) -> Result<f64> {
        let p = self.architecture.n_params();
        check_count("MSE parameter vector", "entries", p, params.len())?;
        check_count("MSE gradient buffer", "entries", p, grad.len())?;
        Ok(dispatch(self, params.as_slice(), Some(grad.as_mut_slice())))
    }
}

impl Objective for MseObjective {
    fn evaluate(&mut self, x: &DVector<f64>, grad: &mut DVector<f64>) -> Result<f64> {
        self.cost_gradient(x, grad)
    }
}

/// Runs [`evaluate_blocks`] compiled for AVX2 when the CPU has it.
fn dispatch(obj: &mut MseObjective, params: &[f64], grad: Option<&mut [f64]>) -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked just above), the only
            // requirement of a `target_feature(enable = "avx2")` function.
            return unsafe { evaluate_blocks_avx2(obj, params, grad) };
        }
    }
    evaluate_blocks(obj, params, grad)
}

/// [`evaluate_blocks`] compiled with AVX2 enabled.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn evaluate_blocks_avx2(
    obj: &mut MseObjective,
    params: &[f64],
    grad: Option<&mut [f64]>,
) -> f64 {
    evaluate_blocks(obj, params, grad)
}

/// The whole evaluation: C(w), and ∇C(w) into `grad` when given.
#[inline(always)]
fn evaluate_blocks(obj: &mut MseObjective, params: &[f64], mut grad: Option<&mut [f64]>) -> f64 {
    let n = obj.inputs.nrows();
    let m = obj.architecture.outputs();
    let scale = 2.0 / (n * m) as f64;
    if let Some(g) = grad.as_deref_mut() {
        g.fill(0.0);
    }
    let mut sum = 0.0;
    let mut r0 = 0;
    while r0 < n {
        let b = BLOCK_ROWS.min(n - r0);
        forward_block(obj, params, r0, b);
        sum += match grad.as_deref_mut() {
            Some(g) => backward_block(obj, params, g, r0, b, scale),
            None => block_squared_error(obj, r0, b),
        };
        r0 += b;
    }
    sum / (n * m) as f64
}

/// Rows `r0 .. r0 + b` of column `k` of the layer-`l` input: the data for
/// l = 0, else the block of A⁽ˡ⁻¹⁾.
#[inline(always)]
fn layer_input<'a>(
    inputs: &'a DMatrix<f64>,
    before: &'a [Vec<f64>],
    l: usize,
    k: usize,
    r0: usize,
    b: usize,
) -> &'a [f64] {
    if l == 0 {
        let n = inputs.nrows();
        &inputs.as_slice()[k * n + r0..k * n + r0 + b]
    } else {
        &before[l - 1][k * BLOCK_ROWS..k * BLOCK_ROWS + b]
    }
}

/// Fills the blocks of A⁽¹⁾ … A⁽ᴸ⁾ for rows `r0 .. r0 + b`.
#[inline(always)]
fn forward_block(obj: &mut MseObjective, params: &[f64], r0: usize, b: usize) {
    let arch = &obj.architecture;
    let n = obj.inputs.nrows();
    for (l, spec) in arch.layers().iter().enumerate() {
        let (n_in, n_out) = (arch.layer_inputs(l), spec.neurons);
        let offset = arch.layer_offset(l);
        let weights = &params[offset..offset + n_out * n_in];
        let biases = &params[offset + n_out * n_in..offset + n_out * (n_in + 1)];
        let (before, rest) = obj.activations.split_at_mut(l);
        let input = if l == 0 {
            Columns {
                data: obj.inputs.as_slice(),
                stride: n,
                base: r0,
            }
        } else {
            Columns {
                data: &before[l - 1],
                stride: BLOCK_ROWS,
                base: 0,
            }
        };
        let out = &mut rest[0];
        // Groups of GROUP neurons, then the remaining ones singly.
        let grouped = n_out - n_out % GROUP;
        let (head, tail) = out.split_at_mut(grouped * BLOCK_ROWS);
        for (g, zs) in head.chunks_exact_mut(GROUP * BLOCK_ROWS).enumerate() {
            let j = g * GROUP;
            let w = &weights[j * n_in..(j + GROUP) * n_in];
            net_inputs::<GROUP>(zs, w, &biases[j..j + GROUP], &input, b);
        }
        for (i, zs) in tail.chunks_exact_mut(BLOCK_ROWS).enumerate() {
            let j = grouped + i;
            let w = &weights[j * n_in..(j + 1) * n_in];
            net_inputs::<1>(zs, w, &biases[j..j + 1], &input, b);
        }
        for column in out.chunks_exact_mut(BLOCK_ROWS) {
            apply(spec.activation, &mut column[..b]);
        }
    }
}

/// Rows per register tile of [`net_inputs`].
const TILE: usize = 8;

/// Column-major rows of a layer input: entry (r, k) of the block is
/// `data[k * stride + base + r]`.
struct Columns<'a> {
    data: &'a [f64],
    stride: usize,
    base: usize,
}

impl Columns<'_> {
    /// Rows `r .. r + len` of column `k`.
    #[inline(always)]
    fn rows(&self, k: usize, r: usize, len: usize) -> &[f64] {
        let start = k * self.stride + self.base + r;
        &self.data[start..start + len]
    }
}

/// Neurons per register tile of [`net_inputs`].
const GROUP: usize = 4;

/// z_{rj} = b_j + Σ_k w_{jk} x_{rk} (k in order) for the first `b` rows of
/// the J columns of `z` (column j at `j * BLOCK_ROWS`), with the J weight
/// rows `w` (row-major, J × n_in): [`TILE`] rows × J neurons at a time with
/// the partial sums in registers, each input tile loaded once for J neurons.
#[inline(always)]
fn net_inputs<const J: usize>(z: &mut [f64], w: &[f64], bias: &[f64], x: &Columns<'_>, b: usize) {
    let n_in = w.len() / J;
    let mut r = 0;
    while r + TILE <= b {
        let mut acc = [[0.0; TILE]; J];
        for (a, &bj) in acc.iter_mut().zip(bias) {
            *a = [bj; TILE];
        }
        for k in 0..n_in {
            let xs = x.rows(k, r, TILE);
            for (jj, a) in acc.iter_mut().enumerate() {
                let wk = w[jj * n_in + k];
                for (ai, xi) in a.iter_mut().zip(xs) {
                    *ai += wk * xi;
                }
            }
        }
        for (jj, a) in acc.iter().enumerate() {
            z[jj * BLOCK_ROWS + r..jj * BLOCK_ROWS + r + TILE].copy_from_slice(a);
        }
        r += TILE;
    }
    for i in r..b {
        for jj in 0..J {
            z[jj * BLOCK_ROWS + i] = (0..n_in).fold(bias[jj], |acc, k| {
                acc + w[jj * n_in + k] * x.rows(k, i, 1)[0]
            });
        }
    }
}

/// Σ (y − t)² over the block's outputs (after [`forward_block`]).
#[inline(always)]
fn block_squared_error(obj: &MseObjective, r0: usize, b: usize) -> f64 {
    let n = obj.inputs.nrows();
    let out = &obj.activations[obj.activations.len() - 1];
    let mut sum = 0.0;
    for (k, column) in out.chunks_exact(BLOCK_ROWS).enumerate() {
        let t = &obj.targets.as_slice()[k * n + r0..k * n + r0 + b];
        for (y, t) in column[..b].iter().zip(t) {
            let e = y - t;
            sum += e * e;
        }
    }
    sum
}

/// Back-propagation of the block (after [`forward_block`]): adds its share
/// of ∇C to `grad` and returns its Σ (y − t)².
#[inline(always)]
fn backward_block(
    obj: &mut MseObjective,
    params: &[f64],
    grad: &mut [f64],
    r0: usize,
    b: usize,
    scale: f64,
) -> f64 {
    let n = obj.inputs.nrows();
    let arch = &obj.architecture;
    let layers = arch.layers();
    let last = layers.len() - 1;
    let mut sum = 0.0;
    // Δ⁽ᴸ⁾ = scale (y − t) ⊙ f_L′(y)
    let act_out = layers[last].activation;
    for (k, (d, y)) in obj.deltas[last]
        .chunks_exact_mut(BLOCK_ROWS)
        .zip(obj.activations[last].chunks_exact(BLOCK_ROWS))
        .enumerate()
    {
        let t = &obj.targets.as_slice()[k * n + r0..k * n + r0 + b];
        for ((d, y), t) in d[..b].iter_mut().zip(&y[..b]).zip(t) {
            let e = y - t;
            sum += e * e;
            *d = scale * e * act_out.derivative_from_output(*y);
        }
    }
    for l in (0..=last).rev() {
        let (n_in, n_out) = (arch.layer_inputs(l), layers[l].neurons);
        let offset = arch.layer_offset(l);
        let (gw, gb) = grad[offset..offset + n_out * (n_in + 1)].split_at_mut(n_out * n_in);
        let (lower, upper) = obj.deltas.split_at_mut(l);
        let delta = &upper[0];
        let before = &obj.activations[..l];
        // ∂C/∂W⁽ˡ⁾[j, k] += Δ⁽ˡ⁾[:, j] · A⁽ˡ⁻¹⁾[:, k], ∂C/∂b⁽ˡ⁾[j] += Σ Δ⁽ˡ⁾[:, j]
        for (j, d) in delta.chunks_exact(BLOCK_ROWS).enumerate() {
            let d = &d[..b];
            for (k, g) in gw[j * n_in..(j + 1) * n_in].iter_mut().enumerate() {
                *g += dot(d, layer_input(&obj.inputs, before, l, k, r0, b));
            }
            gb[j] += dot_ones(d);
        }
        if l > 0 {
            // Δ⁽ˡ⁻¹⁾[:, k] = (Σ_j W⁽ˡ⁾[j, k] Δ⁽ˡ⁾[:, j]) ⊙ f′(A⁽ˡ⁻¹⁾[:, k])
            let weights = &params[offset..offset + n_out * n_in];
            let act = layers[l - 1].activation;
            for (k, (dk, ak)) in lower[l - 1]
                .chunks_exact_mut(BLOCK_ROWS)
                .zip(obj.activations[l - 1].chunks_exact(BLOCK_ROWS))
                .enumerate()
            {
                let dk = &mut dk[..b];
                dk.fill(0.0);
                for (j, d) in delta.chunks_exact(BLOCK_ROWS).enumerate() {
                    axpy(dk, weights[j * n_in + k], &d[..b]);
                }
                for (d, a) in dk.iter_mut().zip(&ak[..b]) {
                    *d *= act.derivative_from_output(*a);
                }
            }
        }
    }
    sum
}

/// y ← y + a x.
#[inline(always)]
fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    for (y, x) in y.iter_mut().zip(x) {
        *y += a * x;
    }
}

/// y ← f(y) element-wise.
#[inline(always)]
fn apply(f: Activation, y: &mut [f64]) {
    match f {
        Activation::Linear => {}
        _ => y.iter_mut().for_each(|v| *v = f.apply(*v)),
    }
}

/// Σ aᵢ bᵢ with [`LANES`] partial sums (lane i takes indices ≡ i mod
/// LANES), added in order at the end, then the tail.
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; LANES];
    let (ca, cb) = (a.chunks_exact(LANES), b.chunks_exact(LANES));
    let (ta, tb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for i in 0..LANES {
            acc[i] += x[i] * y[i];
        }
    }
    let mut s = acc.iter().sum::<f64>();
    for (x, y) in ta.iter().zip(tb) {
        s += x * y;
    }
    s
}

/// Σ aᵢ with the same partial sums as [`dot`].
#[inline(always)]
fn dot_ones(a: &[f64]) -> f64 {
    let mut acc = [0.0; LANES];
    let ca = a.chunks_exact(LANES);
    let tail = ca.remainder();
    for x in ca {
        for i in 0..LANES {
            acc[i] += x[i];
        }
    }
    acc.iter().sum::<f64>() + tail.iter().sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mlp::{LayerSpec, Mlp};

    #[test]
    fn blocked_cost_equals_the_per_sample_forward_pass_over_several_blocks() {
        // 2 hidden layers, 2 outputs, N not a multiple of the block size.
        let arch = Architecture::new(
            3,
            &[
                LayerSpec::new(5, Activation::Sigmoid),
                LayerSpec::new(4, Activation::Tanh),
            ],
            LayerSpec::new(2, Activation::Linear),
        )
        .unwrap();
        let n = 2 * BLOCK_ROWS + 37;
        let x = DMatrix::from_fn(n, 3, |i, k| ((i * 7 + k * 13) % 29) as f64 / 14.0 - 1.0);
        let t = DMatrix::from_fn(n, 2, |i, k| ((i + 3 * k) % 5) as f64 / 4.0);
        let p = DVector::from_fn(arch.n_params(), |i, _| ((i * 37) % 19) as f64 / 9.0 - 1.0);
        let net = Mlp::new(arch.clone(), p.clone()).unwrap();
        let y = net.forward_batch(&x).unwrap();
        let expected = (&y - &t).map(|e| e * e).sum() / (2 * n) as f64;
        let mut obj = MseObjective::new(arch, &x, &t).unwrap();
        let mut g = DVector::zeros(p.len());
        let c = obj.cost(&p).unwrap();
        assert!(
            (c - expected).abs() <= 1e-13 * expected,
            "{c} vs {expected}"
        );
        assert_eq!(
            obj.cost_gradient(&p, &mut g).unwrap().to_bits(),
            c.to_bits()
        );
        // A second evaluation starts from a clean gradient.
        let g1 = g.clone();
        obj.cost_gradient(&p, &mut g).unwrap();
        assert_eq!(g, g1);
    }

    #[test]
    fn parameter_and_gradient_lengths_are_checked() {
        let arch = Architecture::paper_default(2, 1).unwrap();
        let x = DMatrix::from_element(3, 2, 0.5);
        let t = DMatrix::from_element(3, 1, 0.25);
        let mut obj = MseObjective::new(arch.clone(), &x, &t).unwrap();
        let p = arch.n_params();
        let short = DVector::zeros(p - 1);
        let err = obj.cost(&short).unwrap_err().to_string();
        assert!(err.contains("MSE parameter vector"), "{err}");
        let mut g = DVector::zeros(p + 1);
        let err = obj
            .cost_gradient(&DVector::zeros(p), &mut g)
            .unwrap_err()
            .to_string();
        assert!(err.contains("MSE gradient buffer"), "{err}");
        assert!(obj.evaluate(&short, &mut DVector::zeros(p)).is_err());
    }

    #[test]
    fn simd_build_gives_the_same_bits_as_the_portable_one() {
        let arch = Architecture::paper_default(7, 2).unwrap();
        let n = BLOCK_ROWS + 61;
        let x = DMatrix::from_fn(n, 7, |i, k| ((i * 5 + k * 11) % 23) as f64 / 7.0 - 1.5);
        let t = DMatrix::from_fn(n, 2, |i, k| ((i * 3 + k) % 7) as f64 / 6.0);
        let p: Vec<f64> = (0..arch.n_params())
            .map(|i| ((i * 29) % 17) as f64 / 8.0 - 1.0)
            .collect();
        let mut obj = MseObjective::new(arch.clone(), &x, &t).unwrap();
        let (mut g1, mut g2) = (vec![0.0; p.len()], vec![0.0; p.len()]);
        let c1 = dispatch(&mut obj, &p, Some(&mut g1));
        let c2 = evaluate_blocks(&mut obj, &p, Some(&mut g2));
        assert_eq!(c1.to_bits(), c2.to_bits());
        assert!(g1.iter().zip(&g2).all(|(a, b)| a.to_bits() == b.to_bits()));
    }

    #[test]
    fn dot_products_sum_every_entry() {
        let a: Vec<f64> = (0..21).map(|i| i as f64).collect();
        let b: Vec<f64> = (0..21).map(|i| (i % 3) as f64).collect();
        let expected: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
        assert_eq!(dot(&a, &b), expected);
        assert_eq!(dot_ones(&a), 210.0);
        assert_eq!(dot(&a[..3], &b[..3]), 5.0);
    }
}
