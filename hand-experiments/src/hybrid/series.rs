//! [`HybridSeries`]: the time series of the hybrid experiment's closed loop.

use hand_control::Reference;

/// Per control step: time, q, q_d, |F_d,f| and the contact force F_c,f.
#[derive(Debug, Clone, Default)]
pub struct HybridSeries {
    /// t (s).
    pub time: Vec<f64>,
    /// q (rad).
    pub q: Vec<Vec<f64>>,
    /// q_d (rad).
    pub q_desired: Vec<Vec<f64>>,
    /// |F_d,f| (N).
    pub desired: Vec<Vec<f64>>,
    /// F_c,f (N).
    pub contact: Vec<Vec<f64>>,
}

impl HybridSeries {
    /// Room for `samples` steps.
    pub fn with_capacity(samples: usize) -> Self {
        Self {
            time: Vec::with_capacity(samples),
            q: Vec::with_capacity(samples),
            q_desired: Vec::with_capacity(samples),
            desired: Vec::with_capacity(samples),
            contact: Vec::with_capacity(samples),
        }
    }

    /// Appends one step.
    pub fn push(&mut self, t: f64, q: &[f64], reference: &Reference, contact: &[f64]) {
        self.time.push(t);
        self.q.push(q.to_vec());
        self.q_desired.push(reference.q.clone());
        self.desired
            .push(reference.tips.iter().map(|tip| tip.force.norm()).collect());
        self.contact.push(contact.to_vec());
    }

    /// Number of steps.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether no step was recorded.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
}
