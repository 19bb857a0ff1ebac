//! Synthetic data-glove recordings of a grasp, for tests and experiments.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::layout::GloveSensorModel;
use crate::error::{check_non_negative, check_positive, invalid, Result};

/// The phases, tremor and noise of a synthetic grasp recording.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspTrace {
    /// Glove sample rate (Hz); paper 000 uses 30.
    pub sample_rate: f64,
    /// Open hand at rest before the grasp (s).
    pub open_time: f64,
    /// Closing, open → closed on a minimum-jerk profile (s).
    pub close_time: f64,
    /// Holding the grasp (s).
    pub hold_time: f64,
    /// Releasing, closed → open on a minimum-jerk profile (s).
    pub release_time: f64,
    /// Open hand at rest after the release (s).
    pub rest_time: f64,
    /// How far the grasp closes, from 0 (open) to 1 (the fist).
    pub closure: f64,
    /// Physiological tremor: one frequency per trace, drawn uniformly
    /// from this range (Hz).
    pub tremor_frequency: (f64, f64),
    /// Tremor amplitude of every sensor's joint angle (rad), with a random
    /// phase per sensor.
    pub tremor_amplitude: f64,
    /// Standard deviation of the Gaussian sensor noise (raw units).
    pub noise: f64,
    /// Seed of the ChaCha8 generator.
    pub seed: u64,
}

impl Default for GraspTrace {
    /// 30 Hz; 0.5 s open, 1 s closing, 1.5 s hold, 1 s release, 0.5 s open;
    /// closing to 90 % of the fist; 8–12 Hz tremor of 0.75°; noise 0.3 raw.
    fn default() -> Self {
        Self {
            sample_rate: 30.0,
            open_time: 0.5,
            close_time: 1.0,
            hold_time: 1.5,
            release_time: 1.0,
            rest_time: 0.5,
            closure: 0.9,
            tremor_frequency: (8.0, 12.0),
            tremor_amplitude: 0.75f64.to_radians(),
            noise: 0.3,
            seed: 0,
        }
    }
}

/// A recorded (synthetic) glove trace.
#[derive(Debug, Clone, PartialEq)]
pub struct GloveRecording {
    /// Sample times (s), from 0 at the sample rate.
    pub times: Vec<f64>,
    /// Raw readings, one per sample (one value per sensor).
    pub readings: Vec<Vec<f64>>,
    /// The closure c(t) ∈ [0, closure] of each sample (without tremor or
    /// noise): the human angles are θ_open + c (θ_fist − θ_open).
    pub closure: Vec<f64>,
    /// The tremor frequency drawn (Hz).
    pub tremor_frequency: f64,
}

impl GraspTrace {
    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.open_time + self.close_time + self.hold_time + self.release_time + self.rest_time
    }

    /// The closure c(t): 0, rising on 10 s³ − 15 s⁴ + 6 s⁵ to `closure`,
    /// held, falling back the same way, 0.
    pub fn closure_at(&self, t: f64) -> f64 {
        let blend = |s: f64| {
            let s = s.clamp(0.0, 1.0);
            s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
        };
        let closing = self.open_time;
        let holding = closing + self.close_time;
        let releasing = holding + self.hold_time;
        if t < holding {
            self.closure * blend((t - closing) / self.close_time)
        } else if t < releasing {
            self.closure
        } else {
            self.closure * (1.0 - blend((t - releasing) / self.release_time))
        }
    }

    /// Records the grasp with `glove`: at each sample the human angles
    /// θ_s(t) = θ_open,s + c(t)(θ_fist,s − θ_open,s) + A sin(2π f t + φ_s)
    /// pass through the sensor model x_s = offset_s + gain_s θ_s (the
    /// inverse of a calibration) and get Gaussian noise of σ = `noise` raw
    /// units. Errors name the parameter that is out of range.
    pub fn record(&self, glove: &GloveSensorModel) -> Result<GloveRecording> {
        check_positive("grasp trace sample rate", self.sample_rate)?;
        for (what, value) in [
            ("grasp trace open time", self.open_time),
            ("grasp trace hold time", self.hold_time),
            ("grasp trace rest time", self.rest_time),
            ("grasp trace tremor amplitude", self.tremor_amplitude),
            ("grasp trace noise", self.noise),
        ] {
            check_non_negative(what, value)?;
        }
        check_positive("grasp trace close time", self.close_time)?;
        check_positive("grasp trace release time", self.release_time)?;
        if !(0.0..=1.0).contains(&self.closure) {
            return Err(invalid(
                "grasp trace closure",
                format!("{} is not in [0, 1]", self.closure),
            )
            .into());
        }
        let (f_lo, f_hi) = self.tremor_frequency;
        if !(f_lo.is_finite() && f_hi.is_finite() && 0.0 < f_lo && f_lo <= f_hi) {
            return Err(invalid(
                "grasp trace tremor frequency",
                format!("({f_lo}, {f_hi}) is not a range 0 < low ≤ high"),
            )
            .into());
        }
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let frequency = if f_lo < f_hi {
            rng.random_range(f_lo..f_hi)
        } else {
            f_lo
        };
        let n_sensors = glove.sensor_count();
        let phases: Vec<f64> = (0..n_sensors)
            .map(|_| rng.random_range(0.0..std::f64::consts::TAU))
            .collect();
        let samples = (self.duration() * self.sample_rate).floor() as usize + 1;
        let mut recording = GloveRecording {
            times: Vec::with_capacity(samples),
            readings: Vec::with_capacity(samples),
            closure: Vec::with_capacity(samples),
            tremor_frequency: frequency,
        };
        let mut angles = vec![0.0; n_sensors];
        for k in 0..samples {
            let t = k as f64 / self.sample_rate;
            let c = self.closure_at(t);
            for (s, angle) in angles.iter_mut().enumerate() {
                let tremor = self.tremor_amplitude
                    * (std::f64::consts::TAU * frequency * t + phases[s]).sin();
                *angle = glove.open_angles[s]
                    + c * (glove.fist_angles[s] - glove.open_angles[s])
                    + tremor;
            }
            let mut reading = vec![0.0; n_sensors];
            glove.reading_into(&angles, &mut reading)?;
            for x in &mut reading {
                *x += self.noise * standard_normal(&mut rng);
            }
            recording.times.push(t);
            recording.readings.push(reading);
            recording.closure.push(c);
        }
        Ok(recording)
    }
}

/// One N(0, 1) draw by the Box–Muller transform.
fn standard_normal(rng: &mut impl Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}
