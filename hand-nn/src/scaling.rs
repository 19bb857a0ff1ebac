//! Min–max scaling x* = (x − min)/(max − min), fitted on training data only.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::error::{check_count, check_finite, NnError, Result};

/// Per-column min–max scaler: x* = (x − min)/(max − min) maps the training
/// range of each column onto [0, 1]. A constant column (max = min) maps to 0.
/// Values outside the training range extrapolate linearly (they are finite,
/// never NaN) unless [`MinMaxScaler::clamped`] is asked for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MinMaxScaler {
    /// Column minima of the training data.
    pub min: DVector<f64>,
    /// Column maxima of the training data.
    pub max: DVector<f64>,
    /// Clamp scaled values into [0, 1].
    pub clamp: bool,
}

impl MinMaxScaler {
    /// Fits the scaler to the rows of `data` (samples × features).
    pub fn fit(data: &DMatrix<f64>) -> Result<Self> {
        if data.nrows() == 0 || data.ncols() == 0 {
            return Err(NnError::InsufficientData {
                what: "min-max scaler".into(),
                reason: format!("{} × {} data", data.nrows(), data.ncols()),
            });
        }
        check_finite("scaler training data", data.as_slice())?;
        let min = DVector::from_iterator(data.ncols(), data.column_iter().map(|c| c.min()));
        let max = DVector::from_iterator(data.ncols(), data.column_iter().map(|c| c.max()));
        Ok(Self {
            min,
            max,
            clamp: false,
        })
    }

    /// The same scaler, clamping scaled values into [0, 1].
    pub fn clamped(mut self) -> Self {
        self.clamp = true;
        self
    }

    /// Number of features.
    pub fn dim(&self) -> usize {
        self.min.len()
    }

    #[inline]
    fn span(&self, k: usize) -> f64 {
        let span = self.max[k] - self.min[k];
        if span > 0.0 {
            span
        } else {
            1.0
        }
    }

    /// Scales one sample in place: x*_k = (x_k − min_k)/(max_k − min_k).
    pub fn transform_in_place(&self, x: &mut [f64]) -> Result<()> {
        check_count("sample", "features", self.dim(), x.len())?;
        check_finite("sample", x)?;
        for (k, v) in x.iter_mut().enumerate() {
            let s = (*v - self.min[k]) / self.span(k);
            *v = if self.clamp { s.clamp(0.0, 1.0) } else { s };
        }
        Ok(())
    }

    /// Undoes the scaling of one sample in place: x_k = min_k + x*_k (max_k − min_k).
    pub fn inverse_in_place(&self, x: &mut [f64]) -> Result<()> {
        check_count("scaled sample", "features", self.dim(), x.len())?;
        for (k, v) in x.iter_mut().enumerate() {
            *v = self.min[k] + *v * self.span(k);
        }
        Ok(())
    }

    /// Scales every row of `data` (samples × features).
    pub fn transform(&self, data: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        check_count("data", "columns", self.dim(), data.ncols())?;
        check_finite("data", data.as_slice())?;
        let mut out = data.clone();
        for (k, mut col) in out.column_iter_mut().enumerate() {
            let (lo, span) = (self.min[k], self.span(k));
            col.apply(|v| {
                let s = (*v - lo) / span;
                *v = if self.clamp { s.clamp(0.0, 1.0) } else { s };
            });
        }
        Ok(out)
    }

    /// Undoes [`MinMaxScaler::transform`].
    pub fn inverse_transform(&self, data: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        check_count("scaled data", "columns", self.dim(), data.ncols())?;
        let mut out = data.clone();
        for (k, mut col) in out.column_iter_mut().enumerate() {
            let (lo, span) = (self.min[k], self.span(k));
            col.apply(|v| *v = lo + *v * span);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_training_range_onto_unit_interval_and_back() {
        let data = DMatrix::from_row_slice(3, 2, &[1.0, -2.0, 3.0, 0.0, 2.0, 2.0]);
        let scaler = MinMaxScaler::fit(&data).unwrap();
        let scaled = scaler.transform(&data).unwrap();
        assert_eq!(
            scaled,
            DMatrix::from_row_slice(3, 2, &[0.0, 0.0, 1.0, 0.5, 0.5, 1.0])
        );
        let back = scaler.inverse_transform(&scaled).unwrap();
        assert!((back - data).abs().max() < 1e-15);
    }

    #[test]
    fn out_of_range_and_constant_columns_stay_finite() {
        let data = DMatrix::from_row_slice(2, 2, &[1.0, 5.0, 3.0, 5.0]);
        let scaler = MinMaxScaler::fit(&data).unwrap();
        let mut x = [7.0, 9.0];
        scaler.transform_in_place(&mut x).unwrap();
        assert_eq!(x, [3.0, 4.0]);
        let mut y = [7.0, 9.0];
        scaler.clone().clamped().transform_in_place(&mut y).unwrap();
        assert_eq!(y, [1.0, 1.0]);
        assert!(scaler.transform_in_place(&mut [f64::NAN, 1.0]).is_err());
        assert!(scaler.transform_in_place(&mut [1.0]).is_err());
    }
}
