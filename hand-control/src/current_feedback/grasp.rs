//! The current-feedback grasp loop of one finger motor (paper 003): drive
//! at a closing voltage, estimate the joint angle from the current, detect
//! contact from the current jump, then regulate the grasp force through the
//! force law F(C) by a PI loop on the current; release on command.

use hand_dynamics::actuator::CurrentCalibration;
use serde::{Deserialize, Serialize};

use super::contact_detector::{ContactDetector, DetectorState};
use crate::error::{check_non_negative, check_positive, invalid, Result};
use crate::pid_core::{pid_step, ScalarPidGains, ScalarPidState};

/// The phase of a [`CurrentFeedbackGrasp`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum GraspPhase {
    /// Free closing at the closing voltage; the angle estimate integrates
    /// ω(C); the contact detector watches the current.
    Approaching,
    /// Contact declared; the PI loop drives the current towards C* and has
    /// not yet reached the holding band |C_f − C*| ≤ ΔC_hold.
    Contact,
    /// The current is regulated at C* = F⁻¹(F_d): the grasp force is held.
    Holding,
    /// Opening at −V_r for the release duration, then 0 V.
    Releasing,
}

/// What the loop recorded when it declared contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactRecord {
    /// Time of the sample at which the detector confirmed contact (s).
    pub detected_time: f64,
    /// Time of the first sample of the confirmed run of current jumps: the
    /// loop's estimate of the contact onset (s).
    pub onset_time: f64,
    /// Joint angle estimate θ̂ = Σ ω(C_k) Δt_k at the onset sample (rad,
    /// from the start of the closing motion).
    pub estimated_angle: f64,
    /// Drive time T_d from the start of the closing motion to the onset (s).
    pub drive_time: f64,
}

/// Parameters of a [`CurrentFeedbackGrasp`] (SI: V, A, N, s): start from
/// [`CurrentFeedbackConfig::modular_hand`] and set the fields.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct CurrentFeedbackConfig {
    /// Supply voltage V_s (> 0): every output is clamped to ±V_s.
    pub supply_voltage: f64,
    /// Closing voltage V_c ∈ (0, V_s] of the approach (the finger runs at
    /// its no-load speed for V_c).
    pub closing_voltage: f64,
    /// Opening voltage V_r ∈ (0, V_s]: the release drives at −V_r.
    pub release_voltage: f64,
    /// How long the release drives the finger open (s, > 0); 0 V after.
    pub release_duration: f64,
    /// Desired grasp force F_d (N, ≥ 0, inside the calibrated range).
    pub target_force: f64,
    /// Proportional gain of the current loop K_p (V/A, ≥ 0).
    pub kp: f64,
    /// Integral gain of the current loop K_i (V/(A·s), > 0).
    pub ki: f64,
    /// Time constant T_c of the first-order filter on the measured current
    /// used by the angle estimate and the PI loop (s, ≥ 0; 0: no filter).
    /// The contact detector sees the raw samples.
    pub current_filter_time_constant: f64,
    /// Holding band ΔC_hold (A, > 0): Contact becomes Holding once the
    /// ramp is done and |C_f − C*| ≤ ΔC_hold.
    pub holding_band: f64,
    /// Duration T_r of the set-point ramp from the dead-zone current I₀ up
    /// to C* after contact (s, ≥ 0; 0: a step to C*).
    pub force_ramp_time: f64,
    /// Contact detector: jump threshold ΔI (A, > 0) above the free-motion
    /// current (see [`ContactDetector`]).
    pub jump_threshold: f64,
    /// Contact detector: baseline smoothing λ ∈ (0, 1].
    pub baseline_smoothing: f64,
    /// Contact detector: samples skipped at the start (the inrush), ≥ 1.
    pub warmup_samples: usize,
    /// Contact detector: consecutive jumps that confirm contact, ≥ 1.
    pub confirm_samples: usize,
}

impl CurrentFeedbackConfig {
    /// Defaults for the modular hand's finger motors at 1 kHz sampling
    /// ([`super::modular_hand_motor`]):
    /// 12 V supply, 9 V closing (the paper's Table 2 row closest to its
    /// mid-range speed), 6 V for 0.3 s to release, K_p = 10 V/A,
    /// K_i = 2000 V/(A·s), T_c = 5 ms, ΔC_hold = 10 mA, T_r = 0.2 s,
    /// ΔI = 40 mA, λ = 0.02, 30 warm-up and 3 confirming samples.
    pub fn modular_hand(target_force: f64) -> Self {
        Self {
            supply_voltage: 12.0,
            closing_voltage: 9.0,
            release_voltage: 6.0,
            release_duration: 0.3,
            target_force,
            kp: 10.0,
            ki: 2000.0,
            current_filter_time_constant: 5e-3,
            holding_band: 0.010,
            force_ramp_time: 0.2,
            jump_threshold: 0.040,
            baseline_smoothing: 0.02,
            warmup_samples: 30,
            confirm_samples: 3,
        }
    }

    /// Checks every item; errors name the first bad one.
    pub fn check(&self) -> Result<()> {
        check_positive("supply voltage", self.supply_voltage)?;
        for (what, v) in [
            ("closing voltage", self.closing_voltage),
            ("release voltage", self.release_voltage),
        ] {
            check_positive(what, v)?;
            if v > self.supply_voltage {
                return Err(invalid(
                    what,
                    format!("{v} V exceeds the supply voltage {} V", self.supply_voltage),
                )
                .into());
            }
        }
        check_positive("release duration", self.release_duration)?;
        check_non_negative("target force", self.target_force)?;
        check_non_negative("current loop gain kp", self.kp)?;
        check_positive("current loop gain ki", self.ki)?;
        check_non_negative(
            "current filter time constant",
            self.current_filter_time_constant,
        )?;
        check_positive("holding band", self.holding_band)?;
        check_non_negative("force ramp time", self.force_ramp_time)?;
        Ok(())
    }
}

/// The paper's current-feedback grasp as a per-motor controller that sees
/// only the measured motor current C and the time, and outputs the drive
/// voltage V (the PWM duty times the supply, clamped to ±V_s):
///
/// - **Approaching**: V = V_c. The filtered current C_f (T_c dC_f/dt =
///   C − C_f, exact step) gives the no-load speed ω(C_f) of the calibration
///   and the angle estimate θ̂ ← θ̂ + ω(C_f) Δt, the paper's θ = ω_s T_d with
///   the current allowed to vary (ω evaluated at C_f clamped into
///   [0, I_max] of the calibration, and ≥ 0). The raw samples feed a
///   [`ContactDetector`].
/// - **Contact** (the detector fires): the onset is the first sample of the
///   confirming run of jumps; θ̂ and the time there are recorded
///   ([`ContactRecord`]) and θ̂ is frozen. The voltage becomes the PI law
///   V = clamp(K_p e + K_i ∫e, ±V_s) on e = C_ref(t) − C_f, the integral
///   started at 0 and held while the output saturates in the direction of
///   e (the shared scalar PID core of [`crate::Pid`]). The set-point ramps
///   from the dead-zone current I₀ to C* = F⁻¹(F_d)
///   ([`CurrentCalibration::current_for_force`]) over T_r
///   ([`CurrentFeedbackGrasp::current_setpoint`]): the current first drops
///   (the object pushes the finger back a little), then the finger
///   tightens forwards onto the object, so that the gear's static friction
///   ends up opposing the closing motion, as when the force law was
///   calibrated by squeezing. Stepping straight down from the contact
///   current instead leaves the finger backed off, with the friction
///   helping it: a force η N τ_f / r above F_d.
/// - **Holding**: once the ramp is over and |C_f − C*| ≤ ΔC_hold; same PI
///   law.
/// - **Releasing** ([`CurrentFeedbackGrasp::release`]): V = −V_r for the
///   release duration, then 0.
///
/// No derivative term: the only measurement is a noisy, quantised current
/// and the electrical pole is far faster than the loop. Time semantics as
/// [`crate::Controller`]: a call at the time of the previous one returns
/// the previous voltage and leaves the state unchanged; an earlier time is
/// an error until [`CurrentFeedbackGrasp::reset`]. `update` allocates
/// nothing.
///
/// ```
/// use hand_control::current_feedback::{CurrentFeedbackConfig, CurrentFeedbackGrasp, GraspPhase};
/// use hand_dynamics::actuator::{CurrentCalibration, Polynomial};
/// // F(I) = 10 (I − 0.15) N above a 150 mA dead zone, ω(I) = 4 I rad/s, up to 0.6 A.
/// let force = Polynomial::new(vec![-1.5, 10.0]).unwrap();
/// let speed = Polynomial::new(vec![0.0, 4.0]).unwrap();
/// let cal = CurrentCalibration::new(force, 0.15, speed, 0.6).unwrap();
/// let mut grasp = CurrentFeedbackGrasp::new(CurrentFeedbackConfig::modular_hand(1.0), cal).unwrap();
/// // Free closing at a steady 242 mA (the paper's 9 V row), then a jump.
/// for k in 0..100 {
///     assert_eq!(grasp.update(k as f64 * 1e-3, 0.242).unwrap(), 9.0);
/// }
/// // θ̂ = ω(242 mA) · T_d (first step: no elapsed time; the filter starts at the first sample).
/// assert!((grasp.estimated_angle() - 4.0 * 0.242 * 0.099).abs() < 1e-9);
/// for k in 100..104 {
///     grasp.update(k as f64 * 1e-3, 0.400).unwrap();
/// }
/// assert_eq!(grasp.phase(), GraspPhase::Contact);
/// assert!((grasp.contact().unwrap().onset_time - 0.100).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct CurrentFeedbackGrasp {
    config: CurrentFeedbackConfig,
    calibration: CurrentCalibration,
    detector: ContactDetector,
    target_current: f64,
    gains: ScalarPidGains,
    // State.
    phase: GraspPhase,
    pid: ScalarPidState,
    filtered_current: f64,
    estimated_angle: f64,
    start_time: Option<f64>,
    last_time: Option<f64>,
    last_voltage: f64,
    release_start: f64,
    contact_time: f64,
    contact: Option<ContactRecord>,
    /// The last `confirm_samples` (time, θ̂) pairs, a ring at `ring_head`.
    ring: Vec<(f64, f64)>,
    ring_head: usize,
}

impl CurrentFeedbackGrasp {
    /// The loop for `config` with force and speed laws `calibration`.
    /// Errors name the bad item (a config entry, a detector parameter, or a
    /// target force outside the calibration).
    pub fn new(config: CurrentFeedbackConfig, calibration: CurrentCalibration) -> Result<Self> {
        config.check()?;
        let detector = ContactDetector::new(
            config.jump_threshold,
            config.baseline_smoothing,
            config.warmup_samples,
            config.confirm_samples,
        )?;
        let target_current = calibration.current_for_force(config.target_force)?;
        let gains = ScalarPidGains {
            kp: config.kp,
            ki: config.ki,
            kd: 0.0,
            integral_limit: config.supply_voltage / config.ki,
            output_limit: config.supply_voltage,
        };
        Ok(Self {
            ring: vec![(0.0, 0.0); config.confirm_samples],
            config,
            calibration,
            detector,
            target_current,
            gains,
            phase: GraspPhase::Approaching,
            pid: ScalarPidState::default(),
            filtered_current: 0.0,
            estimated_angle: 0.0,
            start_time: None,
            last_time: None,
            last_voltage: 0.0,
            release_start: 0.0,
            contact_time: 0.0,
            contact: None,
            ring_head: 0,
        })
    }

    /// Changes the desired force F_d (C* = F⁻¹(F_d)); allocates nothing.
    pub fn set_target_force(&mut self, force: f64) -> Result<()> {
        check_non_negative("target force", force)?;
        self.target_current = self.calibration.current_for_force(force)?;
        self.config.target_force = force;
        Ok(())
    }

    /// Starts the release: −V_r for the release duration from the time of
    /// the next update on, then 0 V.
    pub fn release(&mut self) {
        self.phase = GraspPhase::Releasing;
        // Marks "starts at the next update".
        self.release_start = f64::NEG_INFINITY;
    }

    /// Back to the start of a closing motion (detector, filter, estimate,
    /// integral and clock forgotten).
    pub fn reset(&mut self) {
        self.detector.reset();
        self.phase = GraspPhase::Approaching;
        self.pid = ScalarPidState::default();
        self.filtered_current = 0.0;
        self.estimated_angle = 0.0;
        self.start_time = None;
        self.last_time = None;
        self.last_voltage = 0.0;
        self.release_start = 0.0;
        self.contact = None;
        self.ring_head = 0;
        self.ring.fill((0.0, 0.0));
    }

    /// One sample: the measured current `current` (A) at `time` (s); returns
    /// the drive voltage (V) to hold until the next sample.
    pub fn update(&mut self, time: f64, current: f64) -> Result<f64> {
        if !time.is_finite() {
            return Err(invalid("current loop time", format!("{time} is not finite")).into());
        }
        if !current.is_finite() {
            return Err(
                invalid("measured motor current", format!("{current} is not finite")).into(),
            );
        }
        let dt = match self.last_time {
            None => 0.0,
            Some(last) if time > last => time - last,
            Some(last) if time == last => return Ok(self.last_voltage),
            Some(last) => {
                return Err(invalid(
                    "current loop time",
                    format!("{time} is earlier than the previous call at {last}; reset the loop"),
                )
                .into())
            }
        };
        let first = self.last_time.is_none();
        if first {
            self.start_time = Some(time);
            self.filtered_current = current;
        }
        if self.phase == GraspPhase::Releasing && self.release_start == f64::NEG_INFINITY {
            self.release_start = time;
        }
        // Angle estimate over (t_{k-1}, t_k]: the speed of the previous
        // filtered current held over the interval.
        if self.phase == GraspPhase::Approaching {
            self.estimated_angle += self.speed_estimate() * dt;
        }
        let tc = self.config.current_filter_time_constant;
        if !first {
            let blend = if tc == 0.0 { 1.0 } else { -(-dt / tc).exp_m1() };
            self.filtered_current += blend * (current - self.filtered_current);
        }
        let voltage = match self.phase {
            GraspPhase::Approaching => {
                self.push_ring(time);
                if self.detector.update(current)? == DetectorState::Contact {
                    self.declare_contact(time);
                    self.phase = GraspPhase::Contact;
                    self.contact_time = time;
                    self.pid = ScalarPidState::default();
                    self.regulate(time, 0.0)
                } else {
                    self.config.closing_voltage
                }
            }
            GraspPhase::Contact | GraspPhase::Holding => {
                let v = self.regulate(time, dt);
                if self.phase == GraspPhase::Contact
                    && time - self.contact_time >= self.config.force_ramp_time
                    && (self.filtered_current - self.target_current).abs()
                        <= self.config.holding_band
                {
                    self.phase = GraspPhase::Holding;
                }
                v
            }
            GraspPhase::Releasing => {
                if time - self.release_start < self.config.release_duration {
                    -self.config.release_voltage
                } else {
                    0.0
                }
            }
        };
        self.last_time = Some(time);
        self.last_voltage = voltage;
        Ok(voltage)
    }

    /// The current set-point: the ramp I₀ + (C* − I₀) min(1, (t − t_c) / T_r)
    /// from the contact time t_c, then C*.
    pub fn current_setpoint(&self, time: f64) -> f64 {
        let ramp = self.config.force_ramp_time;
        let start = self.calibration.dead_zone().min(self.target_current);
        let share = if ramp == 0.0 {
            1.0
        } else {
            ((time - self.contact_time) / ramp).clamp(0.0, 1.0)
        };
        start + (self.target_current - start) * share
    }

    fn regulate(&mut self, time: f64, dt: f64) -> f64 {
        let e = self.current_setpoint(time) - self.filtered_current;
        pid_step(&self.gains, &mut self.pid, 0.0, e, 0.0, dt, 1.0)
    }

    fn push_ring(&mut self, time: f64) {
        self.ring[self.ring_head] = (time, self.estimated_angle);
        self.ring_head = (self.ring_head + 1) % self.ring.len();
    }

    /// The detector confirmed at this sample after `confirm_samples`
    /// consecutive jumps: the onset is the oldest ring entry (the ring
    /// holds exactly those samples; the head points at the oldest).
    fn declare_contact(&mut self, time: f64) {
        let (onset_time, estimated_angle) = self.ring[self.ring_head];
        self.estimated_angle = estimated_angle;
        self.contact = Some(ContactRecord {
            detected_time: time,
            onset_time,
            estimated_angle,
            drive_time: onset_time - self.start_time.unwrap_or(onset_time),
        });
    }

    /// ω(C_f) of the calibration with C_f clamped into [0, I_max], ≥ 0.
    fn speed_estimate(&self) -> f64 {
        let c = self
            .filtered_current
            .clamp(0.0, self.calibration.max_current());
        self.calibration.speed(c).max(0.0)
    }

    /// The phase.
    pub fn phase(&self) -> GraspPhase {
        self.phase
    }

    /// The contact record once contact was declared.
    pub fn contact(&self) -> Option<&ContactRecord> {
        self.contact.as_ref()
    }

    /// The joint angle estimate θ̂ (rad from the start; frozen at the
    /// contact onset).
    pub fn estimated_angle(&self) -> f64 {
        self.estimated_angle
    }

    /// The target current C* = F⁻¹(F_d) (A).
    pub fn target_current(&self) -> f64 {
        self.target_current
    }

    /// The filtered current C_f (A).
    pub fn filtered_current(&self) -> f64 {
        self.filtered_current
    }

    /// The force the calibration reads from the filtered current, F(C_f) (N).
    pub fn estimated_force(&self) -> f64 {
        self.calibration.force(self.filtered_current)
    }

    /// The parameters.
    pub fn config(&self) -> &CurrentFeedbackConfig {
        &self.config
    }

    /// The force and speed laws.
    pub fn calibration(&self) -> &CurrentCalibration {
        &self.calibration
    }
}
