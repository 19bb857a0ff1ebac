//! Current-feedback calibration of a finger: fingertip force and free joint
//! speed as polynomials of the motor drive current, the force dead zone, the
//! inverse (current for a wanted force), and contact detection from the jump
//! of the current when the finger meets an object.
//!
//! The source is the modular direct-drive hand paper (`shared/papers/003`):
//! F_s = 4.455·10⁻⁸ C³ − 3.825·10⁻⁵ C² + 0.015 C − 1.186 (N, C in mA; no
//! contact, F = 0, below 120 mA; fitted to 20 points), and the no-load speed
//! ω_s = −4.47·10⁻⁴ C² + 0.503 C − 38.27 (°/s, C in mA) fitted to its Table 2.
//! Everything here is SI: currents in A, forces in N, speeds in rad/s.

use serde::{Deserialize, Serialize};

use crate::actuator::polynomial_fit::{fit_polynomial, Polynomial, PolynomialFit};
use crate::error::Result;
use hand_check::{check_finite_value, check_non_negative, check_positive, invalid};

/// Table 2 of the paper: no-load drive current (mA) at 7 … 12 V.
pub const PUBLISHED_SPEED_TABLE_CURRENT_MA: [f64; 6] = [154.0, 186.0, 242.0, 356.0, 473.0, 584.0];
/// Table 2 of the paper: the matching joint speed (°/s).
pub const PUBLISHED_SPEED_TABLE_SPEED_DEG_S: [f64; 6] = [29.0, 38.0, 57.0, 86.0, 96.0, 103.0];

/// The paper's force law F_s(C_d) (N, C_d in mA), highest power first.
pub const PUBLISHED_FORCE_LAW: [f64; 4] = [4.455e-8, -3.825e-5, 0.015, -1.186];
/// The paper's speed law ω_s(C_d) (°/s, C_d in mA), highest power first.
pub const PUBLISHED_SPEED_LAW: [f64; 3] = [-4.47e-4, 0.503, -38.27];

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

    /// The laws of the modular hand paper, converted to SI: the published
    /// cubic force law in mA → N with its 120 mA dead zone, and the published
    /// quadratic speed law in mA → °/s, rescaled to A → rad/s. The paper gives
    /// no current range for its 20 force points; the highest current it
    /// reports anywhere, 584 mA (Table 2, 12 V), is taken as `max_current`.
    ///
    /// Note that the cubic is 0.140 N, not 0, at 120 mA (its root is near
    /// 102 mA): F jumps from 0 to 0.14 N at the dead-zone edge, as the
    /// published law is written.
    ///
    /// ```
    /// use hand_dynamics::actuator::CurrentCalibration;
    /// let cal = CurrentCalibration::published_modular_hand();
    /// assert_eq!(cal.force(0.100), 0.0);
    /// let c: f64 = 300.0; // mA
    /// let f = 4.455e-8 * c.powi(3) - 3.825e-5 * c * c + 0.015 * c - 1.186;
    /// assert!((cal.force(0.300) - f).abs() < 1e-12);
    /// ```
    pub fn published_modular_hand() -> Self {
        // Published in mA → N and mA → °/s; C = 1000 I.
        let per_milliamp = 1000.0;
        let degree = std::f64::consts::PI / 180.0;
        Self {
            force: Polynomial::builtin(&PUBLISHED_FORCE_LAW, per_milliamp, 1.0),
            dead_zone: 0.120,
            speed: Polynomial::builtin(&PUBLISHED_SPEED_LAW, per_milliamp, degree),
            max_current: 0.584,
        }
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

/// What [`ContactDetector::update`] concluded from a current sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ContactState {
    /// Still learning the free-motion current from the first samples.
    Warmup,
    /// Moving freely: no jump above the free-motion current.
    FreeMotion,
    /// Contact: the current jumped above the free-motion current (latched).
    Contact,
}

/// Contact detection from the drive current, as the paper's grasp loop
/// does: while the finger closes freely the current sits at its no-load
/// level Ī; touching an object loads the motor and the current jumps.
///
/// - The first `warmup_samples` samples are skipped (the inrush current of
///   the motor start; state [`ContactState::Warmup`]); the next one sets Ī.
/// - Afterwards a sample I_k is a jump when I_k − Ī > ΔI (`jump_threshold`,
///   A). Samples that are not jumps update the free-motion estimate
///   Ī ← Ī + λ (I_k − Ī) with `smoothing` λ ∈ (0, 1], so a slow drift of the
///   no-load current (voltage, temperature) is followed; jumps do not.
/// - Contact is declared after `confirm_samples` consecutive jumps (a
///   debounce against single noisy samples) and stays latched until
///   [`ContactDetector::reset`].
///
/// ```
/// use hand_dynamics::actuator::{ContactDetector, ContactState};
/// let mut d = ContactDetector::new(0.05, 0.1, 3, 2).unwrap();
/// let stream = [0.30, 0.16, 0.16, 0.16, 0.17, 0.26, 0.27];
/// let states: Vec<_> = stream.iter().map(|&i| d.update(i).unwrap()).collect();
/// assert_eq!(states[4], ContactState::FreeMotion);
/// assert_eq!(states[5], ContactState::FreeMotion); // first jump, not confirmed
/// assert_eq!(states[6], ContactState::Contact);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactDetector {
    jump_threshold: f64,
    smoothing: f64,
    warmup_samples: usize,
    confirm_samples: usize,
    baseline: f64,
    initialised: bool,
    seen: usize,
    consecutive_jumps: usize,
    contact: bool,
}

impl ContactDetector {
    /// A detector with jump threshold ΔI (A, > 0), smoothing λ ∈ (0, 1],
    /// `warmup_samples` ≥ 1 and `confirm_samples` ≥ 1.
    pub fn new(
        jump_threshold: f64,
        smoothing: f64,
        warmup_samples: usize,
        confirm_samples: usize,
    ) -> Result<Self> {
        check_positive("contact jump threshold", jump_threshold)?;
        if !(smoothing > 0.0 && smoothing <= 1.0) {
            return Err(invalid(
                "contact baseline smoothing",
                format!("{smoothing} is not in (0, 1]"),
            )
            .into());
        }
        if warmup_samples == 0 {
            return Err(invalid("contact warmup samples", "must be at least 1").into());
        }
        if confirm_samples == 0 {
            return Err(invalid("contact confirm samples", "must be at least 1").into());
        }
        Ok(Self {
            jump_threshold,
            smoothing,
            warmup_samples,
            confirm_samples,
            baseline: 0.0,
            initialised: false,
            seen: 0,
            consecutive_jumps: 0,
            contact: false,
        })
    }

    /// Feeds one current sample (A); errors on NaN/∞.
    pub fn update(&mut self, current: f64) -> Result<ContactState> {
        check_finite_value("drive current sample", current)?;
        if self.contact {
            return Ok(ContactState::Contact);
        }
        if self.seen < self.warmup_samples {
            self.seen += 1;
            return Ok(ContactState::Warmup);
        }
        if !self.initialised {
            self.initialised = true;
            self.baseline = current;
            return Ok(ContactState::FreeMotion);
        }
        if current - self.baseline > self.jump_threshold {
            self.consecutive_jumps += 1;
            if self.consecutive_jumps >= self.confirm_samples {
                self.contact = true;
                return Ok(ContactState::Contact);
            }
        } else {
            self.consecutive_jumps = 0;
            self.baseline += self.smoothing * (current - self.baseline);
        }
        Ok(ContactState::FreeMotion)
    }

    /// The free-motion current estimate Ī (A; 0 until set after the warm-up).
    pub fn baseline(&self) -> f64 {
        self.baseline
    }

    /// True once contact has been declared.
    pub fn in_contact(&self) -> bool {
        self.contact
    }

    /// Forgets the baseline and the contact (start of a new closing motion).
    pub fn reset(&mut self) {
        self.baseline = 0.0;
        self.initialised = false;
        self.seen = 0;
        self.consecutive_jumps = 0;
        self.contact = false;
    }
}
