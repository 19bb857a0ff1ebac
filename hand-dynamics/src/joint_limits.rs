//! Joint limits as unilateral stops for the integrators.
//!
//! A coordinate i sits on a stop when qᵢ ≥ upperᵢ (side sᵢ = +1) or
//! qᵢ ≤ lowerᵢ (sᵢ = −1). During a step it is *held* (q̈ᵢ = 0) when its
//! velocity does not point back into the range (sᵢ q̇ᵢ ≥ 0) and the stop has
//! to push to hold it: the stop torque λ in M q̈ + C q̇ + G = τ + τ_p + λ
//! must point inward, sᵢ λᵢ ≤ 0. The held set is found by an active-set
//! iteration (hold every coordinate pushing outward, release the one whose
//! stop would have to pull most, hold the free one accelerating outward
//! most, repeat); the free coordinates F then move with
//! q̈_F = M_FF⁻¹ (τ + τ_p − C q̇ − G)_F. Without this, a distal joint
//! clamped on its stop would still drag its proximal joint by the reaction
//! of an acceleration that never happens.
//!
//! After every step the state is made admissible by an inelastic impact:
//! q ← clamp(q, lower, upper) and an outward velocity on a stop is zeroed
//! ([`JointLimitStop::enforce`]).

use hand_kinematics::Model;
use nalgebra::DMatrix;

use crate::crba::crba;
use crate::data::DynamicsData;
use crate::error::{DynamicsError, Result};
use crate::forward_dynamics::{add_passive_torques, forward_dynamics};
use crate::gravity::nonlinear_effects;

/// Limits of one model and the buffers of the held-set solve (no
/// allocation after [`JointLimitStop::new`]).
#[derive(Debug, Clone)]
pub struct JointLimitStop {
    lower: Vec<f64>,
    upper: Vec<f64>,
    held: Vec<bool>,
    free: Vec<usize>,
    rhs: Vec<f64>,
    solution: Vec<f64>,
    factor: DMatrix<f64>,
}

impl JointLimitStop {
    /// The stops of `model`'s coordinates (±∞ limits never engage).
    pub fn new(model: &Model) -> Self {
        let n = model.nq();
        Self {
            lower: model.lower_limits().as_slice().to_vec(),
            upper: model.upper_limits().as_slice().to_vec(),
            held: vec![false; n],
            free: Vec::with_capacity(n),
            rhs: vec![0.0; n],
            solution: vec![0.0; n],
            factor: DMatrix::zeros(n, n),
        }
    }

    /// Number of coordinates.
    pub fn len(&self) -> usize {
        self.lower.len()
    }

    /// True for a model without coordinates.
    pub fn is_empty(&self) -> bool {
        self.lower.is_empty()
    }

    /// sᵢ = +1 on the upper stop, −1 on the lower one, 0 inside the range.
    fn side(&self, i: usize, q: f64) -> f64 {
        if q >= self.upper[i] {
            1.0
        } else if q <= self.lower[i] {
            -1.0
        } else {
            0.0
        }
    }

    /// q̈ with the stops (see the module documentation) into `out`. Equal
    /// to [`forward_dynamics()`] when no coordinate is pushed against a stop.
    /// Errors name a model other than the one the stops were built for, an
    /// `out` of the wrong length, or bad q, q̇, τ.
    pub fn acceleration(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        let n = self.len();
        hand_kinematics::error::check_len("model coordinates of the joint stops", n, model.nq())?;
        hand_kinematics::error::check_len("joint-stop accelerations out", n, out.len())?;
        out.copy_from_slice(forward_dynamics(model, data, q, qd, tau)?);
        let mut any = false;
        for i in 0..n {
            let s = self.side(i, q[i]);
            self.held[i] = s != 0.0 && s * qd[i] >= 0.0 && s * out[i] > 0.0;
            any |= self.held[i];
        }
        if !any {
            return Ok(());
        }
        // rhs = τ + τ_p − C q̇ − G and M, for the held-set solves.
        self.rhs.copy_from_slice(tau);
        add_passive_torques(model, qd, &mut self.rhs);
        let bias = nonlinear_effects(model, data, q, qd)?;
        for (r, b) in self.rhs.iter_mut().zip(bias) {
            *r -= b;
        }
        crba(model, data, q)?;
        // Each pass solves for the current held set, then flips the most
        // violated coordinate; the answer is the last solve.
        for pass in 0..(2 * n + 2) {
            self.solve_free(model, data)?;
            if pass == 2 * n + 1 {
                break;
            }
            // The most violated condition: a held stop that pulls, or a free
            // coordinate on a stop accelerating outward.
            let m = &data.mass_matrix;
            let mut worst: Option<(usize, f64)> = None;
            for i in 0..n {
                let s = self.side(i, q[i]);
                if s == 0.0 {
                    continue;
                }
                let violation = if self.held[i] {
                    let lambda: f64 =
                        (0..n).map(|j| m[(i, j)] * self.solution[j]).sum::<f64>() - self.rhs[i];
                    s * lambda
                } else if s * qd[i] >= 0.0 {
                    s * self.solution[i]
                } else {
                    0.0
                };
                if violation > 0.0 && worst.is_none_or(|(_, w)| violation > w) {
                    worst = Some((i, violation));
                }
            }
            match worst {
                Some((i, _)) => self.held[i] = !self.held[i],
                None => break,
            }
        }
        out.copy_from_slice(&self.solution);
        Ok(())
    }

    /// q̈_F = M_FF⁻¹ rhs_F by Cholesky on the free block, q̈ = 0 when held.
    fn solve_free(&mut self, model: &Model, data: &DynamicsData) -> Result<()> {
        self.free.clear();
        self.free.extend((0..self.len()).filter(|&i| !self.held[i]));
        let f = self.free.len();
        let m = &data.mass_matrix;
        let l = &mut self.factor;
        for (a, &i) in self.free.iter().enumerate() {
            for (b, &j) in self.free.iter().enumerate().take(a + 1) {
                let mut s = m[(i, j)];
                for k in 0..b {
                    s -= l[(a, k)] * l[(b, k)];
                }
                if a == b {
                    if !(s.is_finite() && s > 0.0) {
                        return Err(DynamicsError::Singular(format!(
                            "mass matrix of the coordinates of `{}` free of their stops (coordinate `{}`)",
                            model.name,
                            model.coordinates()[i].name
                        )));
                    }
                    l[(a, a)] = s.sqrt();
                } else {
                    l[(a, b)] = s / l[(b, b)];
                }
            }
        }
        self.solution.iter_mut().for_each(|x| *x = 0.0);
        // L y = rhs_F, then Lᵀ x = y, written through `solution[free]`.
        for a in 0..f {
            let mut s = self.rhs[self.free[a]];
            for k in 0..a {
                s -= l[(a, k)] * self.solution[self.free[k]];
            }
            self.solution[self.free[a]] = s / l[(a, a)];
        }
        for a in (0..f).rev() {
            let mut s = self.solution[self.free[a]];
            for k in (a + 1)..f {
                s -= l[(k, a)] * self.solution[self.free[k]];
            }
            self.solution[self.free[a]] = s / l[(a, a)];
        }
        Ok(())
    }

    /// The inelastic stop: q ← clamp(q, lower, upper); q̇ᵢ ← 0 where qᵢ sits
    /// on a bound and q̇ᵢ points out of the range.
    pub fn enforce(&self, q: &mut [f64], qd: &mut [f64]) {
        for (i, (qi, vi)) in q.iter_mut().zip(qd.iter_mut()).enumerate() {
            let (lo, hi) = (self.lower[i], self.upper[i]);
            if *qi >= hi {
                *qi = hi;
                if *vi > 0.0 {
                    *vi = 0.0;
                }
            } else if *qi <= lo {
                *qi = lo;
                if *vi < 0.0 {
                    *vi = 0.0;
                }
            }
        }
    }
}
