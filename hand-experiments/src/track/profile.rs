//! [`SpeedProfile`]: the commanded speed of the driven coordinate in the
//! finger tests, piecewise constant with minimum-jerk blends.

use hand_control::trajectory::MinimumJerk;
use hand_control::ControlError;

/// A speed profile of the driven coordinate (pulses, ms): piecewise
/// constant speeds joined by minimum-jerk blends
/// v = v₀ + (v₁ − v₀) S(u), S(u) = 10u³ − 15u⁴ + 6u⁵, u = τ/ramp
/// (`hand_control::trajectory::MinimumJerk` from v₀ to v₁; zero
/// acceleration at both ends), or by instantaneous steps (ramp 0). The
/// position is the exact integral of the speed.
#[derive(Debug, Clone)]
pub struct SpeedProfile {
    /// (start time s, ramp s, v₀, v₁) with speeds in pulses/ms.
    segments: Vec<(f64, f64, f64, f64)>,
    /// The blend of each segment with a ramp.
    blends: Vec<Option<MinimumJerk>>,
    /// Position (pulses) at each segment start.
    starts: Vec<f64>,
}

impl SpeedProfile {
    /// The profile of `segments` (start time s, ramp s, v₀, v₁ pulses/ms),
    /// in increasing start time; the last speed holds.
    pub fn new(segments: Vec<(f64, f64, f64, f64)>) -> Result<Self, ControlError> {
        let mut starts = vec![0.0];
        for w in segments.windows(2) {
            let (t0, ramp, v0, v1) = w[0];
            let p = starts.last().copied().unwrap_or(0.0);
            starts.push(p + Self::advance(w[1].0 - t0, ramp, v0, v1));
        }
        let blends = segments
            .iter()
            .map(|&(_, ramp, v0, v1)| {
                (ramp > 0.0)
                    .then(|| MinimumJerk::rest_to_rest(&[v0], &[v1], 0.0, ramp))
                    .transpose()
            })
            .collect::<Result<_, _>>()?;
        Ok(Self {
            segments,
            blends,
            starts,
        })
    }

    /// Pulses covered τ s after a segment start (speeds pulses/ms):
    /// ∫₀^τ v = v₀ τ + (v₁ − v₀) ramp (u⁴·5/2 − 3u⁵ + u⁶) during the blend.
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
    pub fn sample(&self, t: f64) -> Result<(f64, f64, f64), ControlError> {
        let i = self.segments.iter().rposition(|s| s.0 <= t).unwrap_or(0);
        let (t0, ramp, v0, v1) = self.segments[i];
        let tau = (t - t0).max(0.0);
        let p = self.starts[i] + Self::advance(tau, ramp, v0, v1);
        Ok(match &self.blends[i] {
            Some(blend) if tau < ramp => {
                let (mut speed, mut acceleration, mut jerk) = ([0.0], [0.0], [0.0]);
                blend.sample(tau, &mut speed, &mut acceleration, &mut jerk)?;
                (p, 1e3 * speed[0], 1e3 * acceleration[0])
            }
            _ => (p, 1e3 * v1, 0.0),
        })
    }
}
