//! What [`run_simulation`](super::run_simulation) returns: the trajectory
//! and its summary ([`SimulationReport`]).

use hand_dynamics::{IntegratorKind, Trajectory};
use serde::Serialize;

use super::{SimulationLaw, StepSplit};

/// The default PD gains the law used: `ModelGains::summary` and the
/// model's warnings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DefaultGains {
    /// The design and the ranges of K_p and K_d.
    pub summary: String,
    /// The model's warnings (a joint with `effort="0"`, …).
    pub warnings: Vec<String>,
}

/// One coordinate at the end of the run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoordinateState {
    /// The coordinate's name.
    pub name: String,
    /// Whether its joint is revolute (q in rad, else m).
    pub revolute: bool,
    /// q (rad or m).
    pub q: f64,
    /// q̇ (rad/s or m/s).
    pub qd: f64,
}

/// One fingertip's RMSE against the forward kinematics of the
/// minimum-jerk reference.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FingertipRmse {
    /// The finger.
    pub finger: String,
    /// RMSE (m).
    pub rmse: f64,
}

/// The summary of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationReport {
    /// The model's name.
    pub model: String,
    /// The law tracking the target (`None`: no target).
    pub law: Option<SimulationLaw>,
    /// Recorded steps (samples − 1).
    pub steps: usize,
    /// The recording step (s).
    pub dt: f64,
    /// The scheme.
    pub integrator: IntegratorKind,
    /// The time reached (s).
    pub time: f64,
    /// The default gains the law used (none when given or unused).
    pub default_gains: Option<DefaultGains>,
    /// The stable-step check of an explicit scheme.
    pub step_split: StepSplit,
    /// Each coordinate at the end.
    pub final_state: Vec<CoordinateState>,
    /// Kinetic and potential energy at the start (J).
    pub start_energy: [f64; 2],
    /// Kinetic and potential energy at the end (J).
    pub final_energy: [f64; 2],
    /// Σ∫τ·q̇ dt by the trapezoid rule (J).
    pub grasp_energy: f64,
    /// The applied work (J).
    pub applied_work: f64,
    /// Each fingertip's RMSE against the minimum-jerk reference.
    pub fingertip_rmse: Option<Vec<FingertipRmse>>,
}

/// A run: its trajectory and its summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationRun {
    /// The summary.
    pub report: SimulationReport,
    /// Every recorded sample.
    pub trajectory: Trajectory,
}
