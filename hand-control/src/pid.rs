//! Joint PID with a clamped integrator, conditional integration under
//! torque saturation and a first-order filtered derivative; PD, PD +
//! gravity compensation and joint impedance are its special cases.

use hand_dynamics::{gravity, DynamicsData};
use hand_kinematics::Model;

use crate::controller::{check_call, elapsed, Controller, State};
use crate::error::{check_len, check_non_negative_entries, invalid, Result};
use crate::pid_core::{derivative_blend, pid_step, ScalarPidGains, ScalarPidState};
use crate::reference::Reference;

/// Gains and limits of a [`Pid`], one entry per coordinate.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct PidConfig {
    /// Proportional gains K_p (N·m/rad), finite ≥ 0.
    pub kp: Vec<f64>,
    /// Integral gains K_i (N·m/(rad·s)), finite ≥ 0.
    pub ki: Vec<f64>,
    /// Derivative gains K_d (N·m·s/rad), finite ≥ 0.
    pub kd: Vec<f64>,
    /// Bound I_max of the integral state |Iᵢ| ≤ I_max,ᵢ (rad·s), ≥ 0 or +∞.
    pub integral_limit: Vec<f64>,
    /// Bound τ_max of the output |τᵢ| ≤ τ_max,ᵢ (N·m), > 0 or +∞.
    pub torque_limit: Vec<f64>,
    /// Time constant T_f (s) of the derivative filter, finite ≥ 0; 0 takes
    /// the error rate as it is.
    pub derivative_time_constant: f64,
    /// Adds the model's gravity torque G(q).
    pub gravity_compensation: bool,
}

impl PidConfig {
    /// A PID with the same gains on every coordinate of `model`, no
    /// integral or torque limit, no derivative filter, no gravity
    /// compensation.
    pub fn uniform(model: &Model, kp: f64, ki: f64, kd: f64) -> Self {
        let n = model.nq();
        Self {
            kp: vec![kp; n],
            ki: vec![ki; n],
            kd: vec![kd; n],
            integral_limit: vec![f64::INFINITY; n],
            torque_limit: vec![f64::INFINITY; n],
            derivative_time_constant: 0.0,
            gravity_compensation: false,
        }
    }
}

/// Joint-space PID:
///
/// e = q_d − q, ė = q̇_d − q̇,
/// τ = K_p e + K_i I + K_d ė_f (+ G(q)),
///
/// with, over the time Δt since the previous call,
/// - the integral I ← clamp(I + Δt e, −I_max, I_max) (backward Euler,
///   clamped: the anti-windup bound), not advanced on a coordinate whose
///   output is saturated at ±τ_max in the direction of e (conditional
///   integration);
/// - the filtered rate ė_f of T_f dė_f/dt + ė_f = ė, discretised exactly
///   for ė held over Δt: ė_f ← ė_f + (1 − e^{−Δt/T_f}) (ė − ė_f), started
///   at ė on the first call (ė_f = ė when T_f = 0);
/// - the output clamped to ±τ_max.
///
/// With K_i = 0 and T_f = 0 the law is stateless: PD τ = K_p e + K_d ė
/// ([`Pid::pd`]), with gravity compensation the PD + G law whose energy
/// V = ½ q̇ᵀ M q̇ + ½ eᵀ K_p e is a Lyapunov function for a fixed q_d
/// ([`Pid::pd_gravity`]), which is also the joint impedance with stiffness
/// K_p and damping K_d.
///
/// Each coordinate is one step of the scalar law shared with the motor
/// current loop (`pid_core::pid_step`).
///
/// The derivative acts on the measured velocity (no numerical
/// differentiation); the filter rejects its noise. Cost per call: 3 nq
/// multiply-adds, plus one [`hand_dynamics::gravity()`] with compensation.
#[derive(Debug, Clone)]
pub struct Pid {
    config: PidConfig,
    integral: Vec<f64>,
    filtered_rate: Vec<f64>,
    last_time: Option<f64>,
}

impl Pid {
    /// A PID for `model`; errors name a gain or limit of the wrong length,
    /// NaN, negative or (for the gains) infinite.
    pub fn new(model: &Model, config: PidConfig) -> Result<Self> {
        let n = model.nq();
        check_non_negative_entries("PID gain kp", n, &config.kp)?;
        check_non_negative_entries("PID gain ki", n, &config.ki)?;
        check_non_negative_entries("PID gain kd", n, &config.kd)?;
        check_len("PID integral_limit", n, config.integral_limit.len())?;
        check_len("PID torque_limit", n, config.torque_limit.len())?;
        for (i, &v) in config.integral_limit.iter().enumerate() {
            if v.is_nan() || v < 0.0 {
                return Err(invalid(
                    format!("PID integral_limit[{i}]"),
                    format!("{v} is not ≥ 0 (use +∞ for no limit)"),
                )
                .into());
            }
        }
        for (i, &v) in config.torque_limit.iter().enumerate() {
            if v.is_nan() || v <= 0.0 {
                return Err(invalid(
                    format!("PID torque_limit[{i}]"),
                    format!("{v} is not > 0 (use +∞ for no limit)"),
                )
                .into());
            }
        }
        let tf = config.derivative_time_constant;
        if !(tf.is_finite() && tf >= 0.0) {
            return Err(invalid(
                "PID derivative_time_constant",
                format!("{tf} is not a finite value ≥ 0"),
            )
            .into());
        }
        Ok(Self {
            integral: vec![0.0; n],
            filtered_rate: vec![0.0; n],
            last_time: None,
            config,
        })
    }

    /// The PD law τ = K_p (q_d − q) + K_d (q̇_d − q̇).
    pub fn pd(model: &Model, kp: &[f64], kd: &[f64]) -> Result<Self> {
        Self::new(model, Self::pd_config(model, kp, kd, false))
    }

    /// The PD + gravity law τ = K_p (q_d − q) + K_d (q̇_d − q̇) + G(q),
    /// also the joint impedance of stiffness K_p and damping K_d.
    pub fn pd_gravity(model: &Model, kp: &[f64], kd: &[f64]) -> Result<Self> {
        Self::new(model, Self::pd_config(model, kp, kd, true))
    }

    fn pd_config(model: &Model, kp: &[f64], kd: &[f64], gravity: bool) -> PidConfig {
        PidConfig {
            kp: kp.to_vec(),
            kd: kd.to_vec(),
            gravity_compensation: gravity,
            ..PidConfig::uniform(model, 0.0, 0.0, 0.0)
        }
    }

    /// Replaces K_p and K_d (same checks as [`Pid::new`]) without
    /// allocating; the integral and filter states are kept.
    pub fn set_pd_gains(&mut self, kp: &[f64], kd: &[f64]) -> Result<()> {
        let n = self.integral.len();
        check_non_negative_entries("PID gain kp", n, kp)?;
        check_non_negative_entries("PID gain kd", n, kd)?;
        self.config.kp.copy_from_slice(kp);
        self.config.kd.copy_from_slice(kd);
        Ok(())
    }

    /// The gains and limits.
    pub fn config(&self) -> &PidConfig {
        &self.config
    }

    /// The integral state I (rad·s).
    pub fn integral(&self) -> &[f64] {
        &self.integral
    }
}

impl Controller for Pid {
    fn torque(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        state: &State<'_>,
        reference: &Reference,
        tau: &mut [f64],
    ) -> Result<()> {
        let n = self.integral.len();
        check_call("PID", n, model, state, reference, tau)?;
        let dt = elapsed("PID state", self.last_time, state.time)?;
        let first = self.last_time.is_none();
        let blend = derivative_blend(first, dt, self.config.derivative_time_constant);
        if self.config.gravity_compensation {
            tau.copy_from_slice(gravity(model, data, state.q)?);
        } else {
            tau.fill(0.0);
        }
        let c = &self.config;
        for (i, t) in tau.iter_mut().enumerate() {
            let gains = ScalarPidGains {
                kp: c.kp[i],
                ki: c.ki[i],
                kd: c.kd[i],
                integral_limit: c.integral_limit[i],
                output_limit: c.torque_limit[i],
            };
            let mut channel = ScalarPidState {
                integral: self.integral[i],
                filtered_rate: self.filtered_rate[i],
            };
            let e = reference.q[i] - state.q[i];
            let rate = reference.qd[i] - state.qd[i];
            *t = pid_step(&gains, &mut channel, *t, e, rate, dt, blend);
            self.integral[i] = channel.integral;
            self.filtered_rate[i] = channel.filtered_rate;
        }
        self.last_time = Some(state.time);
        Ok(())
    }

    fn reset(&mut self) {
        self.integral.fill(0.0);
        self.filtered_rate.fill(0.0);
        self.last_time = None;
    }

    fn name(&self) -> &'static str {
        "pid"
    }
}
