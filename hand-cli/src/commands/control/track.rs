//! `dexhand control track`: the finger tests of paper 002 (RBF controller)
//! in simulation: the 10 000-pulse point-to-point move under fingertip
//! payloads, the speed-step test and the constant-speed test, with the RBF
//! adaptive law beside PD + gravity and computed torque.
//!
//! Choices where the paper is silent (all stated in `--help` and the JSON):
//!
//! - Model: `biomimetic_hand`, finger `index` (paper 002's own hand: one
//!   motor drives the MCP joint and the four-bar linkage couples PIP and
//!   DIP, a one-coordinate finger). `seed_finger_coupled` has three
//!   coordinates (abduction and two flexions), not one motor.
//! - Motor: the model has no rotor data; a driven joint with zero armature
//!   gets J_m N² with N = 64 and J_m from `--rotor-inertia` (default
//!   2.44·10⁻⁹ kg·m², so J_m N² = 10⁻⁵ kg·m², the seed models' geared DC
//!   motor, hand-kinematics/models/README.md), on the plant and the
//!   controllers' nominal model alike.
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
//!   20 ms quintic speed ramps (0.12 s), then held to 0.5 s. Settling:
//!   within ±50 pulses (0.5 % of the stroke) for good, from the start of
//!   the move; overshoot in % of the stroke; speed deviation: mean
//!   |v − v_d| / 100 pulses/ms over the cruise.
//! - Speed steps: 0 → 50 → … → 200 → … → 0 pulses/ms, instantaneous steps
//!   of the commanded speed every 30 ms; overshoot in % of the step size,
//!   settling within ±5 % of the step size (2.5 pulses/ms).
//! - Constant speed: 20 ms ramp, then 60 ms at the target; mean and
//!   standard deviation of the 1 ms speed over its last 40 ms. The speed
//!   and constant-speed tests run without payload.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_control::model_variants::with_tip_payload;
use hand_control::{
    ComputedTorque, Controller, Pid, RbfAdaptive, RbfAdaptiveConfig, Reference, State,
};
use hand_dynamics::{crba, DynamicsData, IntegratorKind, Simulator};
use hand_kinematics::Model;
use serde::Serialize;

use crate::commands::{load_model, parse_list};
use crate::error::{CliError, CliResult};

/// Encoder counts per joint radian: 2048 counts/motor rev × 64 / 2π.
pub const COUNTS_PER_RAD: f64 = 2048.0 * 64.0 / std::f64::consts::TAU;
/// Control and integration step (s).
pub const DT: f64 = 1e-4;
/// Bandwidth of every law (rad/s).
pub const OMEGA: f64 = 60.0;
const STROKE: f64 = 10_000.0;
const CRUISE: f64 = 100.0; // pulses/ms
const RAMP: f64 = 0.02; // s
const SETTLE_BAND: f64 = 50.0; // pulses
/// Gear ratio N of paper 002's finger motor.
pub const GEAR_RATIO: f64 = 64.0;
/// Default rotor inertia J_m (kg·m², motor side): J_m N² = 10⁻⁵ kg·m² at
/// the joint, the seed models' geared DC motor.
const ROTOR_INERTIA: f64 = 1e-5 / (GEAR_RATIO * GEAR_RATIO);

/// Arguments of `dexhand control track`.
#[derive(Args, Debug)]
pub struct TrackArgs {
    /// Built-in model, D-H hand file or URDF (default: paper 002's hand).
    #[arg(default_value = "biomimetic_hand")]
    pub model: String,
    /// The one-coordinate (one-motor) finger under test.
    #[arg(long, default_value = "index")]
    pub finger: String,
    /// `rbf-adaptive`, `pd`, `computed-torque` or `all`.
    #[arg(long, default_value = "all")]
    pub controller: String,
    /// Fingertip payloads (g), comma-separated, each in [0, 1000].
    #[arg(long, default_value = "0,50,100,150")]
    pub payload_g: String,
    /// Print JSON instead of the tables.
    #[arg(long)]
    pub json: bool,
    /// Write a PNG of the move's position error (pulses) against time.
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// Rotor inertia J_m of the finger motor (kg·m², motor side), reflected
    /// through the 64:1 gear as the armature J_m N² of every joint the
    /// model gives none (plant and nominal model alike); default
    /// 2.44e-9 (J_m N² = 1e-5 kg·m²). A 13 mm coreless DC motor has about
    /// 6e-8.
    #[arg(long, default_value_t = ROTOR_INERTIA, allow_hyphen_values = true)]
    pub rotor_inertia: f64,
}

const CONTROLLERS: [&str; 3] = ["rbf-adaptive", "pd", "computed-torque"];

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

#[derive(Serialize)]
struct MoveRow {
    controller: String,
    payload_g: f64,
    position_error_pulses: f64,
    overshoot_percent: f64,
    settling_ms: Option<f64>,
    settling_increase_ms: Option<f64>,
    speed_deviation_percent: f64,
    #[serde(skip)]
    #[cfg_attr(
        not(feature = "plot"),
        allow(dead_code, reason = "drawn by the PNG only")
    )]
    error_trace: Vec<f64>,
}

#[derive(Serialize)]
struct StepRow {
    controller: String,
    from: f64,
    to: f64,
    overshoot_percent: f64,
    settling_ms: Option<f64>,
}

#[derive(Serialize)]
struct SpeedRow {
    controller: String,
    target: f64,
    mean_error: f64,
    std: f64,
}

#[derive(Serialize)]
struct Report {
    model: String,
    finger: String,
    assumptions: Assumptions,
    point_to_point: Vec<MoveRow>,
    speed_steps: Vec<StepRow>,
    constant_speed: Vec<SpeedRow>,
    paper: PaperTables,
}

#[derive(Serialize)]
struct Assumptions {
    counts_per_rad: f64,
    rotor_inertia_kg_m2: f64,
    reflected_armature_kg_m2: f64,
    encoder: &'static str,
    control_period_s: f64,
    bandwidth_rad_s: f64,
    stroke_pulses: f64,
    cruise_pulses_per_ms: f64,
    settling_band_pulses: f64,
}

#[derive(Serialize)]
struct PaperTables {
    payload: Vec<[f64; 4]>,
    overshoot_percent_below: f64,
    speed_steps: &'static str,
    constant_speed: Vec<[f64; 3]>,
}

/// A speed profile of the driven coordinate (pulses, ms): piecewise
/// constant speeds joined by quintic ramps v = v₀ + (v₁ − v₀) S(u),
/// S(u) = 10u³ − 15u⁴ + 6u⁵ (zero acceleration at both ends), or by
/// instantaneous steps (ramp 0).
struct Profile {
    /// (start time s, ramp s, v₀, v₁) with speeds in pulses/ms.
    segments: Vec<(f64, f64, f64, f64)>,
    /// Position (pulses) at each segment start.
    starts: Vec<f64>,
}

impl Profile {
    fn new(segments: Vec<(f64, f64, f64, f64)>) -> Self {
        let mut starts = vec![0.0];
        for w in segments.windows(2) {
            let (t0, ramp, v0, v1) = w[0];
            let p = starts.last().copied().unwrap_or(0.0);
            starts.push(p + Self::advance(w[1].0 - t0, ramp, v0, v1));
        }
        Self { segments, starts }
    }

    /// Pulses covered τ s after a segment start (speeds pulses/ms).
    fn advance(tau: f64, ramp: f64, v0: f64, v1: f64) -> f64 {
        let ms = 1e3;
        if ramp <= 0.0 || tau >= ramp {
            let ramp_part = if ramp > 0.0 {
                0.5 * (v0 + v1) * ramp
            } else {
                0.0
            };
            return ms * (ramp_part + v1 * (tau - ramp.max(0.0)));
        }
        let u = tau / ramp;
        let integral = ramp * (2.5 * u.powi(4) - 3.0 * u.powi(5) + u.powi(6));
        ms * (v0 * tau + (v1 - v0) * integral)
    }

    /// (position pulses, speed pulses/s, acceleration pulses/s²) at t.
    fn sample(&self, t: f64) -> (f64, f64, f64) {
        let i = self.segments.iter().rposition(|s| s.0 <= t).unwrap_or(0);
        let (t0, ramp, v0, v1) = self.segments[i];
        let tau = (t - t0).max(0.0);
        let p = self.starts[i] + Self::advance(tau, ramp, v0, v1);
        if ramp > 0.0 && tau < ramp {
            let u = tau / ramp;
            let s = 10.0 * u.powi(3) - 15.0 * u.powi(4) + 6.0 * u.powi(5);
            let ds = (30.0 * u * u - 60.0 * u.powi(3) + 30.0 * u.powi(4)) / ramp;
            (p, 1e3 * (v0 + (v1 - v0) * s), 1e3 * (v1 - v0) * ds)
        } else {
            (p, 1e3 * v1, 0.0)
        }
    }
}

struct Setup {
    nominal: Model,
    finger: String,
    coordinate: usize,
    start: Vec<f64>,
}

fn setup(args: &TrackArgs) -> CliResult<Setup> {
    let mut model = load_model(&args.model)?;
    let Some(f) = model.fingers().iter().find(|f| f.name == args.finger) else {
        let names: Vec<&str> = model.fingers().iter().map(|f| f.name.as_str()).collect();
        return Err(CliError::argument(
            "--finger",
            format!(
                "model `{}` has no finger `{}` (fingers: {names:?})",
                model.name, args.finger
            ),
        ));
    };
    if f.coordinates.len() != 1 {
        return Err(CliError::argument(
            "--finger",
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
            dynamics.armature = args.rotor_inertia * GEAR_RATIO * GEAR_RATIO;
            model.set_joint_dynamics(joint, dynamics)?;
        }
    }
    let limits = model.coordinates()[coordinate].limits;
    let travel = 26_000.0 / COUNTS_PER_RAD;
    if limits.upper - limits.lower <= travel + 0.1 {
        return Err(CliError::argument(
            "--finger",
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
        finger: args.finger.clone(),
        nominal: model,
        coordinate,
        start,
    })
}

fn controller(name: &str, s: &Setup) -> CliResult<Box<dyn Controller>> {
    let model = &s.nominal;
    let ctl = |e| CliError::control(format!("{name} controller"), e);
    Ok(match name {
        "rbf-adaptive" => {
            let config = RbfAdaptiveConfig::for_model(model, OMEGA)
                .and_then(|c| c.only(&[s.finger.as_str()]))
                .map_err(ctl)?;
            Box::new(RbfAdaptive::new(model, config).map_err(ctl)?)
        }
        "pd" => {
            let mut data = DynamicsData::new(model);
            let m =
                crba(model, &mut data, &s.start).map_err(|e| CliError::dynamics("pd gains", e))?;
            let kp: Vec<f64> = (0..model.nq()).map(|i| OMEGA * OMEGA * m[(i, i)]).collect();
            let kd: Vec<f64> = (0..model.nq()).map(|i| 2.0 * OMEGA * m[(i, i)]).collect();
            Box::new(Pid::pd_gravity(model, &kp, &kd).map_err(ctl)?)
        }
        _ => Box::new(ComputedTorque::critically_damped(model, OMEGA).map_err(ctl)?),
    })
}

/// Runs `profile` on the plant (nominal + `payload_kg` at the tip) and
/// returns the encoder count of the driven coordinate at every step.
fn simulate(
    s: &Setup,
    name: &str,
    payload_kg: f64,
    profile: &Profile,
    duration: f64,
) -> CliResult<Vec<f64>> {
    let plant = with_tip_payload(&s.nominal, &s.finger, payload_kg)
        .map_err(|e| CliError::control("payload", e))?;
    let mut control = controller(name, s)?;
    let dynamics = |e| CliError::dynamics(format!("{name} simulation"), e);
    let mut sim = Simulator::new(plant, IntegratorKind::Rk4, DT).map_err(dynamics)?;
    let n = s.nominal.nq();
    sim.set_state(&s.start, &vec![0.0; n]).map_err(dynamics)?;
    let mut reference =
        Reference::hold(&s.nominal, &s.start).map_err(|e| CliError::control("reference", e))?;
    let mut data = DynamicsData::new(&s.nominal);
    let (mut q, mut qd, mut tau) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let steps = (duration / DT).round() as usize;
    let mut counts = Vec::with_capacity(steps + 1);
    let c = s.coordinate;
    for k in 0..=steps {
        let t = k as f64 * DT;
        let (p, v, a) = profile.sample(t);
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
            .map_err(|e| CliError::control(format!("{name} controller"), e))?;
        if k < steps {
            sim.step(&tau).map_err(dynamics)?;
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

fn point_to_point(s: &Setup, name: &str, payload_g: f64) -> CliResult<MoveRow> {
    let cruise_time = (STROKE - CRUISE * RAMP * 1e3) / (CRUISE * 1e3);
    let profile = Profile::new(vec![
        (0.0, RAMP, 0.0, CRUISE),
        (RAMP + cruise_time, RAMP, CRUISE, 0.0),
    ]);
    let duration = 0.5;
    let counts = simulate(s, name, payload_g * 1e-3, &profile, duration)?;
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
    let reference: Vec<f64> = (0..counts.len())
        .map(|k| profile.sample(k as f64 * DT).0.floor())
        .collect();
    Ok(MoveRow {
        controller: name.into(),
        payload_g,
        position_error_pulses: (STROKE - end).abs(),
        overshoot_percent: ((peak - STROKE).max(0.0) / STROKE) * 100.0,
        settling_ms: settled,
        settling_increase_ms: None,
        speed_deviation_percent: deviation,
        error_trace: reference.iter().zip(&counts).map(|(r, c)| r - c).collect(),
    })
}

const LEVELS: [f64; 9] = [0.0, 50.0, 100.0, 150.0, 200.0, 150.0, 100.0, 50.0, 0.0];
const HOLD: f64 = 0.03;

fn speed_steps(s: &Setup, name: &str) -> CliResult<Vec<StepRow>> {
    let segments = LEVELS
        .windows(2)
        .enumerate()
        .map(|(i, w)| (HOLD * (i as f64 + 1.0), 0.0, w[0], w[1]))
        .collect::<Vec<_>>();
    let mut all = vec![(0.0, 0.0, 0.0, 0.0)];
    all.extend(segments);
    let profile = Profile::new(all);
    let duration = HOLD * LEVELS.len() as f64;
    let speeds = window_speeds(&simulate(s, name, 0.0, &profile, duration)?);
    let hold_ms = (HOLD * 1e3).round() as usize;
    Ok(LEVELS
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
                controller: name.into(),
                from,
                to,
                overshoot_percent: beyond / size * 100.0,
                settling_ms: (settled < window.len()).then_some(settled as f64 + 1.0),
            }
        })
        .collect())
}

fn constant_speed(s: &Setup, name: &str, target: f64) -> CliResult<SpeedRow> {
    let profile = Profile::new(vec![(0.0, RAMP, 0.0, target)]);
    let duration = RAMP + 0.06;
    let speeds = window_speeds(&simulate(s, name, 0.0, &profile, duration)?);
    let tail = &speeds[speeds.len().saturating_sub(40)..];
    let n = tail.len().max(1) as f64;
    let mean = tail.iter().sum::<f64>() / n;
    let var = tail.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    Ok(SpeedRow {
        controller: name.into(),
        target,
        mean_error: mean - target,
        std: var.sqrt(),
    })
}

/// Runs the experiment.
pub fn run(args: &TrackArgs, out: &mut dyn Write) -> CliResult<()> {
    let names: Vec<&str> = match args.controller.as_str() {
        "all" => CONTROLLERS.to_vec(),
        c if CONTROLLERS.contains(&c) => vec![c],
        other => {
            return Err(CliError::argument(
                "--controller",
                format!("`{other}` is not one of rbf-adaptive, pd, computed-torque, all"),
            ))
        }
    };
    if !(args.rotor_inertia.is_finite() && args.rotor_inertia > 0.0) {
        return Err(CliError::argument(
            "--rotor-inertia",
            format!("{} is not a finite inertia > 0 kg·m²", args.rotor_inertia),
        ));
    }
    let payloads = parse_list("--payload-g", &args.payload_g)?;
    if payloads.is_empty() {
        return Err(CliError::argument("--payload-g", "no payload given"));
    }
    for (i, &p) in payloads.iter().enumerate() {
        if !(p.is_finite() && (0.0..=1000.0).contains(&p)) {
            return Err(CliError::argument(
                "--payload-g",
                format!("entry {i} ({p}) is not a mass in [0, 1000] g"),
            ));
        }
    }
    let s = setup(args)?;
    let mut report = Report {
        model: s.nominal.name.clone(),
        finger: s.finger.clone(),
        assumptions: Assumptions {
            counts_per_rad: COUNTS_PER_RAD,
            rotor_inertia_kg_m2: args.rotor_inertia,
            reflected_armature_kg_m2: args.rotor_inertia * GEAR_RATIO * GEAR_RATIO,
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
    for name in &names {
        let mut base = None;
        for &p in &payloads {
            let mut row = point_to_point(&s, name, p)?;
            if p == 0.0 {
                base = row.settling_ms;
            }
            row.settling_increase_ms = match (row.settling_ms, base) {
                (Some(a), Some(b)) => Some(a - b),
                _ => None,
            };
            report.point_to_point.push(row);
        }
        report.speed_steps.extend(speed_steps(&s, name)?);
        for (target, _, _) in PAPER_CONSTANT {
            report
                .constant_speed
                .push(constant_speed(&s, name, target)?);
        }
    }
    if let Some(path) = &args.png {
        draw_png!(path, plot, &report)?;
    }
    if args.json {
        let text = serde_json::to_string_pretty(&report)
            .map_err(|e| CliError::argument("--json", e.to_string()))?;
        writeln!(out, "{text}")?;
        return Ok(());
    }
    print_tables(&report, out)
}

fn fmt_ms(v: Option<f64>) -> String {
    v.map_or("never".into(), |v| format!("{v:.1}"))
}

fn print_tables(r: &Report, out: &mut dyn Write) -> CliResult<()> {
    writeln!(
        out,
        "paper 002 finger tests on `{}` finger `{}` (encoder {:.0} counts/rad: {}; control {} kHz, ω = {} rad/s; rotor J_m = {:.3e} kg·m², J_m N² = {:.3e} kg·m²)",
        r.model,
        r.finger,
        COUNTS_PER_RAD,
        r.assumptions.encoder,
        1e-3 / DT,
        OMEGA,
        r.assumptions.rotor_inertia_kg_m2,
        r.assumptions.reflected_armature_kg_m2
    )?;
    writeln!(
        out,
        "\npoint-to-point move 0 -> 10000 pulses (cruise 100 pulses/ms), ours | paper"
    )?;
    writeln!(
        out,
        "{:<16} {:>7} | {:>9} {:>6} | {:>9} {:>6} | {:>8} {:>8} {:>6} | {:>9}",
        "controller",
        "load g",
        "err pulse",
        "paper",
        "speed dev%",
        "paper",
        "settle",
        "incr ms",
        "paper",
        "overshoot%"
    )?;
    for row in &r.point_to_point {
        let paper = PAPER_PAYLOAD.iter().find(|p| p.0 == row.payload_g);
        let cell = |f: fn(&(f64, f64, f64, f64)) -> f64| {
            paper.map_or("-".to_string(), |p| format!("{}", f(p)))
        };
        writeln!(
            out,
            "{:<16} {:>7} | {:>9.0} {:>6} | {:>10.2} {:>6} | {:>8} {:>8} {:>6} | {:>6.2} (<5)",
            row.controller,
            row.payload_g,
            row.position_error_pulses,
            cell(|p| p.2),
            row.speed_deviation_percent,
            cell(|p| p.1),
            fmt_ms(row.settling_ms),
            fmt_ms(row.settling_increase_ms),
            cell(|p| p.3),
            row.overshoot_percent
        )?;
    }
    writeln!(
        out,
        "\nspeed steps (pulses/ms), overshoot % of the step and settling ms (±5 % of the step); paper: up < 5 % ~10 ms, down < 3 % ~12 ms"
    )?;
    for row in &r.speed_steps {
        writeln!(
            out,
            "{:<16} {:>4} -> {:<4} overshoot {:>6.1} %  settling {:>6} ms",
            row.controller,
            row.from,
            row.to,
            row.overshoot_percent,
            fmt_ms(row.settling_ms)
        )?;
    }
    writeln!(
        out,
        "\nconstant speed (pulses/ms, 1 ms windows), ours | paper"
    )?;
    for row in &r.constant_speed {
        let paper = PAPER_CONSTANT.iter().find(|p| p.0 == row.target);
        writeln!(
            out,
            "{:<16} {:>4}: mean error {:>+6.2} std {:>5.2} | paper ±{} std {}",
            row.controller,
            row.target,
            row.mean_error,
            row.std,
            paper.map_or(0.0, |p| p.1),
            paper.map_or(0.0, |p| p.2)
        )?;
    }
    Ok(())
}

#[cfg(feature = "plot")]
fn plot(path: &std::path::Path, r: &Report) -> CliResult<()> {
    use plotters::prelude::*;
    crate::plot::register_fonts()?;
    let err = |e: String| CliError::Write {
        what: "track plot".into(),
        path: path.display().to_string(),
        source: e.into(),
    };
    let root = BitMapBackend::new(path, (1200, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let (lo, hi) = r
        .point_to_point
        .iter()
        .flat_map(|row| row.error_trace.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let (lo, hi) = if lo < hi { (lo, hi) } else { (-1.0, 1.0) };
    let duration = r
        .point_to_point
        .first()
        .map_or(0.5, |row| row.error_trace.len() as f64 * DT);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "10 000-pulse move: reference - position (pulses)",
            (crate::plot::FONT, 24),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..duration * 1e3, lo..hi)
        .map_err(|e| err(e.to_string()))?;
    chart
        .configure_mesh()
        .x_desc("time (ms)")
        .y_desc("error (pulses)")
        .draw()
        .map_err(|e| err(e.to_string()))?;
    for (i, row) in r.point_to_point.iter().enumerate() {
        let colour = Palette99::pick(i).to_rgba();
        chart
            .draw_series(LineSeries::new(
                row.error_trace
                    .iter()
                    .enumerate()
                    .step_by(10)
                    .map(|(k, v)| (k as f64 * DT * 1e3, *v)),
                colour,
            ))
            .map_err(|e| err(e.to_string()))?
            .label(format!("{} {} g", row.controller, row.payload_g))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(e.to_string()))?;
    root.present().map_err(|e| err(e.to_string()))?;
    Ok(())
}
