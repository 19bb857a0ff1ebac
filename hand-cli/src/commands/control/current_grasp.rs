//! `dexhand control current-grasp MODEL`: paper 003's current-feedback
//! grasp on the simulated finger: free closing at 9 V, contact from the
//! current jump, the force held through F(C) by a PI loop on the current,
//! release; contact time and angle (true vs ω(C)·T_d), held force vs F_d,
//! and the paper's figures beside ours.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_control::current_feedback::{
    calibrate_plant, no_load_table, run_grasp, CurrentFeedbackConfig, CurrentFeedbackGrasp,
    CurrentSensor, FingerPlantConfig, GraspPhase, GraspRun, GraspRunConfig, MotorFingerPlant,
};
use hand_dynamics::actuator::{
    CurrentCalibration, PUBLISHED_FORCE_LAW, PUBLISHED_SPEED_TABLE_CURRENT_MA,
    PUBLISHED_SPEED_TABLE_SPEED_DEG_S,
};
use nalgebra::Vector3;

use super::current_grasp_report::{
    CalibrationChoice, CurrentGraspReport, PaperFigures, PhaseTimes, SpeedRow,
};
use crate::commands::load_model;
use crate::error::{CliError, CliResult};

/// Arguments of `dexhand control current-grasp`.
#[derive(Debug, Args)]
pub struct CurrentGraspArgs {
    /// Hand model (built-in name or file); paper 003's hand is `modular_hand`.
    #[arg(default_value = "modular_hand")]
    pub model: String,
    /// The finger whose first joint closes.
    #[arg(long, default_value = "index")]
    pub finger: String,
    /// Desired grasp force F_d (N).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub force: f64,
    /// Object stiffness k (N/m); 2·10³ is foam-like.
    #[arg(long, default_value_t = 2e3, allow_hyphen_values = true)]
    pub stiffness: f64,
    /// Object damping c (N·s/m).
    #[arg(long, default_value_t = 20.0, allow_hyphen_values = true)]
    pub damping: f64,
    /// Fingertip arc length (mm) from the start posture to the object's surface.
    #[arg(long, default_value_t = 40.0, allow_hyphen_values = true)]
    pub object_distance: f64,
    /// Force and speed laws of the loop.
    #[arg(long, value_enum, default_value_t = CalibrationChoice::Plant)]
    pub calibration: CalibrationChoice,
    /// Run length (s).
    #[arg(long, default_value_t = 3.0, allow_hyphen_values = true)]
    pub duration: f64,
    /// When the release is commanded (s).
    #[arg(long, default_value_t = 2.5, allow_hyphen_values = true)]
    pub release_at: f64,
    /// Current sensor noise σ (mA); the readings are quantised to 5/1024 A.
    #[arg(long, default_value_t = 3.0, allow_hyphen_values = true)]
    pub noise: f64,
    /// Seed of the sensor noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Switch gravity off (the finger then runs at the calibration's no-load condition).
    #[arg(long)]
    pub no_gravity: bool,
    /// Print JSON instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Write a PNG of current, force and angle over time with the phases marked.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
}

fn argument(name: &str, value: f64, positive: bool) -> CliResult<()> {
    let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
    if ok {
        Ok(())
    } else {
        Err(CliError::argument(
            name,
            format!(
                "{value} is not a finite value {}",
                if positive { "> 0" } else { "≥ 0" }
            ),
        ))
    }
}

fn control(item: &str) -> impl Fn(hand_control::ControlError) -> CliError + '_ {
    move |source| CliError::Control {
        item: item.to_string(),
        source,
    }
}

/// Runs the experiment and prints the report.
pub fn run(args: &CurrentGraspArgs, out: &mut dyn Write) -> CliResult<()> {
    argument("--force", args.force, false)?;
    argument("--stiffness", args.stiffness, true)?;
    argument("--damping", args.damping, false)?;
    argument("--object-distance", args.object_distance, true)?;
    argument("--duration", args.duration, true)?;
    argument("--release-at", args.release_at, true)?;
    argument("--noise", args.noise, false)?;
    let mut model = load_model(&args.model)?;
    if args.no_gravity {
        model.set_gravity(Vector3::zeros())?;
    }
    let motor = MotorFingerPlant::modular_hand_motor();
    // The lever arm (independent of the drive angle with the other joints
    // held) turns the arc length into the drive travel.
    let probe_config = FingerPlantConfig {
        finger: args.finger.clone(),
        contact_angle: 1e-3,
        object_stiffness: args.stiffness,
        object_damping: args.damping,
        ..FingerPlantConfig::modular_hand()
    };
    let probe =
        MotorFingerPlant::new(model.clone(), motor, &probe_config).map_err(control("--finger"))?;
    let contact_angle = 1e-3 * args.object_distance / probe.lever_arm();
    let config = FingerPlantConfig {
        contact_angle,
        ..probe_config
    };
    let mut plant =
        MotorFingerPlant::new(model, motor, &config).map_err(control("--object-distance"))?;
    let fit = calibrate_plant(&plant, 12.0).map_err(control("calibration"))?;
    let calibration = match args.calibration {
        CalibrationChoice::Plant => fit.calibration.clone(),
        CalibrationChoice::Published => CurrentCalibration::published_modular_hand(),
    };
    let loop_config = CurrentFeedbackConfig::modular_hand(args.force);
    let mut grasp =
        CurrentFeedbackGrasp::new(loop_config, calibration).map_err(control("--force"))?;
    let mut sensor = CurrentSensor::new(1e-3 * args.noise, 5.0 / 1024.0, args.seed)
        .map_err(control("--noise"))?;
    let run_config = GraspRunConfig {
        duration: args.duration,
        control_period: 1e-3,
        release_time: Some(args.release_at),
    };
    let grasp_run = run_grasp(&mut plant, &mut grasp, &mut sensor, &run_config)
        .map_err(control("simulation"))?;
    let report = report(args, &plant, &grasp, &fit.calibration, &grasp_run);
    if let Some(path) = &args.png {
        draw_png!(
            path,
            super::current_grasp_plot::plot_run,
            &report_title(&report),
            &grasp_run,
            &report
        )?;
    }
    if args.json {
        crate::output::print_json(out, &report)?;
    } else {
        print_tables(out, &report)?;
    }
    Ok(())
}

fn phase_times(run: &GraspRun) -> PhaseTimes {
    let first = |phase: GraspPhase| {
        run.samples
            .iter()
            .find(|s| s.phase == phase)
            .map(|s| s.time)
    };
    PhaseTimes {
        contact: first(GraspPhase::Contact),
        holding: first(GraspPhase::Holding),
        releasing: first(GraspPhase::Releasing),
    }
}

fn report(
    args: &CurrentGraspArgs,
    plant: &MotorFingerPlant,
    grasp: &CurrentFeedbackGrasp,
    ours: &CurrentCalibration,
    run: &GraspRun,
) -> CurrentGraspReport {
    let phases = phase_times(run);
    let release = phases.releasing.unwrap_or(args.duration);
    let holding = phases.holding;
    let held_force = holding
        .filter(|h| release - 0.3 > *h)
        .and_then(|_| run.mean_force(release - 0.3, release).ok());
    let estimated_force = holding.and_then(|_| {
        run.samples
            .iter()
            .rev()
            .find(|s| s.time < release && s.phase == GraspPhase::Holding)
            .map(|_| {
                grasp
                    .calibration()
                    .force(grasp_current_before(run, release))
            })
    });
    let contact = run.contact;
    let true_angle = run.true_contact.map(|(_, a)| a);
    let angle_error = match (contact, true_angle) {
        (Some(c), Some(t)) => Some(c.estimated_angle / t - 1.0),
        _ => None,
    };
    let free: Vec<f64> = run
        .samples
        .iter()
        .filter(|s| s.phase == GraspPhase::Approaching && s.time > 0.05)
        .map(|s| s.measured_current)
        .collect();
    let free_current_ma = if free.is_empty() {
        0.0
    } else {
        1e3 * free.iter().sum::<f64>() / free.len() as f64
    };
    let law = ours
        .force_polynomial()
        .rescaled(1e-3, 1.0)
        .map(|p| p.coefficients().to_vec())
        .unwrap_or_default();
    let mut force_law_ma = [0.0; 4];
    for (k, c) in law.iter().take(4).enumerate() {
        force_law_ma[3 - k] = *c;
    }
    let coordinate = plant.model().coordinates()[plant.drive_coordinate()]
        .name
        .clone();
    CurrentGraspReport {
        model: plant.model().name.clone(),
        finger: args.finger.clone(),
        coordinate,
        calibration: args.calibration,
        target_force: args.force,
        target_current_ma: 1e3 * grasp.target_current(),
        stiffness: args.stiffness,
        damping: args.damping,
        object_distance_mm: args.object_distance,
        object_angle_deg: plant.contact_angle().to_degrees(),
        lever_arm_mm: 1e3 * plant.lever_arm(),
        true_contact_time: run.true_contact.map(|(t, _)| t),
        true_contact_angle_deg: true_angle.map(f64::to_degrees),
        detected_onset_time: contact.map(|c| c.onset_time),
        detected_time: contact.map(|c| c.detected_time),
        estimated_contact_angle_deg: contact.map(|c| c.estimated_angle.to_degrees()),
        angle_error,
        held_force,
        force_error: held_force.map(|f| (f - args.force) / args.force.max(1e-12)),
        estimated_force,
        free_current_ma,
        dead_zone_ma: 1e3 * ours.dead_zone(),
        force_law_ma,
        table_2: no_load_table(plant)
            .iter()
            .map(|&(v, i, w)| SpeedRow {
                voltage: v,
                current_ma: 1e3 * i,
                speed_deg_s: w.to_degrees(),
            })
            .collect(),
        phase_times: phases,
        paper: paper_figures(),
    }
}

/// Mean measured current over the last 0.3 s before `release` (A).
fn grasp_current_before(run: &GraspRun, release: f64) -> f64 {
    let window: Vec<f64> = run
        .samples
        .iter()
        .filter(|s| s.time >= release - 0.3 && s.time < release)
        .map(|s| s.measured_current)
        .collect();
    window.iter().sum::<f64>() / window.len().max(1) as f64
}

fn paper_figures() -> PaperFigures {
    PaperFigures {
        force_law_ma: PUBLISHED_FORCE_LAW,
        no_contact_below_ma: 120.0,
        initial_contact_ma: [121.0, 182.0],
        tightening_above_ma: 431.0,
        table_2: (0..6)
            .map(|k| {
                [
                    7.0 + k as f64,
                    PUBLISHED_SPEED_TABLE_CURRENT_MA[k],
                    PUBLISHED_SPEED_TABLE_SPEED_DEG_S[k],
                ]
            })
            .collect(),
        angle_claim: "θ = ω_s(C)·T_d \"enables precise motion control\" (no accuracy figure)",
    }
}

fn report_title(r: &CurrentGraspReport) -> String {
    format!(
        "current-feedback grasp: {} {}, F_d = {} N, k = {} N/m",
        r.model, r.finger, r.target_force, r.stiffness
    )
}

fn opt(value: Option<f64>, scale: f64, decimals: usize) -> String {
    value.map_or_else(|| "—".to_string(), |v| format!("{:.decimals$}", scale * v))
}

fn print_tables(out: &mut dyn Write, r: &CurrentGraspReport) -> CliResult<()> {
    writeln!(out, "{}", report_title(r))?;
    writeln!(
        out,
        "  driven coordinate {} (lever arm {:.1} mm); object c = {} N·s/m at {} mm of fingertip travel = {:.2}° of the joint",
        r.coordinate, r.lever_arm_mm, r.damping, r.object_distance_mm, r.object_angle_deg
    )?;
    writeln!(
        out,
        "  calibration of the loop: {}",
        match r.calibration {
            CalibrationChoice::Plant =>
                "plant (the paper's procedure repeated on the simulated finger)",
            CalibrationChoice::Published => "published (the paper's printed polynomials)",
        }
    )?;
    writeln!(out)?;
    writeln!(out, "contact                       true        loop")?;
    writeln!(
        out,
        "  time (s)                    {:<11} onset {}, confirmed {}",
        opt(r.true_contact_time, 1.0, 4),
        opt(r.detected_onset_time, 1.0, 4),
        opt(r.detected_time, 1.0, 4)
    )?;
    writeln!(
        out,
        "  angle (deg)                 {:<11} {} (ω(C)·T_d), error {} %",
        opt(r.true_contact_angle_deg, 1.0, 2),
        opt(r.estimated_contact_angle_deg, 1.0, 2),
        opt(r.angle_error, 100.0, 1)
    )?;
    writeln!(out, "  paper: {}", r.paper.angle_claim)?;
    writeln!(out)?;
    writeln!(out, "grasp force")?;
    writeln!(
        out,
        "  target F_d                  {} N  →  C* = F⁻¹(F_d) = {:.1} mA",
        r.target_force, r.target_current_ma
    )?;
    writeln!(
        out,
        "  held (mean of last 0.3 s)   {} N, error {} %",
        opt(r.held_force, 1.0, 4),
        opt(r.force_error, 100.0, 2)
    )?;
    writeln!(
        out,
        "  read from the current F(C)  {} N",
        opt(r.estimated_force, 1.0, 4)
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "force law F(C) (C in mA → N)          ours                      paper"
    )?;
    let poly = |c: &[f64; 4]| {
        format!(
            "{:+.3e} C³ {:+.3e} C² {:+.4} C {:+.3}",
            c[0], c[1], c[2], c[3]
        )
    };
    writeln!(out, "  ours   {}", poly(&r.force_law_ma))?;
    writeln!(out, "  paper  {}", poly(&r.paper.force_law_ma))?;
    writeln!(
        out,
        "  no contact below           {:>7.1} mA (dead zone)        {} mA",
        r.dead_zone_ma, r.paper.no_contact_below_ma
    )?;
    writeln!(
        out,
        "  free closing current       {:>7.1} mA (at 9 V)           (9 V row of Table 2: 242 mA)",
        r.free_current_ma
    )?;
    writeln!(
        out,
        "  initial contact            held at {:.1} mA             {}–{} mA",
        r.target_current_ma, r.paper.initial_contact_ma[0], r.paper.initial_contact_ma[1]
    )?;
    writeln!(
        out,
        "  tightening                 linear (DC motor at stall)    > {} mA",
        r.paper.tightening_above_ma
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "Table 2, no-load current and speed      ours               paper"
    )?;
    writeln!(out, "  V      mA      °/s        mA      °/s")?;
    for (row, paper) in r.table_2.iter().zip(&r.paper.table_2) {
        writeln!(
            out,
            "  {:<4}  {:>6.1}  {:>6.1}     {:>6.0}  {:>6.0}",
            row.voltage, row.current_ma, row.speed_deg_s, paper[1], paper[2]
        )?;
    }
    writeln!(out)?;
    writeln!(
        out,
        "phases: contact at {} s, holding at {} s, releasing at {} s",
        opt(r.phase_times.contact, 1.0, 3),
        opt(r.phase_times.holding, 1.0, 3),
        opt(r.phase_times.releasing, 1.0, 3)
    )?;
    Ok(())
}
