//! Glove samples at 30 Hz turned into a continuous 1 kHz joint reference.

use super::debounce::Debounce;
use super::map::{GloveMap, MapReport};
use crate::error::{check_len, check_positive, invalid, Result};

/// What one glove sample did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SampleReport {
    /// Coordinates clamped into their joint limits by the map.
    pub map: MapReport,
    /// Coordinates whose debounced target changed.
    pub changed: usize,
}

/// The data-glove pipeline of paper 000 for a fast control loop: each
/// glove sample (30 Hz) is mapped ([`GloveMap`]), debounced
/// ([`Debounce`]) and becomes the new target; between samples the
/// reference moves linearly from where it was when the sample arrived to
/// that target over one glove period P, then holds:
///
/// q_d(t) = q_prev + α (q_target − q_prev),  α = clamp((t − t_k)/P, 0, 1),
/// q̇_d(t) = (q_target − q_prev)/P for 0 ≤ t − t_k < P, else 0,
///
/// with t_k the arrival time of the last sample and q_prev = q_d(t_k)
/// evaluated before the sample, so q_d is continuous even when samples
/// arrive early or late. Linear interpolation (rather than a minimum-jerk
/// blend per period) keeps q̇_d at the glove's mean rate during a steady
/// motion instead of pulsing to zero every period; the price is one period
/// of lag (33 ms at 30 Hz) and a q̇_d that steps at sample times.
///
/// ```
/// use hand_control::glove::{GloveMap, GloveSensorModel, GloveStream};
/// use hand_kinematics::builtin;
///
/// let model = builtin::seed_hand()?;
/// let map = GloveMap::seed_hand_glove22(&model)?;
/// let mut stream = GloveStream::new(map, 5f64.to_radians(), 30.0)?;
/// let glove = GloveSensorModel::generic22();
/// stream.update(0.0, &glove.open_reading())?;
/// stream.update(1.0 / 30.0, &glove.fist_reading())?;
/// let (mut q_d, mut qd_d) = (vec![0.0; 20], vec![0.0; 20]);
/// stream.reference(1.0 / 30.0 + 0.5 / 30.0, &mut q_d, &mut qd_d)?; // half-way
/// assert!((q_d[5] - 0.75).abs() < 1e-9); // index_j2 between 0.05 and 1.45
/// assert!((qd_d[5] - 1.4 * 30.0).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct GloveStream {
    map: GloveMap,
    debounce: Debounce,
    period: f64,
    mapped: Vec<f64>,
    previous: Vec<f64>,
    target: Vec<f64>,
    last_time: Option<f64>,
}

impl GloveStream {
    /// A stream through `map` with a debounce `threshold` (rad, ≥ 0, e.g.
    /// [`Debounce::DEFAULT_THRESHOLD`]) for a glove sampled at
    /// `sample_rate` Hz (> 0).
    pub fn new(map: GloveMap, threshold: f64, sample_rate: f64) -> Result<Self> {
        check_positive("glove sample rate", sample_rate)?;
        let n = map.coordinate_count();
        let debounce = Debounce::new(n, threshold)?;
        Ok(Self {
            map,
            debounce,
            period: 1.0 / sample_rate,
            mapped: vec![0.0; n],
            previous: vec![0.0; n],
            target: vec![0.0; n],
            last_time: None,
        })
    }

    /// A glove `reading` (raw, one value per sensor) arrived at time `t`
    /// (s, after the previous sample). Does not allocate.
    pub fn update(&mut self, t: f64, reading: &[f64]) -> Result<SampleReport> {
        if !t.is_finite() {
            return Err(invalid("glove sample time", format!("{t} is not finite")).into());
        }
        if let Some(last) = self.last_time {
            if t <= last {
                return Err(invalid(
                    "glove sample time",
                    format!("{t} is not after the previous sample at {last}"),
                )
                .into());
            }
        }
        let map = self.map.map(reading, &mut self.mapped)?;
        let changed = self.debounce.apply(&self.mapped)?;
        match self.last_time {
            None => self.previous.copy_from_slice(self.debounce.accepted()),
            Some(_) => {
                let alpha = self.progress(t);
                for (p, &q) in self.previous.iter_mut().zip(&self.target) {
                    *p += alpha * (q - *p);
                }
            }
        }
        self.target.copy_from_slice(self.debounce.accepted());
        self.last_time = Some(t);
        Ok(SampleReport { map, changed })
    }

    /// The joint reference q_d(t) and its velocity q̇_d(t) into the caller's
    /// buffers (length nq), without allocating; an error before the first
    /// sample.
    pub fn reference(&self, t: f64, q_d: &mut [f64], qd_d: &mut [f64]) -> Result<()> {
        check_len("glove reference q_d", self.target.len(), q_d.len())?;
        check_len("glove reference qd_d", self.target.len(), qd_d.len())?;
        if t.is_nan() {
            return Err(invalid("glove reference time", "NaN is not a time").into());
        }
        let Some(last) = self.last_time else {
            return Err(invalid("glove reference", "no glove sample has arrived yet").into());
        };
        let alpha = self.progress(t);
        let moving = t >= last && alpha < 1.0;
        for j in 0..q_d.len() {
            let step = self.target[j] - self.previous[j];
            q_d[j] = self.previous[j] + alpha * step;
            qd_d[j] = if moving { step / self.period } else { 0.0 };
        }
        Ok(())
    }

    /// α = clamp((t − t_k)/P, 0, 1) (0 before any sample).
    fn progress(&self, t: f64) -> f64 {
        self.last_time
            .map_or(0.0, |last| ((t - last) / self.period).clamp(0.0, 1.0))
    }

    /// The debounced target of the last sample (what q_d moves to).
    pub fn target(&self) -> &[f64] {
        &self.target
    }

    /// The glove period P = 1 / sample rate (s).
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The map the stream applies.
    pub fn map(&self) -> &GloveMap {
        &self.map
    }
}
