//! Feed-forward multilayer perceptron: architecture, forward pass and the
//! analytic (back-propagation) gradient of the mean squared error.

use hand_check::InputError;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::activation::Activation;
use crate::error::{check_count, check_finite, NnError, Result};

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
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "number of network inputs".into(),
                reason: "must be at least 1".into(),
            }));
        }
        let Some((output, hidden)) = self.layers.split_last() else {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "network layers".into(),
                reason: "an output layer is required".into(),
            }));
        };
        if let Some(i) = hidden.iter().position(|l| l.neurons == 0) {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: format!("hidden layer {}", i + 1),
                reason: "has zero neurons".into(),
            }));
        }
        if output.neurons == 0 {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "number of network outputs".into(),
                reason: "must be at least 1".into(),
            }));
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
            Err(NnError::Input(InputError::InvalidParameter {
                what: "MLP workspace".into(),
                reason: "was sized for a different architecture".into(),
            }))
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
/// (layout below). It works in whatever units its inputs
/// and targets have; [`crate::TrainedMlp`] wraps it with the min–max scalers.
///
/// # Parameter layout
///
/// All weights and biases live in one flat vector w ∈ ℝᴾ so that the
/// optimisers only see a function `w ↦ (C(w), ∇C(w))`. Layer l (l = 1 … L,
/// the last one being the output layer) maps a⁽ˡ⁻¹⁾ ∈ ℝ^{n_{l−1}} to
/// a⁽ˡ⁾ = f_l(W⁽ˡ⁾ a⁽ˡ⁻¹⁾ + b⁽ˡ⁾) ∈ ℝ^{n_l}, with a⁽⁰⁾ = x. Its block in w is
/// `W⁽ˡ⁾` row by row (the n_{l−1} incoming weights of neuron 1, then of
/// neuron 2, …) followed by `b⁽ˡ⁾`, so P = Σ_l n_l (n_{l−1} + 1).
///
/// # Cost
///
/// C(w) = 1/(N·m) · Σ_{s=1}^{N} Σ_{k=1}^{m} (y_k(x_s; w) − t_{sk})², the plain
/// mean of the squared errors over all N samples and m outputs, **without**
/// a factor ½ (MATLAB's `mse` performance). Its gradient is
/// ∇C = 2/(N·m) · Σ_s Σ_k (y_k − t_{sk}) ∂y_k/∂w, computed by
/// back-propagation: δ⁽ᴸ⁾ = 2/(N·m) (y − t) ⊙ f_L′, δ⁽ˡ⁻¹⁾ = (W⁽ˡ⁾ᵀ δ⁽ˡ⁾) ⊙
/// f_{l−1}′, ∂C/∂W⁽ˡ⁾ = Σ_s δ⁽ˡ⁾ a⁽ˡ⁻¹⁾ᵀ, ∂C/∂b⁽ˡ⁾ = Σ_s δ⁽ˡ⁾.
/// [`crate::MseObjective`] evaluates both over a
/// whole data set, block by block of rows.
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
        check_count(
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
        check_count(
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
        check_count("MLP input", "entries", self.architecture.inputs, x.len())?;
        check_finite("MLP input", x)?;
        ws.check(&self.architecture)?;
        let range = forward_unchecked(&self.architecture, self.params.as_slice(), x, ws);
        Ok(&ws.activations[range])
    }

    /// Outputs for every row of `inputs` (samples × n_0), as samples × m.
    pub fn forward_batch(&self, inputs: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        check_count(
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
