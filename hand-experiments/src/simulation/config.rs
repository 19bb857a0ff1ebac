//! The inputs of [`run_simulation`](super::run_simulation): the law, its
//! gains, the posture and torques, the integrator and the step.

use hand_dynamics::IntegratorKind;
use serde::Serialize;

/// The law that tracks the target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SimulationLaw {
    /// τ = K_p e − K_d q̇ (+ G).
    Pd,
    /// PID with clamped integral and filtered derivative (+ G).
    Pid,
    /// τ = M (K_p e + K_d ė) + C q̇ + G.
    ComputedTorque,
    /// Fingertip impedance at the target's fingertips (+ G).
    Impedance,
    /// Khatib operational-space control of the fingertip positions.
    OperationalSpace,
}

/// The configuration of [`run_simulation`](super::run_simulation). Errors
/// name the field (`dt`, `kp`, …) or, for a group of gains, the law
/// (`pid gains`, `impedance gains`, `operational space`).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SimulationConfig {
    /// Simulated time (s), > 0.
    pub duration: f64,
    /// Recording (and control) step (s), > 0.
    pub dt: f64,
    /// The integration scheme.
    pub integrator: IntegratorKind,
    /// Initial posture (nq values; the neutral posture if `None`).
    pub q0: Option<Vec<f64>>,
    /// Constant torque per coordinate (nq values; zero if `None`).
    pub constant_torque: Option<Vec<f64>>,
    /// The posture the law tracks (no law without one, unless
    /// `gravity_compensation`: then τ_const + G(q)).
    pub target: Option<Vec<f64>>,
    /// Follow a rest-to-rest minimum-jerk path from q0 to the target over
    /// this time (s) instead of a step to it.
    pub min_jerk: Option<f64>,
    /// The law that tracks the target.
    pub law: SimulationLaw,
    /// K_p of the PD / PID law on every coordinate (default from the model).
    pub kp: Option<f64>,
    /// K_d of the PD / PID law on every coordinate (default from the model).
    pub kd: Option<f64>,
    /// Add G(q) to the PD or PID law.
    pub gravity_compensation: bool,
    /// K_i of the PID.
    pub ki: f64,
    /// Bound of the PID's integral state (none if `None`).
    pub integral_limit: Option<f64>,
    /// Time constant of the PID's derivative filter (s; 0: none).
    pub derivative_filter: f64,
    /// Natural frequency ω (rad/s) of the model's default PD gains and of
    /// the computed-torque and operational-space error dynamics.
    pub omega: f64,
    /// Fingertip stiffness of the impedance law (N/m).
    pub stiffness: f64,
    /// Fingertip damping of the impedance law (N·s/m).
    pub tip_damping: f64,
    /// Null-space posture stiffness (impedance / operational space).
    pub null_kp: f64,
    /// Null-space posture damping (impedance / operational space).
    pub null_kd: f64,
}

impl Default for SimulationConfig {
    /// One second at 1 ms, implicit, passive (no target, no torque); PD with
    /// the model's gains at ω = 20 rad/s once a target is set.
    fn default() -> Self {
        Self {
            duration: 1.0,
            dt: 0.001,
            integrator: IntegratorKind::ImplicitVelocity,
            q0: None,
            constant_torque: None,
            target: None,
            min_jerk: None,
            law: SimulationLaw::Pd,
            kp: None,
            kd: None,
            gravity_compensation: false,
            ki: 0.0,
            integral_limit: None,
            derivative_filter: 0.0,
            omega: 20.0,
            stiffness: 200.0,
            tip_damping: 2.0,
            null_kp: 0.0,
            null_kd: 0.0,
        }
    }
}
