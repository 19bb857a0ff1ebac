//! Exact peaks of |ẋ| and |ẍ| of a [`MinimumJerk`] and checks against
//! velocity and acceleration limits.

use super::minimum_jerk::MinimumJerk;
use super::polynomial::{self, Poly};
use crate::error::{check_len, invalid, ControlError, Result};

/// The largest magnitude a derivative of one dimension reaches and when.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// max over t of |x⁽ʳ⁾(t)| (units of x per sʳ).
    pub value: f64,
    /// A time at which it is reached (s).
    pub time: f64,
}

impl MinimumJerk {
    /// Per dimension, the exact peak of |ẋᵢ(t)| over [t₀, t_N].
    ///
    /// On each segment ẋᵢ is a quartic; its extremes are at the segment ends
    /// or at the real roots of the cubic ẍᵢ, which are bracketed between the
    /// roots of x⃛ᵢ (a quadratic) and bisected.
    pub fn peak_velocities(&self) -> Vec<Peak> {
        self.peaks(1)
    }

    /// Per dimension, the exact peak of |ẍᵢ(t)| over [t₀, t_N] (a cubic per
    /// segment: its extremes are at the ends or the roots of the quadratic
    /// x⃛ᵢ).
    pub fn peak_accelerations(&self) -> Vec<Peak> {
        self.peaks(2)
    }

    /// Per dimension, the smallest and largest xᵢ(t) over [t₀, t_N] (the
    /// path may overshoot its via points).
    pub fn position_ranges(&self) -> Vec<(f64, f64)> {
        let mut ranges = vec![(f64::INFINITY, f64::NEG_INFINITY); self.dimension()];
        for k in 0..self.segment_count() {
            let h = self.segment_length(k);
            for (range, c) in ranges.iter_mut().zip(self.segment(k)) {
                let (lo, hi) = polynomial::range(c, 5, h);
                *range = (range.0.min(lo), range.1.max(hi));
            }
        }
        ranges
    }

    /// Refuses a trajectory whose speed or acceleration exceeds a limit:
    /// `v_max[i]`, `a_max[i]` (each > 0; `f64::INFINITY` for none) bound
    /// |ẋᵢ| and |ẍᵢ|. The error names the dimension, the time and the value.
    ///
    /// ```
    /// use hand_control::trajectory::MinimumJerk;
    ///
    /// // 1 rad in 0.5 s peaks at 15/8 · 1/0.5 = 3.75 rad/s.
    /// let traj = MinimumJerk::rest_to_rest(&[0.0], &[1.0], 0.0, 0.5)?;
    /// assert!(traj.check_limits(&[4.0], &[100.0]).is_ok());
    /// let err = traj.check_limits(&[3.0], &[100.0]).unwrap_err();
    /// assert!(err.to_string().contains("dimension 0"));
    /// # Ok::<(), hand_control::ControlError>(())
    /// ```
    pub fn check_limits(&self, v_max: &[f64], a_max: &[f64]) -> Result<()> {
        let names: Vec<String> = (0..self.dimension())
            .map(|i| format!("dimension {i}"))
            .collect();
        self.check_limits_named(v_max, a_max, &names)
    }

    /// [`Self::check_limits`] with `names[i]` for dimension i in errors.
    pub(crate) fn check_limits_named(
        &self,
        v_max: &[f64],
        a_max: &[f64],
        names: &[String],
    ) -> Result<()> {
        check_limits_vector("v_max", self.dimension(), v_max)?;
        check_limits_vector("a_max", self.dimension(), a_max)?;
        for (what, limits, peaks) in [
            ("velocity", v_max, self.peak_velocities()),
            ("acceleration", a_max, self.peak_accelerations()),
        ] {
            for (i, (peak, &limit)) in peaks.iter().zip(limits).enumerate() {
                if peak.value > limit {
                    return Err(ControlError::Infeasible(format!(
                        "the {what} of {} reaches {:.6} at t = {:.6} s, above its limit {limit}",
                        names[i], peak.value, peak.time
                    )));
                }
            }
        }
        Ok(())
    }

    /// Per dimension, the peak of |x⁽ʳ⁾| for r = `order` ∈ {1, 2}.
    fn peaks(&self, order: usize) -> Vec<Peak> {
        let mut peaks = vec![
            Peak {
                value: 0.0,
                time: self.start_time(),
            };
            self.dimension()
        ];
        for k in 0..self.segment_count() {
            let h = self.segment_length(k);
            let t_k = self.times()[k];
            for (peak, c) in peaks.iter_mut().zip(self.segment(k)) {
                let p: Poly = polynomial::nth_derivative(c, order);
                let (value, tau) = polynomial::peak_abs(&p, 5 - order, h);
                if value > peak.value {
                    *peak = Peak {
                        value,
                        time: t_k + tau,
                    };
                }
            }
        }
        peaks
    }
}

/// Every limit has the right count and is > 0 (∞ allowed); errors name
/// `what[i]`.
fn check_limits_vector(what: &str, expected: usize, values: &[f64]) -> Result<()> {
    check_len(what, expected, values.len())?;
    match values.iter().position(|&v| v.is_nan() || v <= 0.0) {
        None => Ok(()),
        Some(i) => Err(invalid(
            format!("{what}[{i}]"),
            format!("{} is not a limit > 0", values[i]),
        )
        .into()),
    }
}
