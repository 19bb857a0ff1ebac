//! The closed loop of the experiment: the sensor reads the plant's current,
//! the grasp loop answers with a voltage held over the control period, the
//! plant steps; one sample is recorded per control period.

use hand_check::{check_positive, invalid};
use hand_control::current_feedback::{ContactRecord, CurrentFeedbackGrasp, GraspPhase};
use hand_control::Result;
use serde::{Deserialize, Serialize};

use super::plant::MotorFingerPlant;
use super::sensor::CurrentSensor;

/// Timing of a run of [`run_current_feedback_grasp`]: start from
/// `Default` and set the fields.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct CurrentGraspTiming {
    /// Length of the run (s, > 0).
    pub duration: f64,
    /// Control (sampling) period (s, ≥ the plant step; rounded to a whole
    /// number of plant steps).
    pub control_period: f64,
    /// When the release is commanded (s); `None`: never.
    pub release_time: Option<f64>,
}

impl Default for CurrentGraspTiming {
    /// 3 s at 1 kHz, release at 2.5 s.
    fn default() -> Self {
        Self {
            duration: 3.0,
            control_period: 1e-3,
            release_time: Some(2.5),
        }
    }
}

/// One control instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CurrentGraspSample {
    /// Time (s).
    pub time: f64,
    /// True armature current (A).
    pub current: f64,
    /// The sensor's reading (A), what the loop saw.
    pub measured_current: f64,
    /// The loop's voltage, held until the next sample (V).
    pub voltage: f64,
    /// True object force (N).
    pub force: f64,
    /// True drive-joint travel (rad).
    pub angle: f64,
    /// The loop's angle estimate θ̂ (rad).
    pub estimated_angle: f64,
    /// The loop's phase after the sample.
    pub phase: GraspPhase,
}

/// A recorded run of [`run_current_feedback_grasp`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurrentGraspTrace {
    /// One sample per control period.
    pub samples: Vec<CurrentGraspSample>,
    /// (time, drive travel) when the fingertip first entered the object.
    pub true_contact: Option<(f64, f64)>,
    /// What the loop recorded at contact.
    pub contact: Option<ContactRecord>,
}

impl CurrentGraspTrace {
    /// Mean true force over the samples with t ∈ [t₀, t₁) (N); errors when
    /// the window holds no sample.
    pub fn mean_force(&self, from: f64, to: f64) -> Result<f64> {
        let (sum, n) = self
            .samples
            .iter()
            .filter(|s| s.time >= from && s.time < to)
            .fold((0.0, 0usize), |(sum, n), s| (sum + s.force, n + 1));
        if n == 0 {
            return Err(
                invalid("force window", format!("[{from}, {to}) s holds no sample")).into(),
            );
        }
        Ok(sum / n as f64)
    }
}

/// Runs the current-feedback loop `control` on `plant` from its present
/// state: every control period the sensor reads the plant's current, the
/// loop answers a voltage held until the next sample, and the plant steps.
/// Errors name a bad duration or period, or the plant's or loop's refusal.
pub fn run_current_feedback_grasp(
    plant: &mut MotorFingerPlant,
    control: &mut CurrentFeedbackGrasp,
    sensor: &mut CurrentSensor,
    config: &CurrentGraspTiming,
) -> Result<CurrentGraspTrace> {
    check_positive("run duration", config.duration)?;
    check_positive("control period", config.control_period)?;
    let dt = plant.dt();
    let per_sample = (config.control_period / dt).round().max(1.0) as usize;
    let steps = (config.duration / dt).round() as usize;
    let mut samples = Vec::with_capacity(steps / per_sample + 1);
    let t0 = plant.time();
    let mut voltage = 0.0;
    for k in 0..steps {
        if k % per_sample == 0 {
            let t = plant.time();
            if let Some(release) = config.release_time {
                if t - t0 >= release && control.phase() != GraspPhase::Releasing {
                    control.release();
                }
            }
            let measured = sensor.read(plant.current());
            voltage = control.update(t, measured)?;
            samples.push(CurrentGraspSample {
                time: t,
                current: plant.current(),
                measured_current: measured,
                voltage,
                force: plant.force(),
                angle: plant.drive_angle(),
                estimated_angle: control.estimated_angle(),
                phase: control.phase(),
            });
        }
        plant.step(voltage)?;
    }
    Ok(CurrentGraspTrace {
        samples,
        true_contact: plant.first_contact(),
        contact: control.contact().copied(),
    })
}
