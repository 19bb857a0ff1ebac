//! [`run_track`]: the three finger tests for each law, from the
//! configuration to the report.

use hand_control::model_variants::with_tip_payload;
use hand_control::{
    ComputedTorque, Controller, Pid, RbfAdaptive, RbfAdaptiveConfig, Reference, State,
};
use hand_dynamics::{crba, DynamicsData, IntegratorKind, Simulator};
use hand_kinematics::Model;

use super::profile::SpeedProfile;
use super::report::{Assumptions, MoveRow, PaperTables, SpeedRow, StepRow, TrackReport};
use super::{
    COUNTS_PER_RAD, CRUISE, DT, GEAR_RATIO, LEVEL_HOLD, OMEGA, PAPER_CONSTANT, PAPER_PAYLOAD, RAMP,
    ROTOR_INERTIA, SETTLE_BAND, SPEED_LEVELS, STROKE,
};
use crate::error::{ExperimentError, Result};

/// A law of the finger tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackController {
    /// The RBF adaptive law (Λ = ω, `RbfAdaptiveConfig::for_model`).
    RbfAdaptive,
    /// PD + nominal gravity, K_p = ω² M_ii, K_d = 2ω M_ii.
    Pd,
    /// Computed torque critically damped at ω.
    ComputedTorque,
}

impl TrackController {
    /// Every law, in the report's order.
    pub const ALL: [Self; 3] = [Self::RbfAdaptive, Self::Pd, Self::ComputedTorque];

    /// The name in the report (`rbf-adaptive`, `pd`, `computed-torque`).
    pub fn name(self) -> &'static str {
        match self {
            Self::RbfAdaptive => "rbf-adaptive",
            Self::Pd => "pd",
            Self::ComputedTorque => "computed-torque",
        }
    }

    /// The law of that name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The stage name of errors of the law.
    fn controller_stage(self) -> &'static str {
        match self {
            Self::RbfAdaptive => "rbf-adaptive controller",
            Self::Pd => "pd controller",
            Self::ComputedTorque => "computed-torque controller",
        }
    }

    /// The stage name of errors of its simulation.
    fn simulation_stage(self) -> &'static str {
        match self {
            Self::RbfAdaptive => "rbf-adaptive simulation",
            Self::Pd => "pd simulation",
            Self::ComputedTorque => "computed-torque simulation",
        }
    }
}

/// The configuration of [`run_track`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct TrackConfig {
    /// The one-coordinate (one-motor) finger under test.
    pub finger: String,
    /// The laws, each running every test.
    pub controllers: Vec<TrackController>,
    /// Fingertip payloads of the move (g), each in [0, 1000].
    pub payloads_g: Vec<f64>,
    /// Rotor inertia J_m of the finger motor (kg·m², motor side), reflected
    /// through the 64:1 gear as the armature J_m N² of every joint the
    /// model gives none (plant and nominal model alike).
    pub rotor_inertia: f64,
}

impl Default for TrackConfig {
    /// Finger `index`, every law, payloads 0, 50, 100, 150 g, J_m =
    /// [`ROTOR_INERTIA`].
    fn default() -> Self {
        Self {
            finger: "index".into(),
            controllers: TrackController::ALL.to_vec(),
            payloads_g: vec![0.0, 50.0, 100.0, 150.0],
            rotor_inertia: ROTOR_INERTIA,
        }
    }
}

/// The model with the motor's armature, the driven coordinate and the
/// start posture.
struct Setup {
    nominal: Model,
    finger: String,
    coordinate: usize,
    start: Vec<f64>,
}

fn setup(mut model: Model, config: &TrackConfig) -> Result<Setup> {
    let Some(f) = model.fingers().iter().find(|f| f.name == config.finger) else {
        let names: Vec<&str> = model.fingers().iter().map(|f| f.name.as_str()).collect();
        return Err(ExperimentError::input_error(
            "finger",
            format!(
                "model `{}` has no finger `{}` (fingers: {names:?})",
                model.name, config.finger
            ),
        ));
    };
    if f.coordinates.len() != 1 {
        return Err(ExperimentError::input_error(
            "finger",
            format!(
                "finger `{}` has {} coordinates; the experiment drives one motor (a one-coordinate finger such as biomimetic_hand's index)",
                f.name,
                f.coordinates.len()
            ),
        ));
    }
    let coordinate = f.coordinates[0];
    for c in 0..model.nq() {
        let joint = model.coordinates()[c].joint;
        let mut dynamics = model.joints()[joint].dynamics;
        if dynamics.armature == 0.0 {
            dynamics.armature = config.rotor_inertia * GEAR_RATIO * GEAR_RATIO;
            model
                .set_joint_dynamics(joint, dynamics)
                .map_err(|source| ExperimentError::Kinematics {
                    input: "rotor_inertia",
                    source,
                })?;
        }
    }
    let limits = model.coordinates()[coordinate].limits;
    let travel = 26_000.0 / COUNTS_PER_RAD;
    if limits.upper - limits.lower <= travel + 0.1 {
        return Err(ExperimentError::input_error(
            "finger",
            format!(
                "coordinate `{}` spans {:.2} rad; the speed tests need {:.2} rad (26 000 pulses)",
                model.coordinates()[coordinate].name,
                limits.upper - limits.lower,
                travel + 0.1
            ),
        ));
    }
    let mut start = model.neutral().as_slice().to_vec();
    start[coordinate] = limits.lower + 0.05;
    Ok(Setup {
        finger: config.finger.clone(),
        nominal: model,
        coordinate,
        start,
    })
}

fn controller(law: TrackController, s: &Setup) -> Result<Box<dyn Controller>> {
    let model = &s.nominal;
    let ctl = ExperimentError::control(law.controller_stage());
    Ok(match law {
        TrackController::RbfAdaptive => {
            let config = RbfAdaptiveConfig::for_model(model, OMEGA)
                .and_then(|c| c.only(&[s.finger.as_str()]))
                .map_err(&ctl)?;
            Box::new(RbfAdaptive::new(model, config).map_err(&ctl)?)
        }
        TrackController::Pd => {
            let mut data = DynamicsData::new(model);
            let m =
                crba(model, &mut data, &s.start).map_err(ExperimentError::dynamics("pd gains"))?;
            let kp: Vec<f64> = (0..model.nq()).map(|i| OMEGA * OMEGA * m[(i, i)]).collect();
            let kd: Vec<f64> = (0..model.nq()).map(|i| 2.0 * OMEGA * m[(i, i)]).collect();
            Box::new(Pid::pd_gravity(model, &kp, &kd).map_err(&ctl)?)
        }
        TrackController::ComputedTorque => {
            Box::new(ComputedTorque::critically_damped(model, OMEGA).map_err(&ctl)?)
        }
    })
}

/// Runs `profile` on the plant (nominal + `payload_kg` at the tip) and
/// returns the encoder count of the driven coordinate at every step.
fn simulate(
    s: &Setup,
    law: TrackController,
    payload_kg: f64,
    profile: &SpeedProfile,
    duration: f64,
) -> Result<Vec<f64>> {
    let plant = with_tip_payload(&s.nominal, &s.finger, payload_kg)
        .map_err(ExperimentError::control("payload"))?;
    let mut control = controller(law, s)?;
    let dynamics = ExperimentError::dynamics(law.simulation_stage());
    let mut sim = Simulator::new(plant, IntegratorKind::Rk4, DT).map_err(&dynamics)?;
    let n = s.nominal.nq();
    sim.set_state(&s.start, &vec![0.0; n]).map_err(&dynamics)?;
    let mut reference =
        Reference::hold(&s.nominal, &s.start).map_err(ExperimentError::control("reference"))?;
    let mut data = DynamicsData::new(&s.nominal);
    let (mut q, mut qd, mut tau) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let steps = (duration / DT).round() as usize;
    let mut counts = Vec::with_capacity(steps + 1);
    let c = s.coordinate;
    let ctl = ExperimentError::control(law.controller_stage());
    for k in 0..=steps {
        let t = k as f64 * DT;
        let (p, v, a) = profile
            .sample(t)
            .map_err(ExperimentError::control("reference"))?;
        reference.q[c] = s.start[c] + p / COUNTS_PER_RAD;
        reference.qd[c] = v / COUNTS_PER_RAD;
        reference.qdd[c] = a / COUNTS_PER_RAD;
        q.copy_from_slice(sim.q());
        qd.copy_from_slice(sim.qd());
        counts.push(((q[c] - s.start[c]) * COUNTS_PER_RAD).floor());
        control
            .torque(
                &s.nominal,
                &mut data,
                &State::new(t, &q, &qd),
                &reference,
                &mut tau,
            )
            .map_err(&ctl)?;
        if k < steps {
            sim.step(&tau).map_err(&dynamics)?;
        }
    }
    Ok(counts)
}

/// Speeds (pulses/ms) counted over 1 ms windows, one per ms from 1 ms on.
fn window_speeds(counts: &[f64]) -> Vec<f64> {
    let per_ms = (1e-3 / DT).round() as usize;
    (1..)
        .map(|w| w * per_ms)
        .take_while(|&i| i < counts.len())
        .map(|i| counts[i] - counts[i - per_ms])
        .collect()
}

fn point_to_point(s: &Setup, law: TrackController, payload_g: f64) -> Result<MoveRow> {
    let cruise_time = (STROKE - CRUISE * RAMP * 1e3) / (CRUISE * 1e3);
    let profile = SpeedProfile::new(vec![
        (0.0, RAMP, 0.0, CRUISE),
        (RAMP + cruise_time, RAMP, CRUISE, 0.0),
    ])
    .map_err(ExperimentError::control("reference"))?;
    let duration = 0.5;
    let counts = simulate(s, law, payload_g * 1e-3, &profile, duration)?;
    let end = *counts.last().unwrap_or(&0.0);
    let peak = counts.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let settled = counts
        .iter()
        .rposition(|p| (p - STROKE).abs() > SETTLE_BAND)
        .map(|i| i + 1)
        .filter(|&i| i < counts.len())
        .map(|i| i as f64 * DT * 1e3);
    let speeds = window_speeds(&counts);
    // Cruise windows: from the end of the ramp to the start of the braking.
    let (a, b) = (
        (RAMP * 1e3).ceil() as usize + 1,
        ((RAMP + cruise_time) * 1e3).floor() as usize,
    );
    let cruise = &speeds[a.min(speeds.len())..b.min(speeds.len())];
    let deviation = cruise.iter().map(|v| (v - CRUISE).abs()).sum::<f64>()
        / cruise.len().max(1) as f64
        / CRUISE
        * 100.0;
    let reference = (0..counts.len())
        .map(|k| profile.sample(k as f64 * DT).map(|(p, _, _)| p.floor()))
        .collect::<std::result::Result<Vec<f64>, _>>()
        .map_err(ExperimentError::control("reference"))?;
    Ok(MoveRow {
        controller: law.name().into(),
        payload_g,
        position_error_pulses: (STROKE - end).abs(),
        overshoot_percent: ((peak - STROKE).max(0.0) / STROKE) * 100.0,
        settling_ms: settled,
        settling_increase_ms: None,
        speed_deviation_percent: deviation,
        error_trace: reference.iter().zip(&counts).map(|(r, c)| r - c).collect(),
    })
}

fn speed_steps(s: &Setup, law: TrackController) -> Result<Vec<StepRow>> {
    let segments = SPEED_LEVELS
        .windows(2)
        .enumerate()
        .map(|(i, w)| (LEVEL_HOLD * (i as f64 + 1.0), 0.0, w[0], w[1]))
        .collect::<Vec<_>>();
    let mut all = vec![(0.0, 0.0, 0.0, 0.0)];
    all.extend(segments);
    let profile = SpeedProfile::new(all).map_err(ExperimentError::control("reference"))?;
    let duration = LEVEL_HOLD * SPEED_LEVELS.len() as f64;
    let speeds = window_speeds(&simulate(s, law, 0.0, &profile, duration)?);
    let hold_ms = (LEVEL_HOLD * 1e3).round() as usize;
    Ok(SPEED_LEVELS
        .windows(2)
        .enumerate()
        .map(|(i, w)| {
            let (from, to) = (w[0], w[1]);
            let begin = (i + 1) * hold_ms; // window ending 1 ms after the step
            let window = &speeds[begin.min(speeds.len())..(begin + hold_ms).min(speeds.len())];
            let size = (to - from).abs();
            let sign = (to - from).signum();
            let beyond = window
                .iter()
                .map(|v| sign * (v - to))
                .fold(0.0f64, f64::max);
            let band = 0.05 * size;
            let settled = window
                .iter()
                .rposition(|v| (v - to).abs() > band)
                .map(|j| j + 1)
                .unwrap_or(0);
            StepRow {
                controller: law.name().into(),
                from,
                to,
                overshoot_percent: beyond / size * 100.0,
                settling_ms: (settled < window.len()).then_some(settled as f64 + 1.0),
            }
        })
        .collect())
}

fn constant_speed(s: &Setup, law: TrackController, target: f64) -> Result<SpeedRow> {
    let profile = SpeedProfile::new(vec![(0.0, RAMP, 0.0, target)])
        .map_err(ExperimentError::control("reference"))?;
    let duration = RAMP + 0.06;
    let speeds = window_speeds(&simulate(s, law, 0.0, &profile, duration)?);
    let tail = &speeds[speeds.len().saturating_sub(40)..];
    let n = tail.len().max(1) as f64;
    let mean = tail.iter().sum::<f64>() / n;
    let var = tail.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    Ok(SpeedRow {
        controller: law.name().into(),
        target,
        mean_error: mean - target,
        std: var.sqrt(),
    })
}

/// Paper 002's finger tests on `model`, as the module documentation
/// describes: for each law of `config.controllers`, the move under each
/// payload, the speed steps and the constant speeds of
/// [`PAPER_CONSTANT`].
///
/// Errors name the configuration field: `controllers` (none), `payloads_g`
/// (none, or a mass outside [0, 1000] g), `rotor_inertia` (not finite and
/// positive), `finger` (not a one-coordinate finger of the model with
/// room for the speed tests), or the stage that failed.
pub fn run_track(model: Model, config: &TrackConfig) -> Result<TrackReport> {
    if config.controllers.is_empty() {
        return Err(ExperimentError::input_error("controllers", "no law given"));
    }
    if !(config.rotor_inertia.is_finite() && config.rotor_inertia > 0.0) {
        return Err(ExperimentError::input_error(
            "rotor_inertia",
            format!("{} is not a finite inertia > 0 kg·m²", config.rotor_inertia),
        ));
    }
    if config.payloads_g.is_empty() {
        return Err(ExperimentError::input_error(
            "payloads_g",
            "no payload given",
        ));
    }
    for (i, &p) in config.payloads_g.iter().enumerate() {
        if !(p.is_finite() && (0.0..=1000.0).contains(&p)) {
            return Err(ExperimentError::input_error(
                "payloads_g",
                format!("entry {i} ({p}) is not a mass in [0, 1000] g"),
            ));
        }
    }
    let s = setup(model, config)?;
    let mut report = TrackReport {
        model: s.nominal.name.clone(),
        finger: s.finger.clone(),
        assumptions: Assumptions {
            counts_per_rad: COUNTS_PER_RAD,
            rotor_inertia_kg_m2: config.rotor_inertia,
            reflected_armature_kg_m2: config.rotor_inertia * GEAR_RATIO * GEAR_RATIO,
            encoder: "motor-side 512 lines x4 quadrature = 2048 counts/motor rev, 64:1 gear",
            control_period_s: DT,
            bandwidth_rad_s: OMEGA,
            stroke_pulses: STROKE,
            cruise_pulses_per_ms: CRUISE,
            settling_band_pulses: SETTLE_BAND,
        },
        point_to_point: Vec::new(),
        speed_steps: Vec::new(),
        constant_speed: Vec::new(),
        paper: PaperTables {
            payload: PAPER_PAYLOAD.iter().map(|r| [r.0, r.1, r.2, r.3]).collect(),
            overshoot_percent_below: 5.0,
            speed_steps: "acceleration 0->50->100->150->200: overshoot < 5 %, settling ~10 ms; deceleration: < 3 %, ~12 ms",
            constant_speed: PAPER_CONSTANT.iter().map(|r| [r.0, r.1, r.2]).collect(),
        },
    };
    for &law in &config.controllers {
        let mut base = None;
        for &p in &config.payloads_g {
            let mut row = point_to_point(&s, law, p)?;
            if p == 0.0 {
                base = row.settling_ms;
            }
            row.settling_increase_ms = match (row.settling_ms, base) {
                (Some(a), Some(b)) => Some(a - b),
                _ => None,
            };
            report.point_to_point.push(row);
        }
        report.speed_steps.extend(speed_steps(&s, law)?);
        for (target, _, _) in PAPER_CONSTANT {
            report.constant_speed.push(constant_speed(&s, law, target)?);
        }
    }
    Ok(report)
}
