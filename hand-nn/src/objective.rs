//! The interface of the functions the optimisers minimise.

use nalgebra::DVector;

use crate::error::Result;

/// A differentiable objective C: ℝⁿ → ℝ. `evaluate(x, grad)` returns C(x)
/// and writes ∇C(x) into `grad` (length n), i.e. the map
/// `x ↦ (cost, gradient)` with the gradient returned through a preallocated
/// buffer; an `Err` (a point of the wrong length, say) stops the optimiser
/// with that error. Implemented for every closure
/// `FnMut(&DVector<f64>, &mut DVector<f64>) -> f64` (which cannot fail) and
/// for [`crate::MseObjective`].
pub trait Objective {
    /// C(x), with ∇C(x) written into `grad`.
    fn evaluate(&mut self, x: &DVector<f64>, grad: &mut DVector<f64>) -> Result<f64>;
}

impl<F> Objective for F
where
    F: FnMut(&DVector<f64>, &mut DVector<f64>) -> f64,
{
    fn evaluate(&mut self, x: &DVector<f64>, grad: &mut DVector<f64>) -> Result<f64> {
        Ok(self(x, grad))
    }
}
