//! Paper 002's finger tests (RBF controller) in simulation: the
//! 10 000-pulse point-to-point move under fingertip payloads, the
//! speed-step test and the constant-speed test, with the RBF adaptive law
//! beside PD + gravity and computed torque ([`run_track`]).
//!
//! Choices where the paper is silent (all stated in the report):
//!
//! - Model: `biomimetic_hand`, finger `index` (paper 002's own hand: one
//!   motor drives the MCP joint and the four-bar linkage couples PIP and
//!   DIP, a one-coordinate finger). `seed_finger_coupled` has three
//!   coordinates (abduction and two flexions), not one motor.
//! - Motor: the model has no rotor data; a driven joint with zero armature
//!   gets J_m N² with N = 64 and J_m from [`TrackConfig::rotor_inertia`]
//!   (default 2.44·10⁻⁹ kg·m², so J_m N² = 10⁻⁵ kg·m², the seed models'
//!   geared DC motor, hand-kinematics/models/README.md), on the plant and
//!   the controllers' nominal model alike.
//! - Encoder: motor-side, 512 lines × 4 (quadrature) = 2048 counts per
//!   motor revolution behind a 64:1 gear, 131 072 counts per joint
//!   revolution (20 861 per rad): 10 000 pulses = 27.5° of MCP flexion,
//!   250 pulses/ms = 12 rad/s at the joint. Speeds are counted in 1 ms
//!   windows (as a DSP timer would), so they are quantised to 1 pulse/ms.
//! - Control: 10 kHz (Δt = 0.1 ms, zero-order hold), plant RK4 at the same
//!   step; every law tuned to the bandwidth ω = 60 rad/s on the nominal
//!   model (no payload): RBF with Λ = ω and the defaults of
//!   `RbfAdaptiveConfig::for_model`, zero initial weights, sgn robust term
//!   (the paper's); PD + nominal gravity with K_p = ω² M_ii,
//!   K_d = 2ω M_ii; computed torque critically damped at ω.
//! - Move: 0 → 10 000 pulses at a cruise speed of 100 pulses/ms with
//!   20 ms minimum-jerk speed ramps (0.12 s), then held to 0.5 s.
//!   Settling: within ±50 pulses (0.5 % of the stroke) for good, from the
//!   start of the move; overshoot in % of the stroke; speed deviation: mean
//!   |v − v_d| / 100 pulses/ms over the cruise.
//! - Speed steps: 0 → 50 → … → 200 → … → 0 pulses/ms, instantaneous steps
//!   of the commanded speed every 30 ms; overshoot in % of the step size,
//!   settling within ±5 % of the step size (2.5 pulses/ms).
//! - Constant speed: 20 ms ramp, then 60 ms at the target; mean and
//!   standard deviation of the 1 ms speed over its last 40 ms. The speed
//!   and constant-speed tests run without payload.

mod experiment;
mod profile;
mod report;
mod tables;

pub use experiment::{run_track, TrackConfig, TrackController};
pub use profile::SpeedProfile;
pub use report::{Assumptions, MoveRow, PaperTables, SpeedRow, StepRow, TrackReport};

/// Encoder counts per joint radian: 2048 counts/motor rev × 64 / 2π.
pub const COUNTS_PER_RAD: f64 = 2048.0 * 64.0 / std::f64::consts::TAU;
/// Control and integration step (s).
pub const DT: f64 = 1e-4;
/// Bandwidth of every law (rad/s).
pub const OMEGA: f64 = 60.0;
/// Stroke of the point-to-point move (pulses).
pub const STROKE: f64 = 10_000.0;
/// Cruise speed of the move (pulses/ms).
pub const CRUISE: f64 = 100.0;
/// Length of each speed ramp (s).
pub const RAMP: f64 = 0.02;
/// Settling band of the move (pulses).
pub const SETTLE_BAND: f64 = 50.0;
/// Gear ratio N of paper 002's finger motor.
pub const GEAR_RATIO: f64 = 64.0;
/// Default rotor inertia J_m (kg·m², motor side): J_m N² = 10⁻⁵ kg·m² at
/// the joint, the seed models' geared DC motor.
pub const ROTOR_INERTIA: f64 = 1e-5 / (GEAR_RATIO * GEAR_RATIO);
/// The commanded speeds of the speed-step test (pulses/ms).
pub const SPEED_LEVELS: [f64; 9] = [0.0, 50.0, 100.0, 150.0, 200.0, 150.0, 100.0, 50.0, 0.0];
/// How long each level of the speed-step test holds (s).
pub const LEVEL_HOLD: f64 = 0.03;

/// Paper 002's payload table: (g, speed deviation %, position error
/// pulses, settling-time increase ms).
pub const PAPER_PAYLOAD: [(f64, f64, f64, f64); 4] = [
    (0.0, 0.5, 8.0, 0.0),
    (50.0, 1.2, 10.0, 5.0),
    (100.0, 2.0, 15.0, 10.0),
    (150.0, 3.5, 20.0, 15.0),
];
/// Paper 002's constant-speed table: (pulses/ms, mean error ±, std).
pub const PAPER_CONSTANT: [(f64, f64, f64); 4] = [
    (100.0, 0.5, 0.2),
    (150.0, 0.7, 0.3),
    (200.0, 1.0, 0.4),
    (250.0, 1.2, 0.5),
];
