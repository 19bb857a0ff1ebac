//! The report of the finger tests ([`TrackReport`]).

use serde::Serialize;

/// One point-to-point move.
#[derive(Debug, Clone, Serialize)]
pub struct MoveRow {
    /// The law.
    pub controller: String,
    /// Fingertip payload (g).
    pub payload_g: f64,
    /// |stroke − final position| (pulses).
    pub position_error_pulses: f64,
    /// Overshoot beyond the stroke (% of the stroke).
    pub overshoot_percent: f64,
    /// Time from the start after which the position stays within the
    /// settling band (ms); `None` if it never does.
    pub settling_ms: Option<f64>,
    /// Settling time minus that of the law without payload (ms).
    pub settling_increase_ms: Option<f64>,
    /// Mean |v − v_d| over the cruise (% of the cruise speed).
    pub speed_deviation_percent: f64,
    /// Reference − position (pulses) at every step.
    #[serde(skip)]
    pub error_trace: Vec<f64>,
}

/// One step of the commanded speed.
#[derive(Debug, Clone, Serialize)]
pub struct StepRow {
    /// The law.
    pub controller: String,
    /// Speed before the step (pulses/ms).
    pub from: f64,
    /// Speed after the step (pulses/ms).
    pub to: f64,
    /// Overshoot beyond the new speed (% of the step size).
    pub overshoot_percent: f64,
    /// Time after which the speed stays within ±5 % of the step size (ms);
    /// `None` if it never does within the hold.
    pub settling_ms: Option<f64>,
}

/// One constant-speed run.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedRow {
    /// The law.
    pub controller: String,
    /// Commanded speed (pulses/ms).
    pub target: f64,
    /// Mean of the 1 ms speed over the last 40 ms minus the target.
    pub mean_error: f64,
    /// Standard deviation of the same.
    pub std: f64,
}

/// The whole report of [`run_track`](super::run_track).
#[derive(Debug, Clone, Serialize)]
pub struct TrackReport {
    /// Model name.
    pub model: String,
    /// Finger under test.
    pub finger: String,
    /// The choices where the paper is silent.
    pub assumptions: Assumptions,
    /// The moves, per law and payload.
    pub point_to_point: Vec<MoveRow>,
    /// The speed steps, per law.
    pub speed_steps: Vec<StepRow>,
    /// The constant-speed runs, per law and speed.
    pub constant_speed: Vec<SpeedRow>,
    /// Paper 002's tables.
    pub paper: PaperTables,
}

/// The choices where the paper is silent.
#[derive(Debug, Clone, Serialize)]
pub struct Assumptions {
    /// Encoder counts per joint radian.
    pub counts_per_rad: f64,
    /// Rotor inertia J_m (kg·m², motor side).
    pub rotor_inertia_kg_m2: f64,
    /// J_m N² (kg·m²).
    pub reflected_armature_kg_m2: f64,
    /// The encoder.
    pub encoder: &'static str,
    /// Control period (s).
    pub control_period_s: f64,
    /// Bandwidth of every law (rad/s).
    pub bandwidth_rad_s: f64,
    /// Stroke of the move (pulses).
    pub stroke_pulses: f64,
    /// Cruise speed (pulses/ms).
    pub cruise_pulses_per_ms: f64,
    /// Settling band (pulses).
    pub settling_band_pulses: f64,
}

/// Paper 002's tables.
#[derive(Debug, Clone, Serialize)]
pub struct PaperTables {
    /// (g, speed deviation %, position error pulses, settling-time increase ms).
    pub payload: Vec<[f64; 4]>,
    /// The overshoot bound of the move (%).
    pub overshoot_percent_below: f64,
    /// The speed-step figures.
    pub speed_steps: &'static str,
    /// (pulses/ms, mean error ±, std).
    pub constant_speed: Vec<[f64; 3]>,
}
