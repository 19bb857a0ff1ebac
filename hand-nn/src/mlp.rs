//! Feed-forward multilayer perceptron: architecture, forward pass and the
//! analytic (back-propagation) gradient of the mean squared error.
//!
//! # Parameter layout
//!
//! All weights and biases live in one flat vector w ∈ ℝᴾ so that the
//! optimisers only see a function `w ↦ (C(w), ∇C(w))`. Layer l (l = 1 … L,
//! the last one being the output layer) maps a⁽ˡ⁻¹⁾ ∈ ℝ^{n_{l−1}} to
//! a⁽ˡ⁾ = f_l(W⁽ˡ⁾ a⁽ˡ⁻¹⁾ + b⁽ˡ⁾) ∈ ℝ^{n_l}, with a⁽⁰⁾ = x. Its block in w is
//! `W⁽ˡ⁾` row by row (the n_{l−1} incoming weights of neuron 1, then of
//! neuron 2, …) followed by `b⁽ˡ⁾`, so P = Σ_l n_l (n_{l−1} + 1).
//!
//! # Cost
//!
//! C(w) = 1/(N·m) · Σ_{s=1}^{N} Σ_{k=1}^{m} (y_k(x_s; w) − t_{sk})², the plain
//! mean of the squared errors over all N samples and m outputs, **without**
//! a factor ½ (MATLAB's `mse` performance). Its gradient is
//! ∇C = 2/(N·m) · Σ_s Σ_k (y_k − t_{sk}) ∂y_k/∂w, computed by
//! back-propagation: δ⁽ᴸ⁾ = 2/(N·m) (y − t) ⊙ f_L′, δ⁽ˡ⁻¹⁾ = (W⁽ˡ⁾ᵀ δ⁽ˡ⁾) ⊙
//! f_{l−1}′, ∂C/∂W⁽ˡ⁾ = Σ_s δ⁽ˡ⁾ a⁽ˡ⁻¹⁾ᵀ, ∂C/∂b⁽ˡ⁾ = Σ_s δ⁽ˡ⁾.

use nalgebra::{DMatrix, DMatrixView, DMatrixViewMut, DVector};
use serde::{Deserialize, Serialize};

use crate::activation::Activation;
use crate::error::{check_finite, check_len, NnError, Result};
use crate::optimiser::Objective;

/// One layer: its number of neurons and their transfer function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct LayerSpec {
    /// Number of neurons n_l (≥ 1).
    pub neurons: usize,
    /// Transfer function f_l.
    pub activation: Activation,
}

impl LayerSpec {
    /// A layer of `neurons` neurons with transfer function `activation`.
    pub fn new(neurons: usize, activation: Activation) -> Self {
        Self {
            neurons,
            activation,
        }
    }
}

/// The shape of a network: number of inputs and the layers after the input,
/// the last of which is the output layer.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Architecture {
    inputs: usize,
    layers: Vec<LayerSpec>,
}

impl Architecture {
    /// A network with `inputs` inputs, the given hidden layers (any number,
    /// possibly none) and an output layer `output`.
    ///
    /// Errors name the offending item: zero inputs, a hidden layer with zero
    /// neurons, zero outputs.
    pub fn new(inputs: usize, hidden: &[LayerSpec], output: LayerSpec) -> Result<Self> {
        let mut layers = hidden.to_vec();
        layers.push(output);
        let arch = Self { inputs, layers };
        arch.validate()?;
        Ok(arch)
    }

    /// The network of the source study: one hidden layer of 10 sigmoid
    /// neurons, f(x) = 1/(1 + e^(−x)), and a linear output layer of
    /// `outputs` neurons.
    pub fn paper_default(inputs: usize, outputs: usize) -> Result<Self> {
        Self::new(
            inputs,
            &[LayerSpec::new(10, Activation::Sigmoid)],
            LayerSpec::new(outputs, Activation::Linear),
        )
    }

    /// Checks that every size is at least 1 (used after deserialisation too).
    pub fn validate(&self) -> Result<()> {
        if self.inputs == 0 {
            return Err(NnError::InvalidParameter {
                what: "number of network inputs".into(),
                reason: "must be at least 1".into(),
            });
        }
        let Some((output, hidden)) = self.layers.split_last() else {
            return Err(NnError::InvalidParameter {
                what: "network layers".into(),
                reason: "an output layer is required".into(),
            });
        };
        if let Some(i) = hidden.iter().position(|l| l.neurons == 0) {
            return Err(NnError::InvalidParameter {
                what: format!("hidden layer {}", i + 1),
                reason: "has zero neurons".into(),
            });
        }
        if output.neurons == 0 {
            return Err(NnError::InvalidParameter {
                what: "number of network outputs".into(),
                reason: "must be at least 1".into(),
            });
        }
        Ok(())
    }

    /// Number of inputs n_0.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// Number of outputs n_L.
    pub fn outputs(&self) -> usize {
        self.layers.last().map_or(0, |l| l.neurons)
    }

    /// The layers after the input (hidden layers, then the output layer).
    pub fn layers(&self) -> &[LayerSpec] {
        &self.layers
    }

    /// Number of inputs of layer `l` (0-based): n_{l−1}.
    pub fn layer_inputs(&self, l: usize) -> usize {
        if l == 0 {
            self.inputs
        } else {
            self.layers[l - 1].neurons
        }
    }

    /// Offset of layer `l`'s block (W⁽ˡ⁾ row-major, then b⁽ˡ⁾) in the flat
    /// parameter vector.
    pub fn layer_offset(&self, l: usize) -> usize {
        (0..l)
            .map(|k| self.layers[k].neurons * (self.layer_inputs(k) + 1))
            .sum()
    }

    /// Total number of parameters P = Σ_l n_l (n_{l−1} + 1).
    pub fn n_params(&self) -> usize {
        self.layer_offset(self.layers.len())
    }

    /// Total number of neurons Σ_l n_l (the size of the activation buffers).
    fn n_neurons(&self) -> usize {
        self.layers.iter().map(|l| l.neurons).sum()
    }
}

/// Buffers for one forward pass of one sample through a network of a given
/// [`Architecture`]: the outputs a⁽ˡ⁾ of every layer, stored flat.
/// Allocated once by [`MlpWorkspace::new`]; [`Mlp::forward`] allocates
/// nothing.
#[derive(Debug, Clone)]
pub struct MlpWorkspace {
    /// a⁽¹⁾ … a⁽ᴸ⁾ concatenated.
    activations: Vec<f64>,
    /// Start of layer l in `activations`; one entry per layer plus the end.
    starts: Vec<usize>,
}

impl MlpWorkspace {
    /// Buffers sized for `arch`.
    pub fn new(arch: &Architecture) -> Self {
        let n = arch.n_neurons();
        let mut starts = Vec::with_capacity(arch.layers.len() + 1);
        let mut acc = 0;
        starts.push(0);
        for l in &arch.layers {
            acc += l.neurons;
            starts.push(acc);
        }
        Self {
            activations: vec![0.0; n],
            starts,
        }
    }

    fn fits(&self, arch: &Architecture) -> bool {
        self.starts.len() == arch.layers.len() + 1
            && arch
                .layers
                .iter()
                .enumerate()
                .all(|(l, s)| self.starts[l + 1] - self.starts[l] == s.neurons)
    }

    fn check(&self, arch: &Architecture) -> Result<()> {
        if self.fits(arch) {
            Ok(())
        } else {
            Err(NnError::InvalidParameter {
                what: "MLP workspace".into(),
                reason: "was sized for a different architecture".into(),
            })
        }
    }
}

/// Forward pass without checks: fills the activations of `ws` and returns
/// the range of the output layer in `ws.activations`.
fn forward_unchecked(
    arch: &Architecture,
    params: &[f64],
    x: &[f64],
    ws: &mut MlpWorkspace,
) -> std::ops::Range<usize> {
    let mut offset = 0;
    for (l, spec) in arch.layers.iter().enumerate() {
        let n_in = arch.layer_inputs(l);
        let n_out = spec.neurons;
        let (prev, rest) = ws.activations.split_at_mut(ws.starts[l]);
        let input: &[f64] = if l == 0 { x } else { &prev[ws.starts[l - 1]..] };
        let out = &mut rest[..n_out];
        let weights = &params[offset..offset + n_out * n_in];
        let biases = &params[offset + n_out * n_in..offset + n_out * (n_in + 1)];
        for (j, o) in out.iter_mut().enumerate() {
            let row = &weights[j * n_in..(j + 1) * n_in];
            let net = row
                .iter()
                .zip(input)
                .fold(biases[j], |acc, (w, a)| acc + w * a);
            *o = spec.activation.apply(net);
        }
        offset += n_out * (n_in + 1);
    }
    let last = arch.layers.len();
    ws.starts[last - 1]..ws.starts[last]
}

/// A multilayer perceptron: an [`Architecture`] and its flat parameter vector
/// (layout in the [module docs](self)). It works in whatever units its inputs
/// and targets have; [`crate::TrainedMlp`] wraps it with the min–max scalers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mlp {
    architecture: Architecture,
    params: DVector<f64>,
}

impl Mlp {
    /// A network with the given parameters; `params` must have
    /// [`Architecture::n_params`] finite entries.
    pub fn new(architecture: Architecture, params: DVector<f64>) -> Result<Self> {
        architecture.validate()?;
        check_len(
            "MLP parameter vector",
            "entries",
            architecture.n_params(),
            params.len(),
        )?;
        check_finite("MLP parameter vector", params.as_slice())?;
        Ok(Self {
            architecture,
            params,
        })
    }

    /// The architecture.
    pub fn architecture(&self) -> &Architecture {
        &self.architecture
    }

    /// The flat parameter vector w.
    pub fn params(&self) -> &DVector<f64> {
        &self.params
    }

    /// Replaces the parameters (same length, finite).
    pub fn set_params(&mut self, params: &DVector<f64>) -> Result<()> {
        check_len(
            "MLP parameter vector",
            "entries",
            self.params.len(),
            params.len(),
        )?;
        check_finite("MLP parameter vector", params.as_slice())?;
        self.params.copy_from(params);
        Ok(())
    }

    /// A workspace sized for this network.
    pub fn workspace(&self) -> MlpWorkspace {
        MlpWorkspace::new(&self.architecture)
    }

    /// Forward pass y = f_L(W⁽ᴸ⁾ … f_1(W⁽¹⁾ x + b⁽¹⁾) … + b⁽ᴸ⁾) for one
    /// sample; the returned slice (the m outputs) lives in `ws`. Allocates
    /// nothing.
    pub fn forward<'w>(&self, x: &[f64], ws: &'w mut MlpWorkspace) -> Result<&'w [f64]> {
        check_len("MLP input", "entries", self.architecture.inputs, x.len())?;
        check_finite("MLP input", x)?;
        ws.check(&self.architecture)?;
        let range = forward_unchecked(&self.architecture, self.params.as_slice(), x, ws);
        Ok(&ws.activations[range])
    }

    /// Outputs for every row of `inputs` (samples × n_0), as samples × m.
    pub fn forward_batch(&self, inputs: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        check_len(
            "MLP input matrix",
            "columns",
            self.architecture.inputs,
            inputs.ncols(),
        )?;
        check_finite("MLP input matrix", inputs.as_slice())?;
        let mut ws = self.workspace();
        let mut x = vec![0.0; inputs.ncols()];
        let mut out = DMatrix::zeros(inputs.nrows(), self.architecture.outputs());
        for s in 0..inputs.nrows() {
            for (k, v) in x.iter_mut().enumerate() {
                *v = inputs[(s, k)];
            }
            let range = forward_unchecked(&self.architecture, self.params.as_slice(), &x, &mut ws);
            for (k, y) in ws.activations[range].iter().enumerate() {
                out[(s, k)] = *y;
            }
        }
        Ok(out)
    }
}

/// The mean-squared-error objective of an MLP on a fixed data set, as a
/// function of the flat parameter vector: C(w) and ∇C(w) as defined in the
/// [module docs](self) (mean over samples and outputs, no ½).
///
/// Evaluates all N samples at once with matrix products: the layer outputs
/// are kept as N × n_l matrices A⁽ˡ⁾ = f_l(A⁽ˡ⁻¹⁾ W⁽ˡ⁾ᵀ + 1 b⁽ˡ⁾ᵀ), and
/// back-propagation computes Δ⁽ᴸ⁾ = 2/(N·m) (A⁽ᴸ⁾ − T) ⊙ f_L′,
/// ∂C/∂W⁽ˡ⁾ = Δ⁽ˡ⁾ᵀ A⁽ˡ⁻¹⁾, ∂C/∂b⁽ˡ⁾ = Δ⁽ˡ⁾ᵀ 1,
/// Δ⁽ˡ⁻¹⁾ = (Δ⁽ˡ⁾ W⁽ˡ⁾) ⊙ f_{l−1}′. All buffers are allocated by
/// [`MseObjective::new`]; evaluations allocate nothing. Cost of one
/// evaluation O(N·P) time, O(N·Σ n_l) memory.
#[derive(Debug, Clone)]
pub struct MseObjective {
    architecture: Architecture,
    /// N × n_0.
    inputs: DMatrix<f64>,
    /// N × m.
    targets: DMatrix<f64>,
    /// A⁽ˡ⁾, N × n_l, per layer.
    activations: Vec<DMatrix<f64>>,
    /// Δ⁽ˡ⁾, N × n_l, per layer.
    deltas: Vec<DMatrix<f64>>,
    /// W⁽ˡ⁾ (n_l × n_{l−1}, column-major copy of the row-major block), per layer.
    weights: Vec<DMatrix<f64>>,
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
        check_len(
            "input matrix",
            "columns",
            architecture.inputs(),
            inputs.ncols(),
        )?;
        check_len(
            "target matrix",
            "columns",
            architecture.outputs(),
            targets.ncols(),
        )?;
        check_len("target matrix", "rows", inputs.nrows(), targets.nrows())?;
        check_finite("input matrix", inputs.as_slice())?;
        check_finite("target matrix", targets.as_slice())?;
        let n = inputs.nrows();
        let layers = architecture.layers();
        let activations = layers
            .iter()
            .map(|l| DMatrix::zeros(n, l.neurons))
            .collect();
        let deltas = layers
            .iter()
            .map(|l| DMatrix::zeros(n, l.neurons))
            .collect();
        let weights = (0..layers.len())
            .map(|l| DMatrix::zeros(layers[l].neurons, architecture.layer_inputs(l)))
            .collect();
        Ok(Self {
            architecture,
            inputs: inputs.clone(),
            targets: targets.clone(),
            activations,
            deltas,
            weights,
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

    /// Forward pass of all samples: fills `activations` and `weights`.
    fn forward_all(&mut self, params: &[f64]) {
        for l in 0..self.architecture.layers.len() {
            let spec = self.architecture.layers[l];
            let (n_in, n_out) = (self.architecture.layer_inputs(l), spec.neurons);
            let offset = self.architecture.layer_offset(l);
            // The row-major block of W⁽ˡ⁾ is the column-major W⁽ˡ⁾ᵀ (n_in × n_out).
            let wt = DMatrixView::from_slice(&params[offset..offset + n_in * n_out], n_in, n_out);
            let biases = &params[offset + n_in * n_out..offset + n_out * (n_in + 1)];
            self.weights[l].tr_copy_from(&wt);
            let (before, rest) = self.activations.split_at_mut(l);
            let a = &mut rest[0];
            let input = if l == 0 { &self.inputs } else { &before[l - 1] };
            // Column j of A⁽ˡ⁾ is f(A⁽ˡ⁻¹⁾ w_j + b_j) (gemv: no packing buffers).
            for (j, mut col) in a.column_iter_mut().enumerate() {
                let b = biases[j];
                col.fill(b);
                col.gemv(1.0, input, &wt.column(j), 1.0);
                col.apply(|z| *z = spec.activation.apply(*z));
            }
        }
    }

    /// C(w) only (forward pass, no back-propagation).
    pub fn cost(&mut self, params: &DVector<f64>) -> f64 {
        debug_assert_eq!(params.len(), self.architecture.n_params());
        self.forward_all(params.as_slice());
        let out = &self.activations[self.activations.len() - 1];
        let sum: f64 = out
            .iter()
            .zip(self.targets.iter())
            .map(|(y, t)| (y - t) * (y - t))
            .sum();
        sum / out.len() as f64
    }

    /// C(w), writing ∇C(w) into `grad` (length P).
    pub fn cost_gradient(&mut self, params: &DVector<f64>, grad: &mut DVector<f64>) -> f64 {
        debug_assert_eq!(params.len(), self.architecture.n_params());
        debug_assert_eq!(grad.len(), self.architecture.n_params());
        self.forward_all(params.as_slice());
        let last = self.architecture.layers.len() - 1;
        let scale = 2.0 / self.activations[last].len() as f64;
        let mut sum = 0.0;
        for ((d, y), t) in self.deltas[last]
            .iter_mut()
            .zip(self.activations[last].iter())
            .zip(self.targets.iter())
        {
            let e = y - t;
            sum += e * e;
            *d = scale * e;
        }
        let g = grad.as_mut_slice();
        for l in (0..=last).rev() {
            let spec = self.architecture.layers[l];
            let (n_in, n_out) = (self.architecture.layer_inputs(l), spec.neurons);
            let offset = self.architecture.layer_offset(l);
            // Δ⁽ˡ⁾ ← Δ⁽ˡ⁾ ⊙ f_l′(A⁽ˡ⁾)
            let delta = &mut self.deltas[l];
            for (d, a) in delta.iter_mut().zip(self.activations[l].iter()) {
                *d *= spec.activation.derivative_from_output(*a);
            }
            let delta = &self.deltas[l];
            let input = if l == 0 {
                &self.inputs
            } else {
                &self.activations[l - 1]
            };
            let (gw, gb) = g[offset..offset + n_out * (n_in + 1)].split_at_mut(n_out * n_in);
            // (∂C/∂W⁽ˡ⁾)ᵀ = A⁽ˡ⁻¹⁾ᵀ Δ⁽ˡ⁾, stored row-major = column-major transpose.
            let mut gwt = DMatrixViewMut::from_slice(gw, n_in, n_out);
            gwt.gemm_tr(1.0, input, delta, 0.0);
            for (b, col) in gb.iter_mut().zip(delta.column_iter()) {
                *b = col.sum();
            }
            if l > 0 {
                // Column i of Δ⁽ˡ⁻¹⁾ (before f′) is Δ⁽ˡ⁾ W⁽ˡ⁾[:, i].
                let (lower, upper) = self.deltas.split_at_mut(l);
                for (i, mut col) in lower[l - 1].column_iter_mut().enumerate() {
                    col.gemv(1.0, &upper[0], &self.weights[l].column(i), 0.0);
                }
            }
        }
        sum / self.activations[last].len() as f64
    }
}

impl Objective for MseObjective {
    fn evaluate(&mut self, x: &DVector<f64>, grad: &mut DVector<f64>) -> f64 {
        self.cost_gradient(x, grad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny() -> Mlp {
        let arch = Architecture::new(
            2,
            &[LayerSpec::new(2, Activation::Sigmoid)],
            LayerSpec::new(1, Activation::Linear),
        )
        .unwrap();
        // W1 = [[1, -1], [0.5, 2]], b1 = [0, -1], W2 = [[2, -3]], b2 = [0.5]
        let p = DVector::from_vec(vec![1.0, -1.0, 0.5, 2.0, 0.0, -1.0, 2.0, -3.0, 0.5]);
        Mlp::new(arch, p).unwrap()
    }

    #[test]
    fn forward_matches_hand_computation() {
        let net = tiny();
        let mut ws = net.workspace();
        let x = [0.3, -0.7];
        let s = |v: f64| 1.0 / (1.0 + (-v).exp());
        let h1 = s(0.3 + 0.7);
        let h2 = s(0.15 - 1.4 - 1.0);
        let expected = 2.0 * h1 - 3.0 * h2 + 0.5;
        let y = net.forward(&x, &mut ws).unwrap();
        assert!((y[0] - expected).abs() < 1e-15);
        assert_eq!(net.architecture().n_params(), 9);
    }

    #[test]
    fn cost_is_plain_mean_of_squared_errors() {
        let net = tiny();
        let inputs = DMatrix::from_row_slice(2, 2, &[0.3, -0.7, 1.0, 0.2]);
        let outs = net.forward_batch(&inputs).unwrap();
        let targets = DMatrix::from_row_slice(2, 1, &[0.1, -0.4]);
        let mut obj = MseObjective::new(net.architecture().clone(), &inputs, &targets).unwrap();
        let expected = ((outs[0] - 0.1).powi(2) + (outs[1] + 0.4).powi(2)) / 2.0;
        assert!((obj.cost(net.params()) - expected).abs() < 1e-15);
        let mut g = DVector::zeros(9);
        assert!((obj.cost_gradient(net.params(), &mut g) - expected).abs() < 1e-15);
    }

    #[test]
    fn bad_shapes_are_named() {
        let e = Architecture::new(
            3,
            &[LayerSpec::new(0, Activation::Sigmoid)],
            LayerSpec::new(1, Activation::Linear),
        )
        .unwrap_err();
        assert!(e.to_string().contains("hidden layer 1"), "{e}");
        let e = Architecture::paper_default(0, 1).unwrap_err();
        assert!(e.to_string().contains("inputs"), "{e}");
        let net = tiny();
        let mut ws = net.workspace();
        let e = net.forward(&[1.0], &mut ws).unwrap_err();
        assert!(e.to_string().contains("MLP input"), "{e}");
        let e = net.forward(&[1.0, f64::NAN], &mut ws).unwrap_err();
        assert!(e.to_string().contains("not finite"), "{e}");
        let other = Mlp::new(
            Architecture::paper_default(2, 1).unwrap(),
            DVector::zeros(41),
        )
        .unwrap();
        let e = net
            .forward(&[1.0, 2.0], &mut other.workspace())
            .unwrap_err();
        assert!(e.to_string().contains("workspace"), "{e}");
    }
}
