//! Current-feedback calibration of a finger: fingertip force and free joint
//! speed as polynomials of the motor drive current, the force dead zone and
//! the inverse (current for a wanted force), fitted to measured pairs as
//! paper 003 calibrated its finger (a cubic force law over 20 stall points,
//! a quadratic no-load speed law). Everything here is SI: currents in A,
//! forces in N, speeds in rad/s.

use serde::{Deserialize, Serialize};

use crate::actuator::polynomial_fit::{fit_polynomial, Polynomial, PolynomialFit};
use crate::error::Result;
use hand_check::{check_non_negative, check_positive, invalid};

/// Force and speed laws of one finger as functions of the drive current I:
///
/// - F(I) = 0 for I < I₀ (the dead zone: the finger moves freely, no
///   contact), F(I) = max(0, p_F(I)) for I ≥ I₀;
/// - ω(I) = p_ω(I), the no-load joint speed, and θ = ω(I) T_d after a drive
///   time T_d (the paper's angle model, valid before contact).
///
/// Both laws are trusted only up to `max_current`, the top of the calibrated
/// range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurrentCalibration {
    force: Polynomial,
    dead_zone: f64,
    speed: Polynomial,
    max_current: f64,
}

/// A calibration fitted to measurements together with the two fits behind it.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationFit {
    /// The calibration built from the two polynomials.
    pub calibration: CurrentCalibration,
    /// Fit of force vs current over the pairs at or above the dead zone.
    pub force_fit: PolynomialFit,
    /// Fit of no-load speed vs current.
    pub speed_fit: PolynomialFit,
}

impl CurrentCalibration {
    /// A calibration from its laws: `force` (A → N) with dead zone
    /// `dead_zone` (A), `speed` (A → rad/s), valid up to `max_current` (A,
    /// above the dead zone).
    pub fn new(
        force: Polynomial,
        dead_zone: f64,
        speed: Polynomial,
        max_current: f64,
    ) -> Result<Self> {
        check_non_negative("force dead zone current", dead_zone)?;
        check_positive("calibration max current", max_current)?;
        if max_current <= dead_zone {
            return Err(invalid(
                "calibration max current",
                format!("{max_current} A is not above the dead zone {dead_zone} A"),
            )
            .into());
        }
        Ok(Self {
            force,
            dead_zone,
            speed,
            max_current,
        })
    }

    /// Fits the laws to measured pairs: `force_pairs` (current A, fingertip
    /// force N) by a polynomial of degree `force_degree` over the pairs with
    /// current ≥ `dead_zone` (the others are free motion and carry no
    /// force), and `speed_pairs` (current A, no-load joint speed rad/s) by
    /// one of degree `speed_degree`. `max_current` is the largest measured
    /// current. Errors name the data set with too few points.
    pub fn from_measurements(
        force_pairs: &[(f64, f64)],
        force_degree: usize,
        dead_zone: f64,
        speed_pairs: &[(f64, f64)],
        speed_degree: usize,
    ) -> Result<CalibrationFit> {
        check_non_negative("force dead zone current", dead_zone)?;
        for (what, pairs) in [("force", force_pairs), ("speed", speed_pairs)] {
            if let Some(k) = pairs
                .iter()
                .position(|(c, v)| !(c.is_finite() && v.is_finite()))
            {
                return Err(invalid(
                    format!("{what} calibration pair {k}"),
                    format!("{:?} is not finite", pairs[k]),
                )
                .into());
            }
        }
        let (fx, fy): (Vec<f64>, Vec<f64>) = force_pairs
            .iter()
            .filter(|(c, _)| *c >= dead_zone)
            .copied()
            .unzip();
        if fx.len() < force_degree + 1 {
            return Err(invalid(
                "force calibration pairs",
                format!(
                    "{} pairs at or above the dead zone {dead_zone} A cannot determine a degree {force_degree} law (need at least {})",
                    fx.len(),
                    force_degree + 1
                ),
            ).into());
        }
        if speed_pairs.len() < speed_degree + 1 {
            return Err(invalid(
                "speed calibration pairs",
                format!(
                    "{} pairs cannot determine a degree {speed_degree} law (need at least {})",
                    speed_pairs.len(),
                    speed_degree + 1
                ),
            )
            .into());
        }
        let (sx, sy): (Vec<f64>, Vec<f64>) = speed_pairs.iter().copied().unzip();
        let force_fit = fit_polynomial(&fx, &fy, force_degree)?;
        let speed_fit = fit_polynomial(&sx, &sy, speed_degree)?;
        let max_current = fx.iter().chain(&sx).copied().fold(f64::MIN, f64::max);
        let calibration = Self::new(
            force_fit.polynomial.clone(),
            dead_zone,
            speed_fit.polynomial.clone(),
            max_current,
        )?;
        Ok(CalibrationFit {
            calibration,
            force_fit,
            speed_fit,
        })
    }

    /// The force law p_F (A → N), without the dead zone.
    pub fn force_polynomial(&self) -> &Polynomial {
        &self.force
    }

    /// The speed law p_ω (A → rad/s).
    pub fn speed_polynomial(&self) -> &Polynomial {
        &self.speed
    }

    /// The dead-zone current I₀ (A): no contact force below it.
    pub fn dead_zone(&self) -> f64 {
        self.dead_zone
    }

    /// The top of the calibrated current range (A).
    pub fn max_current(&self) -> f64 {
        self.max_current
    }

    /// Fingertip force F(I) = 0 for I < I₀, max(0, p_F(I)) otherwise (N).
    pub fn force(&self, current: f64) -> f64 {
        if current < self.dead_zone {
            0.0
        } else {
            self.force.eval(current).max(0.0)
        }
    }

    /// No-load joint speed ω(I) = p_ω(I) (rad/s).
    pub fn speed(&self, current: f64) -> f64 {
        self.speed.eval(current)
    }

    /// Joint rotation θ = ω(I) T_d after driving at current I for
    /// `drive_time` T_d (s), before contact (rad).
    pub fn joint_angle(&self, current: f64, drive_time: f64) -> f64 {
        self.speed(current) * drive_time
    }

    /// The end of the monotone increasing branch of p_F that starts at the
    /// dead zone: the first current in [I₀, I_max] where p_F′ ≤ 0 (located by
    /// a scan of 128 intervals and bisection), or I_max.
    fn monotone_branch_end(&self) -> f64 {
        let (lo, hi) = (self.dead_zone, self.max_current);
        let steps = 128;
        let mut previous = lo;
        for k in 1..=steps {
            let c = lo + (hi - lo) * k as f64 / steps as f64;
            if self.force.derivative(c) <= 0.0 {
                let (mut a, mut b) = (previous, c);
                for _ in 0..60 {
                    let m = 0.5 * (a + b);
                    if self.force.derivative(m) > 0.0 {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                return a;
            }
            previous = c;
        }
        hi
    }

    /// The smallest current I in [I₀, I_end] with F(I) ≥ `force`, where
    /// [I₀, I_end] is the increasing branch of the force law inside the
    /// calibrated range. Forces up to F(I₀) (the dead-zone edge) give I₀;
    /// above it, p_F(I) = F is solved by Newton steps kept inside a
    /// bisection bracket (a step leaving the bracket is replaced by the
    /// midpoint) to |ΔI| ≤ 1e-12 A. Errors when `force` is negative, not
    /// finite, or above the largest force of the branch.
    pub fn current_for_force(&self, force: f64) -> Result<f64> {
        check_non_negative("desired fingertip force", force)?;
        let mut lo = self.dead_zone;
        if self.force.derivative(lo) <= 0.0 {
            return Err(invalid(
                "force calibration",
                format!("the force law does not increase at the dead zone {lo} A"),
            )
            .into());
        }
        let mut hi = self.monotone_branch_end();
        let f_lo = self.force.eval(lo);
        if force <= f_lo {
            return Ok(lo);
        }
        let f_hi = self.force.eval(hi);
        if force > f_hi {
            return Err(invalid(
                "desired fingertip force",
                format!(
                    "{force} N exceeds {f_hi} N, the largest force of the calibration (at {hi} A)"
                ),
            )
            .into());
        }
        let mut c = lo + (hi - lo) * (force - f_lo) / (f_hi - f_lo);
        for _ in 0..100 {
            let residual = self.force.eval(c) - force;
            if residual > 0.0 {
                hi = c;
            } else {
                lo = c;
            }
            let slope = self.force.derivative(c);
            let newton = c - residual / slope;
            let next = if slope > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            let done = (next - c).abs() <= 1e-12 || hi - lo <= 1e-12;
            c = next;
            if done {
                break;
            }
        }
        Ok(c)
    }
}
