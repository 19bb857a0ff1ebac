//! Transfer (activation) functions of MLP neurons.

use serde::{Deserialize, Serialize};

/// Transfer function f applied element-wise to a layer's net input
/// n = W a + b.
///
/// | variant | f(n) | f′ written with y = f(n) | MATLAB name |
/// | --- | --- | --- | --- |
/// | `Sigmoid` | 1 / (1 + e^(−n)) | y (1 − y) | `logsig` |
/// | `Tanh` | tanh n | 1 − y² | `tansig` |
/// | `Linear` | n | 1 | `purelin` |
///
/// The source study uses `Sigmoid` in its hidden layer and a linear output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Activation {
    /// Logistic sigmoid f(n) = 1 / (1 + e^(−n)), range (0, 1).
    Sigmoid,
    /// Hyperbolic tangent f(n) = tanh n, range (−1, 1).
    Tanh,
    /// Identity f(n) = n.
    Linear,
}

impl Activation {
    /// f(n). Finite for every finite n: the sigmoid saturates to exactly 0 or
    /// 1 when e^(−n) over- or underflows.
    #[inline]
    pub fn apply(self, n: f64) -> f64 {
        match self {
            Activation::Sigmoid => 1.0 / (1.0 + (-n).exp()),
            Activation::Tanh => n.tanh(),
            Activation::Linear => n,
        }
    }

    /// f′(n) expressed through the output y = f(n) (see the table on
    /// [`Activation`]); this is what back-propagation needs, since y is
    /// already stored from the forward pass.
    #[inline]
    pub fn derivative_from_output(self, y: f64) -> f64 {
        match self {
            Activation::Sigmoid => y * (1.0 - y),
            Activation::Tanh => 1.0 - y * y,
            Activation::Linear => 1.0,
        }
    }

    /// The range of net inputs over which f is "active" (far from
    /// saturation), used by the Nguyen–Widrow initialisation: [−4, 4] for the
    /// sigmoid and [−2, 2] for tanh, as in MATLAB's `logsig`/`tansig`;
    /// `None` for the unbounded linear function.
    pub fn active_input_range(self) -> Option<(f64, f64)> {
        match self {
            Activation::Sigmoid => Some((-4.0, 4.0)),
            Activation::Tanh => Some((-2.0, 2.0)),
            Activation::Linear => None,
        }
    }

    /// The range of outputs f can produce, used as the input range of the
    /// next layer during initialisation: [0, 1] for the sigmoid, [−1, 1] for
    /// tanh, `None` for the linear function.
    pub fn output_range(self) -> Option<(f64, f64)> {
        match self {
            Activation::Sigmoid => Some((0.0, 1.0)),
            Activation::Tanh => Some((-1.0, 1.0)),
            Activation::Linear => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivative_from_output_matches_central_difference() {
        for act in [Activation::Sigmoid, Activation::Tanh, Activation::Linear] {
            for &n in &[-3.0, -0.5, 0.0, 0.7, 2.5] {
                let h = 1e-6;
                let fd = (act.apply(n + h) - act.apply(n - h)) / (2.0 * h);
                let an = act.derivative_from_output(act.apply(n));
                assert!((fd - an).abs() < 1e-9, "{act:?} at {n}: {fd} vs {an}");
            }
        }
    }

    #[test]
    fn sigmoid_values_and_saturation_are_finite() {
        assert_eq!(Activation::Sigmoid.apply(0.0), 0.5);
        assert_eq!(Activation::Sigmoid.apply(-1e6), 0.0);
        assert_eq!(Activation::Sigmoid.apply(1e6), 1.0);
        assert!((Activation::Sigmoid.apply(1.0) - 1.0 / (1.0 + (-1.0f64).exp())).abs() < 1e-16);
    }
}
