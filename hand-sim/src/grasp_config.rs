//! How a grasp trial runs: the closing law and the protocol's settings,
//! with their checks.

use std::str::FromStr;

use hand_dynamics::{DynamicsData, IntegratorKind};
use hand_kinematics::Model;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::error::{Result, SimError};

/// The law that closes the hand.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GraspController {
    /// Joint PD with gravity compensation towards the closed posture.
    Pd,
    /// Paper 003's current feedback: a DC motor per finger on its flexion
    /// coordinates, driven by hand-control's `CurrentFeedbackGrasp`
    /// ([`crate::finger_motors`]); the other coordinates as `Pd`.
    CurrentFeedback,
    /// Paper 000's hybrid posture/force law (hand-control's
    /// `HybridPostureForce`): the `Pd` posture plus J_fᵀ F_d per fingertip,
    /// F_d of [`GraspConfig::target_force`] towards the object's centre.
    Hybrid,
}

impl GraspController {
    /// The law's name on the command line (`pd`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Pd => "pd",
            Self::CurrentFeedback => "current-feedback",
            Self::Hybrid => "hybrid",
        }
    }

    /// The close phase a trial with this law needs (s): 0.5 s for `Pd` and
    /// `Hybrid` (their minimum-jerk close); 1.5 s for `CurrentFeedback`, whose motors
    /// close at their no-load speed (1 rad/s at 9 V) and meet paper 003's
    /// cylinder after about 1.6 s of travel, so that the hold starts
    /// with the squeeze ramping.
    pub fn close_duration(self) -> f64 {
        match self {
            Self::Pd | Self::Hybrid => 0.5,
            Self::CurrentFeedback => 1.5,
        }
    }
}

impl FromStr for GraspController {
    type Err = SimError;

    fn from_str(s: &str) -> Result<Self> {
        match s {
            "pd" => Ok(Self::Pd),
            "current-feedback" => Ok(Self::CurrentFeedback),
            "hybrid" => Ok(Self::Hybrid),
            other => Err(SimError::InvalidGrasp {
                what: "controller".into(),
                reason: format!("`{other}` is not one of: pd, current-feedback, hybrid"),
            }),
        }
    }
}

/// The settings of one grasp trial: start from [`GraspConfig::default`]
/// and set fields.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct GraspConfig {
    /// The closing law.
    pub controller: GraspController,
    /// Joint stiffness K_p of the PD law (N·m/rad), every coordinate.
    pub stiffness: f64,
    /// Joint damping K_d of the PD law (N·m·s/rad), every coordinate.
    pub damping: f64,
    /// Simulation step (s).
    pub dt: f64,
    /// Time to close the hand (s).
    pub close_duration: f64,
    /// Time to hold under gravity before the pushes (s).
    pub hold_duration: f64,
    /// Duration of each of the six pushes (s).
    pub push_duration: f64,
    /// Push magnitude per kilogram of object (N/kg).
    pub push_factor: f64,
    /// Gravity (m/s², world axes).
    pub gravity: Vector3<f64>,
    /// Record every n-th step in the outcome's samples (≥ 1).
    pub record_every: usize,
    /// Squeeze force F_d of each finger under `CurrentFeedback` and
    /// `Hybrid` (N, > 0).
    pub target_force: f64,
}

impl Default for GraspConfig {
    /// PD with K_p = 1 N·m/rad, K_d = 0.01 N·m·s/rad at 1 ms; 0.5 s close,
    /// 0.5 s hold, six 2 s pushes of 10 N/kg; g = 9.81 m/s² along −z;
    /// a sample every 10 ms; a 1 N squeeze under `CurrentFeedback`.
    fn default() -> Self {
        Self {
            controller: GraspController::Pd,
            stiffness: 1.0,
            damping: 0.01,
            dt: 1e-3,
            close_duration: 0.5,
            hold_duration: 0.5,
            push_duration: 2.0,
            push_factor: 10.0,
            gravity: Vector3::new(0.0, 0.0, -9.81),
            record_every: 10,
            target_force: 1.0,
        }
    }
}

/// Margin between the stable step of the PD loop and the step used.
const STEP_MARGIN: f64 = 1.5;

/// The configured PD gains, both halved until rapier's semi-implicit step
/// (hand-dynamics' `stable_step` for semi-implicit Euler at the open
/// posture) is at least [`STEP_MARGIN`] times the time step.
pub(crate) fn stable_gains(
    model: &Model,
    open: &[f64],
    config: &GraspConfig,
) -> Result<(f64, f64)> {
    let mut data = DynamicsData::new(model);
    let (mut kp, mut kd) = (config.stiffness, config.damping);
    for _ in 0..40 {
        let bound = hand_dynamics::stable_step(
            model,
            &mut data,
            open,
            kp,
            kd,
            IntegratorKind::SemiImplicitEuler,
        )
        .unwrap_or(0.0);
        if bound >= STEP_MARGIN * config.dt {
            return Ok((kp, kd));
        }
        kp *= 0.5;
        kd *= 0.5;
    }
    Err(SimError::InvalidGrasp {
        what: "PD gains".into(),
        reason: format!(
            "K_p = {}, K_d = {} stay unstable at dt = {} s for hand `{}` after halving 40 times",
            config.stiffness, config.damping, config.dt, model.name
        ),
    })
}

pub(crate) fn check_config(config: &GraspConfig) -> Result<()> {
    let bad = |what: &str, value: f64| SimError::InvalidGrasp {
        what: what.into(),
        reason: format!("{value} is not a finite value > 0"),
    };
    for (what, value) in [
        ("time step", config.dt),
        ("close duration", config.close_duration),
        ("push duration", config.push_duration),
        ("stiffness", config.stiffness),
        ("target force", config.target_force),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(bad(what, value));
        }
    }
    for (what, value) in [
        ("hold duration", config.hold_duration),
        ("damping", config.damping),
        ("push factor", config.push_factor),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(SimError::InvalidGrasp {
                what: what.into(),
                reason: format!("{value} is not a finite value ≥ 0"),
            });
        }
    }
    if config.record_every == 0 {
        return Err(SimError::InvalidGrasp {
            what: "record_every".into(),
            reason: "must be ≥ 1".into(),
        });
    }
    Ok(())
}
