//! Gaussian radial-basis-function network f̂(y) = Wᵀ H(y).

use hand_check::InputError;
use nalgebra::{DMatrix, DVector};

use crate::error::{check_count, check_finite, NnError, Result};
use crate::least_squares::least_squares;
use crate::rls::Rls;

/// A radial-basis-function network with Gaussian hidden units
///
/// h_i(y) = exp(−‖y − c_i‖² / (2 b_i²)),  i = 1…k,
///
/// and a linear output layer f̂(y) = Wᵀ H(y) with W ∈ ℝ^{k×m}
/// (k hidden units, m outputs, n inputs).
///
/// Centres are stored as the columns of an n×k matrix, so each centre is
/// contiguous in memory. [`RbfNetwork::forward`] writes into buffers owned by
/// the network and allocates nothing; it costs O(k·(n + m)).
///
/// ```
/// use hand_nn::RbfNetwork;
/// use nalgebra::{DMatrix, DVector};
/// let centres = DMatrix::from_column_slice(1, 2, &[0.0, 1.0]);
/// let mut net = RbfNetwork::new(centres, DVector::from_element(2, 0.5), 1).unwrap();
/// net.set_weights(&DMatrix::from_column_slice(2, 1, &[1.0, 0.0])).unwrap();
/// // at the first centre h_1 = 1 and h_2 = exp(−1/(2·0.25)) = e⁻²
/// assert!((net.forward(&[0.0]).unwrap()[0] - 1.0).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RbfNetwork {
    centres: DMatrix<f64>,
    widths: DVector<f64>,
    weights: DMatrix<f64>,
    hidden: DVector<f64>,
    output: DVector<f64>,
}

impl RbfNetwork {
    /// Builds a network from `centres` (n×k, one centre per column), positive
    /// `widths` b_i (length k) and the number of outputs m; weights start at 0.
    pub fn new(centres: DMatrix<f64>, widths: DVector<f64>, n_outputs: usize) -> Result<Self> {
        let (n, k) = centres.shape();
        if n == 0 || k == 0 {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "RBF centres".into(),
                reason: format!("need at least one input and one unit, got {n}×{k}"),
            }));
        }
        if n_outputs == 0 {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "RBF number of outputs".into(),
                reason: "must be at least 1".into(),
            }));
        }
        check_finite("RBF centres", centres.as_slice())?;
        check_count("RBF widths", "entries", k, widths.len())?;
        check_finite("RBF widths", widths.as_slice())?;
        if let Some(i) = widths.iter().position(|&b| b <= 0.0) {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: format!("RBF width b_{i}"),
                reason: format!("must be > 0, got {}", widths[i]),
            }));
        }
        Ok(Self {
            centres,
            widths,
            weights: DMatrix::zeros(k, n_outputs),
            hidden: DVector::zeros(k),
            output: DVector::zeros(n_outputs),
        })
    }

    /// Number of inputs n.
    pub fn n_inputs(&self) -> usize {
        self.centres.nrows()
    }

    /// Number of hidden units k.
    pub fn n_hidden(&self) -> usize {
        self.centres.ncols()
    }

    /// Number of outputs m.
    pub fn n_outputs(&self) -> usize {
        self.weights.ncols()
    }

    /// Centres c_i as the columns of an n×k matrix.
    pub fn centres(&self) -> &DMatrix<f64> {
        &self.centres
    }

    /// Widths b_i.
    pub fn widths(&self) -> &DVector<f64> {
        &self.widths
    }

    /// Output weights W (k×m).
    pub fn weights(&self) -> &DMatrix<f64> {
        &self.weights
    }

    /// Replaces the output weights W (k×m).
    pub fn set_weights(&mut self, weights: &DMatrix<f64>) -> Result<()> {
        check_count("RBF weights", "rows", self.n_hidden(), weights.nrows())?;
        check_count("RBF weights", "columns", self.n_outputs(), weights.ncols())?;
        check_finite("RBF weights", weights.as_slice())?;
        self.weights.copy_from(weights);
        Ok(())
    }

    /// Writes H(y) = [h_1(y) … h_k(y)] into `hidden` (length k) without
    /// allocating; h_i(y) = exp(−‖y − c_i‖² / (2 b_i²)).
    pub fn hidden_into(&self, y: &[f64], hidden: &mut [f64]) -> Result<()> {
        check_count("RBF input", "entries", self.n_inputs(), y.len())?;
        check_finite("RBF input", y)?;
        check_count(
            "RBF hidden buffer",
            "entries",
            self.n_hidden(),
            hidden.len(),
        )?;
        self.hidden_unchecked(y, hidden);
        Ok(())
    }

    fn hidden_unchecked(&self, y: &[f64], hidden: &mut [f64]) {
        for (i, h) in hidden.iter_mut().enumerate() {
            let c = self.centres.column(i);
            let d2: f64 = c.iter().zip(y).map(|(ci, yi)| (yi - ci) * (yi - ci)).sum();
            let b = self.widths[i];
            *h = (-d2 / (2.0 * b * b)).exp();
        }
    }

    /// Evaluates f̂(y) = Wᵀ H(y) into the network's own buffer and returns it
    /// (length m). Allocation-free.
    pub fn forward(&mut self, y: &[f64]) -> Result<&[f64]> {
        check_count("RBF input", "entries", self.n_inputs(), y.len())?;
        check_finite("RBF input", y)?;
        let mut hidden = std::mem::take(&mut self.hidden);
        self.hidden_unchecked(y, hidden.as_mut_slice());
        self.weights.tr_mul_to(&hidden, &mut self.output);
        self.hidden = hidden;
        Ok(self.output.as_slice())
    }

    /// The hidden-unit values H(y) of the last [`RbfNetwork::forward`] call.
    pub fn last_hidden(&self) -> &[f64] {
        self.hidden.as_slice()
    }

    /// Design matrix Φ (N×k) with Φ_{ti} = h_i(y_t) for the rows y_t of
    /// `inputs` (N×n).
    pub fn design_matrix(&self, inputs: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        check_count("RBF inputs", "columns", self.n_inputs(), inputs.ncols())?;
        check_finite("RBF inputs", inputs.as_slice())?;
        let (n_samples, n) = inputs.shape();
        let mut phi = DMatrix::zeros(n_samples, self.n_hidden());
        let mut y = vec![0.0; n];
        let mut h = vec![0.0; self.n_hidden()];
        for t in 0..n_samples {
            for (j, v) in y.iter_mut().enumerate() {
                *v = inputs[(t, j)];
            }
            self.hidden_unchecked(&y, &mut h);
            for (i, v) in h.iter().enumerate() {
                phi[(t, i)] = *v;
            }
        }
        Ok(phi)
    }

    /// Outputs Φ W (N×m) for the rows of `inputs` (N×n).
    pub fn predict(&self, inputs: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        Ok(self.design_matrix(inputs)? * &self.weights)
    }

    /// Fits W by batch least squares, W = argmin ‖Y − Φ W‖_F, for the rows of
    /// `inputs` (N×n) and `targets` (N×m); see [`least_squares`].
    pub fn fit_weights(&mut self, inputs: &DMatrix<f64>, targets: &DMatrix<f64>) -> Result<()> {
        check_count("RBF targets", "rows", inputs.nrows(), targets.nrows())?;
        check_count("RBF targets", "columns", self.n_outputs(), targets.ncols())?;
        let phi = self.design_matrix(inputs)?;
        let w = least_squares(&phi, targets)?;
        self.weights.copy_from(&w);
        Ok(())
    }

    /// One online step: φ = H(y), then the RLS update of `rls` with (φ, target)
    /// and W ← W_rls. Allocation-free; `rls` must have k regressors and m
    /// outputs.
    pub fn update_rls(&mut self, rls: &mut Rls, input: &[f64], target: &[f64]) -> Result<()> {
        check_count(
            "RLS regressors",
            "entries",
            self.n_hidden(),
            rls.n_regressors(),
        )?;
        check_count("RLS outputs", "entries", self.n_outputs(), rls.n_outputs())?;
        check_count("RBF input", "entries", self.n_inputs(), input.len())?;
        check_finite("RBF input", input)?;
        let mut hidden = std::mem::take(&mut self.hidden);
        self.hidden_unchecked(input, hidden.as_mut_slice());
        let step = rls.update(hidden.as_slice(), target);
        self.hidden = hidden;
        step?;
        self.weights.copy_from(rls.weights());
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_unit_matches_closed_form() {
        let centres = DMatrix::from_column_slice(2, 2, &[0.0, 0.0, 1.0, 2.0]);
        let widths = DVector::from_column_slice(&[0.5, 2.0]);
        let mut net = RbfNetwork::new(centres, widths, 2).unwrap();
        net.set_weights(&DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, -1.0]))
            .unwrap();
        let y = [0.3, -0.4];
        let h1 = (-(0.09f64 + 0.16) / (2.0 * 0.25)).exp();
        let h2 = (-(0.49f64 + 5.76) / (2.0 * 4.0)).exp();
        let out = net.forward(&y).unwrap().to_vec();
        assert!((out[0] - (h1 + 3.0 * h2)).abs() < 1e-15);
        assert!((out[1] - (2.0 * h1 - h2)).abs() < 1e-15);
        let pred = net.predict(&DMatrix::from_row_slice(1, 2, &y)).unwrap();
        assert!((pred[(0, 0)] - out[0]).abs() < 1e-15);
    }

    #[test]
    fn bad_input_is_named() {
        let centres = DMatrix::from_column_slice(1, 2, &[0.0, 1.0]);
        let err = RbfNetwork::new(centres.clone(), DVector::from_column_slice(&[1.0, 0.0]), 1)
            .unwrap_err();
        assert!(err.to_string().contains("b_1"), "{err}");
        let mut net = RbfNetwork::new(centres, DVector::from_element(2, 1.0), 1).unwrap();
        let err = net.forward(&[f64::NAN]).unwrap_err();
        assert!(err.to_string().contains("RBF input"), "{err}");
        let err = net.forward(&[1.0, 2.0]).unwrap_err();
        assert!(err.to_string().contains("RBF input has 2 entries"), "{err}");
    }
}
