//! A Hall-effect current sensor read by an ADC (the paper's WCS2801 on an
//! Arduino): additive Gaussian noise, then quantisation, seeded.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use hand_check::check_non_negative;
use hand_control::Result;

/// Reading C_m = q · round((C + σ n) / q) of the true current C with
/// n ~ N(0, 1) (Box–Muller from a seeded ChaCha8 stream), noise σ (A) and
/// quantum q (A; 0: no quantisation).
///
/// The paper names the sensor (WCS2801) and the Arduino Mega2560 but not
/// the scale; [`CurrentSensor::wcs2801_like`] assumes a 1 V/A output read by
/// the 10-bit ADC over 5 V, q = 5/1024 A ≈ 4.9 mA, and σ = 3 mA.
///
/// ```
/// use hand_experiments::current_grasp::CurrentSensor;
/// let mut exact = CurrentSensor::new(0.0, 0.005, 1).unwrap();
/// assert!((exact.read(0.2437) - 0.245).abs() < 1e-12);
/// let mut noisy = CurrentSensor::wcs2801_like(7);
/// let mean: f64 = (0..4000).map(|_| noisy.read(0.3)).sum::<f64>() / 4000.0;
/// assert!((mean - 0.3).abs() < 5e-4);
/// ```
#[derive(Debug, Clone)]
pub struct CurrentSensor {
    noise: f64,
    quantum: f64,
    rng: ChaCha8Rng,
}

impl CurrentSensor {
    /// A sensor with noise σ ≥ 0 (A), quantum q ≥ 0 (A) and RNG `seed`.
    pub fn new(noise: f64, quantum: f64, seed: u64) -> Result<Self> {
        check_non_negative("current sensor noise", noise)?;
        check_non_negative("current sensor quantum", quantum)?;
        Ok(Self {
            noise,
            quantum,
            rng: ChaCha8Rng::seed_from_u64(seed),
        })
    }

    /// σ = 3 mA, q = 5/1024 A (see the type documentation).
    pub fn wcs2801_like(seed: u64) -> Self {
        Self {
            noise: 0.003,
            quantum: 5.0 / 1024.0,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// An exact sensor (no noise, no quantisation).
    pub fn ideal() -> Self {
        Self {
            noise: 0.0,
            quantum: 0.0,
            rng: ChaCha8Rng::seed_from_u64(0),
        }
    }

    /// One reading of the true current (A).
    pub fn read(&mut self, current: f64) -> f64 {
        let mut c = current;
        if self.noise > 0.0 {
            // Box–Muller: u₁ ∈ (0, 1] keeps the logarithm finite.
            let u1 = 1.0 - self.rng.random::<f64>();
            let u2 = self.rng.random::<f64>();
            let n = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
            c += self.noise * n;
        }
        if self.quantum > 0.0 {
            c = self.quantum * (c / self.quantum).round();
        }
        c
    }
}
