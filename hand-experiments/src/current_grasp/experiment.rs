//! [`run_current_grasp`]: the plant, its calibration, the loop and the
//! sensor from the configuration, the run, and its report.

use hand_control::current_feedback::{
    modular_hand_motor, CurrentFeedbackConfig, CurrentFeedbackGrasp, GraspPhase,
};
use hand_dynamics::actuator::CurrentCalibration;
use hand_kinematics::Model;
use nalgebra::Vector3;
use serde::Serialize;

use super::closed_loop::{run_current_feedback_grasp, CurrentGraspTiming, CurrentGraspTrace};
use super::plant::{FingerPlantConfig, MotorFingerPlant};
use super::plant_calibration::{calibrate_plant, no_load_table};
use super::published::published_calibration;
use super::sensor::CurrentSensor;
use super::{
    CalibrationChoice, CurrentGraspConfig, CurrentGraspReport, NoLoadSpeedRow, PaperFigures,
    PhaseTimes,
};
use crate::error::{ExperimentError, Result};

/// The hold window before the release over which the held force and the
/// current are averaged (s).
const HOLD_WINDOW: f64 = 0.3;

/// Free closing is averaged after this warm-up (s).
const WARM_UP: f64 = 0.05;

/// A run: its report and every control instant.
#[derive(Debug, Clone, Serialize)]
pub struct CurrentGraspRun {
    /// The report.
    pub report: CurrentGraspReport,
    /// The closed loop's samples and contact records.
    pub run: CurrentGraspTrace,
}

/// A finite `value` of field `input`, > 0 when `positive`, else ≥ 0.
fn check(input: &'static str, value: f64, positive: bool) -> Result<()> {
    let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
    if ok {
        Ok(())
    } else {
        Err(ExperimentError::input_error(
            input,
            format!(
                "{value} is not a finite value {}",
                if positive { "> 0" } else { "≥ 0" }
            ),
        ))
    }
}

/// Runs paper 003's current-feedback grasp on `model`'s finger
/// `config.finger` (module documentation) and reports it.
pub fn run_current_grasp(model: &Model, config: &CurrentGraspConfig) -> Result<CurrentGraspRun> {
    check("force", config.force, false)?;
    check("stiffness", config.stiffness, true)?;
    check("damping", config.damping, false)?;
    check("object_distance", config.object_distance_mm, true)?;
    check("duration", config.duration, true)?;
    check("release_at", config.release_at, true)?;
    check("noise", config.noise_ma, false)?;
    let mut model = model.clone();
    if !config.gravity {
        model
            .set_gravity(Vector3::zeros())
            .map_err(|source| ExperimentError::Kinematics {
                input: "gravity",
                source,
            })?;
    }
    let motor = modular_hand_motor();
    // The lever arm r (independent of the drive angle with the other
    // joints held) turns the arc length s into the drive travel s / r.
    let probe_config = FingerPlantConfig {
        finger: config.finger.clone(),
        contact_angle: 1e-3,
        object_stiffness: config.stiffness,
        object_damping: config.damping,
        ..FingerPlantConfig::modular_hand()
    };
    let probe = MotorFingerPlant::new(model.clone(), motor, &probe_config)
        .map_err(ExperimentError::control("finger"))?;
    let contact_angle = 1e-3 * config.object_distance_mm / probe.lever_arm();
    let plant_config = FingerPlantConfig {
        contact_angle,
        ..probe_config
    };
    let mut plant = MotorFingerPlant::new(model, motor, &plant_config)
        .map_err(ExperimentError::control("object_distance"))?;
    let fit = calibrate_plant(&plant, 12.0).map_err(ExperimentError::control("calibration"))?;
    let calibration = match config.calibration {
        CalibrationChoice::Plant => fit.calibration.clone(),
        CalibrationChoice::Published => published_calibration(),
    };
    let mut grasp = CurrentFeedbackGrasp::new(
        CurrentFeedbackConfig::modular_hand(config.force),
        calibration,
    )
    .map_err(ExperimentError::control("force"))?;
    let mut sensor = CurrentSensor::new(1e-3 * config.noise_ma, 5.0 / 1024.0, config.seed)
        .map_err(ExperimentError::control("noise"))?;
    let run_config = CurrentGraspTiming {
        duration: config.duration,
        control_period: 1e-3,
        release_time: Some(config.release_at),
    };
    let run = run_current_feedback_grasp(&mut plant, &mut grasp, &mut sensor, &run_config)
        .map_err(ExperimentError::control("simulation"))?;
    let report = report(config, &plant, &grasp, &fit.calibration, &run);
    Ok(CurrentGraspRun { report, run })
}

/// When the loop first entered Contact, Holding and Releasing.
fn phase_times(run: &CurrentGraspTrace) -> PhaseTimes {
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

/// Mean of `values` (0 when empty).
fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, count) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    sum / count.max(1) as f64
}

/// The report: contact time and angle (true vs ω(C)·T_d, error
/// θ̂ / θ − 1), the held force (mean over the last 0.3 s before the release;
/// error (F − F_d) / F_d) and the force the loop reads from its mean
/// current over that window, the free-closing current, our F(C) in mA and
/// our Table 2.
fn report(
    config: &CurrentGraspConfig,
    plant: &MotorFingerPlant,
    grasp: &CurrentFeedbackGrasp,
    ours: &CurrentCalibration,
    run: &CurrentGraspTrace,
) -> CurrentGraspReport {
    let phases = phase_times(run);
    let release = phases.releasing.unwrap_or(config.duration);
    let holding = phases.holding;
    let held_force = holding
        .filter(|h| release - HOLD_WINDOW > *h)
        .and_then(|_| run.mean_force(release - HOLD_WINDOW, release).ok());
    let hold_current = || {
        mean(
            run.samples
                .iter()
                .filter(|s| s.time >= release - HOLD_WINDOW && s.time < release)
                .map(|s| s.measured_current),
        )
    };
    let estimated_force = holding.and_then(|_| {
        run.samples
            .iter()
            .rev()
            .find(|s| s.time < release && s.phase == GraspPhase::Holding)
            .map(|_| grasp.calibration().force(hold_current()))
    });
    let contact = run.contact;
    let true_angle = run.true_contact.map(|(_, a)| a);
    let angle_error = match (contact, true_angle) {
        (Some(c), Some(t)) => Some(c.estimated_angle / t - 1.0),
        _ => None,
    };
    let free_current_ma = 1e3
        * mean(
            run.samples
                .iter()
                .filter(|s| s.phase == GraspPhase::Approaching && s.time > WARM_UP)
                .map(|s| s.measured_current),
        );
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
        finger: config.finger.clone(),
        coordinate,
        calibration: config.calibration,
        target_force: config.force,
        target_current_ma: 1e3 * grasp.target_current(),
        stiffness: config.stiffness,
        damping: config.damping,
        object_distance_mm: config.object_distance_mm,
        object_angle_deg: plant.contact_angle().to_degrees(),
        lever_arm_mm: 1e3 * plant.lever_arm(),
        true_contact_time: run.true_contact.map(|(t, _)| t),
        true_contact_angle_deg: true_angle.map(f64::to_degrees),
        detected_onset_time: contact.map(|c| c.onset_time),
        detected_time: contact.map(|c| c.detected_time),
        estimated_contact_angle_deg: contact.map(|c| c.estimated_angle.to_degrees()),
        angle_error,
        held_force,
        force_error: held_force.map(|f| (f - config.force) / config.force.max(1e-12)),
        estimated_force,
        free_current_ma,
        dead_zone_ma: 1e3 * ours.dead_zone(),
        force_law_ma,
        table_2: no_load_table(plant)
            .iter()
            .map(|&(v, i, w)| NoLoadSpeedRow {
                voltage: v,
                current_ma: 1e3 * i,
                speed_deg_s: w.to_degrees(),
            })
            .collect(),
        phase_times: phases,
        paper: PaperFigures::paper_003(),
    }
}
