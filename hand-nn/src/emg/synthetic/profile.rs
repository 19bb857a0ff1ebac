//! Target force profiles: repeated grasp cycles of the study's protocol
//! (approach, grasp, hold, release), as trapezoids.
//!
//! After an initial rest of `rest_s`, cycle k is a linear ramp of `ramp_s`
//! from 0 to L_k, a hold at L_k for `hold_s`, a linear ramp back to 0 and a
//! rest of `rest_s`; L_k = levels[k mod len]·F_plateau.

use crate::error::{NnError, Result};
use hand_check::InputError;

/// A repeated trapezoidal force profile.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskProfile {
    /// Rest before the first cycle and after each one, s. Default 1.
    pub rest_s: f64,
    /// Duration of each ramp, s. Default 1.
    pub ramp_s: f64,
    /// Duration of each hold, s. Default 3.
    pub hold_s: f64,
    /// Plateau levels of successive cycles as fractions of the grasp's
    /// plateau force, cycled. Default [1, 0.5, 0.75] (a spread of forces
    /// for the estimator to learn).
    pub levels: Vec<f64>,
}

impl Default for TaskProfile {
    fn default() -> Self {
        Self {
            rest_s: 1.0,
            ramp_s: 1.0,
            hold_s: 3.0,
            levels: vec![1.0, 0.5, 0.75],
        }
    }
}

/// One hold of a profile: [start, end) in s and its level in N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hold {
    /// Start of the hold, s.
    pub start_s: f64,
    /// End of the hold, s.
    pub end_s: f64,
    /// Target force during the hold, N.
    pub force_n: f64,
}

impl TaskProfile {
    /// Checks the durations (finite, rest ≥ 0, ramp > 0, hold > 0) and the
    /// levels (at least one, each finite and ≥ 0; a level whose force
    /// exceeds the MVC saturates the excitation at E_max).
    pub fn validate(&self) -> Result<()> {
        let checks = [
            ("profile rest duration", self.rest_s, true),
            ("profile ramp duration", self.ramp_s, false),
            ("profile hold duration", self.hold_s, false),
        ];
        for (what, v, zero_ok) in checks {
            if !(v.is_finite() && (v > 0.0 || (zero_ok && v == 0.0))) {
                return Err(NnError::Input(InputError::InvalidParameter {
                    what: what.into(),
                    reason: format!(
                        "must be finite and {} 0 s, got {v}",
                        if zero_ok { "≥" } else { ">" }
                    ),
                }));
            }
        }
        if self.levels.is_empty() {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "profile levels".into(),
                reason: "need at least one level".into(),
            }));
        }
        if let Some((k, v)) = self
            .levels
            .iter()
            .enumerate()
            .find(|(_, v)| !(v.is_finite() && **v >= 0.0))
        {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: format!("profile level {k}"),
                reason: format!("must be finite and ≥ 0, got {v}"),
            }));
        }
        Ok(())
    }

    /// Duration of one cycle, 2·ramp + hold + rest.
    pub fn cycle_s(&self) -> f64 {
        2.0 * self.ramp_s + self.hold_s + self.rest_s
    }

    /// Target force at time t for plateau force `plateau_n` (module
    /// formula); 0 before the first ramp.
    pub fn target(&self, t: f64, plateau_n: f64) -> f64 {
        let s = t - self.rest_s;
        if s < 0.0 {
            return 0.0;
        }
        let cycle = self.cycle_s();
        let k = (s / cycle).floor();
        let u = s - k * cycle;
        let level = self.levels[(k as usize) % self.levels.len()] * plateau_n;
        if u < self.ramp_s {
            level * u / self.ramp_s
        } else if u < self.ramp_s + self.hold_s {
            level
        } else if u < 2.0 * self.ramp_s + self.hold_s {
            level * (2.0 * self.ramp_s + self.hold_s - u) / self.ramp_s
        } else {
            0.0
        }
    }

    /// The holds that end before `duration_s`.
    pub fn holds(&self, duration_s: f64, plateau_n: f64) -> Vec<Hold> {
        let mut out = Vec::new();
        let mut k = 0usize;
        loop {
            let start = self.rest_s + k as f64 * self.cycle_s() + self.ramp_s;
            let end = start + self.hold_s;
            if end > duration_s {
                return out;
            }
            out.push(Hold {
                start_s: start,
                end_s: end,
                force_n: self.levels[k % self.levels.len()] * plateau_n,
            });
            k += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_values() {
        let p = TaskProfile::default();
        assert_eq!(p.target(0.5, 8.0), 0.0);
        assert!((p.target(1.5, 8.0) - 4.0).abs() < 1e-12);
        assert_eq!(p.target(3.0, 8.0), 8.0);
        assert!((p.target(5.5, 8.0) - 4.0).abs() < 1e-12);
        assert_eq!(p.target(6.5, 8.0), 0.0);
        // second cycle at half level
        assert_eq!(p.target(1.0 + 6.0 + 2.0, 8.0), 4.0);
        let holds = p.holds(20.0, 8.0);
        assert_eq!(holds.len(), 3);
        assert_eq!(
            holds[1],
            Hold {
                start_s: 8.0,
                end_s: 11.0,
                force_n: 4.0
            }
        );
        assert!(TaskProfile {
            ramp_s: 0.0,
            ..p.clone()
        }
        .validate()
        .unwrap_err()
        .to_string()
        .contains("ramp"));
    }
}
