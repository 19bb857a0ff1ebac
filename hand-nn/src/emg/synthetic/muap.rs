//! Motor-unit action potentials seen by surface electrodes around the
//! forearm.
//!
//! The forearm under the armband is a cylinder of radius R. A unit sits at
//! depth δ below the skin and angle φ; electrode c sits on the skin at angle
//! θ_c = 2πc/C. Their distance is
//!
//! d = √(R² + ρ² − 2Rρ·cos(θ_c − φ)), ρ = R − δ.
//!
//! The potential of unit i at electrode c is a first-order
//! Hermite–Rodriguez wave (biphasic; Lo Conte et al. 1994)
//!
//! v(t) = A_i·exp(−d/λ_a)·√(2e)·(s/w)·exp(−(s/w)²), s = t − 3w,
//!
//! peak A_i·exp(−d/λ_a) at s = w/√2, with width w = w₀ + k_w·d (distant
//! sources reach the skin low-pass filtered by the tissue, so they look wider
//! and weaker) and amplitude A_i = A_max·(P_i/RP)^γ growing with the unit's
//! size (its twitch force P_i, both ∝ the number of fibres). The wave starts
//! at the spike (it is causal) and lasts 6w.

use crate::error::{NnError, Result};
use hand_check::InputError;

/// Parameters of the volume conductor and of the MUAP shape.
#[derive(Debug, Clone, PartialEq)]
pub struct MuapParams {
    /// Forearm radius R under the electrodes, m. Default 0.04 (25 cm
    /// circumference, the Myo's mid-size fit).
    pub forearm_radius_m: f64,
    /// Amplitude decay length λ_a, m. Default 0.006 (surface EMG picks up
    /// units within ≈ 10–20 mm of the electrode).
    pub attenuation_length_m: f64,
    /// Width w₀ of a source at zero distance, s. Default 0.0012.
    pub base_width_s: f64,
    /// Width growth k_w with distance, s/m. Default 0.12 (0.12 ms per mm).
    pub width_per_m: f64,
    /// Peak amplitude A_max of the largest unit (P = RP) at zero distance,
    /// V. Default 3 mV (≈ 0.3 mV RMS on the armband at MVC, inside the
    /// 0.1–1 mV range of surface forearm EMG).
    pub max_amplitude_v: f64,
    /// Size exponent γ of A_i = A_max·(P_i/RP)^γ. Default 1 (amplitude and
    /// twitch force both proportional to the innervation number).
    pub amplitude_exponent: f64,
    /// Standard deviation of a unit's angle around its muscle's centre,
    /// rad. Default 0.3 (≈ 12 mm of skin arc).
    pub territory_spread_rad: f64,
}

impl Default for MuapParams {
    fn default() -> Self {
        Self {
            forearm_radius_m: 0.04,
            attenuation_length_m: 0.006,
            base_width_s: 0.0012,
            width_per_m: 0.12,
            max_amplitude_v: 3e-3,
            amplitude_exponent: 1.0,
            territory_spread_rad: 0.3,
        }
    }
}

impl MuapParams {
    /// Checks every parameter; the error names the offending one.
    pub fn validate(&self) -> Result<()> {
        let positive = [
            ("forearm radius", self.forearm_radius_m),
            ("MUAP attenuation length", self.attenuation_length_m),
            ("MUAP base width", self.base_width_s),
            ("MUAP peak amplitude", self.max_amplitude_v),
        ];
        for (what, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(NnError::Input(InputError::InvalidParameter {
                    what: what.into(),
                    reason: format!("must be finite and > 0, got {v}"),
                }));
            }
        }
        let non_negative = [
            ("MUAP width growth", self.width_per_m),
            ("MUAP amplitude exponent", self.amplitude_exponent),
            ("motor-unit territory spread", self.territory_spread_rad),
        ];
        for (what, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(NnError::Input(InputError::InvalidParameter {
                    what: what.into(),
                    reason: format!("must be finite and ≥ 0, got {v}"),
                }));
            }
        }
        Ok(())
    }

    /// Distance d between a unit at (depth, angle) and the electrode at
    /// `electrode_angle` (module formula).
    pub fn distance(&self, depth_m: f64, angle: f64, electrode_angle: f64) -> f64 {
        let r = self.forearm_radius_m;
        let rho = r - depth_m;
        (r * r + rho * rho - 2.0 * r * rho * (electrode_angle - angle).cos())
            .max(0.0)
            .sqrt()
    }

    /// Width w = w₀ + k_w·d of the wave at distance d.
    pub fn width(&self, distance_m: f64) -> f64 {
        self.base_width_s + self.width_per_m * distance_m
    }

    /// Peak amplitude A_max·(P/RP)^γ·exp(−d/λ_a) of a unit of twitch force
    /// `peak_force` (pool range `force_range` = RP) at distance d.
    pub fn amplitude(&self, peak_force: f64, force_range: f64, distance_m: f64) -> f64 {
        self.max_amplitude_v
            * (peak_force / force_range).powf(self.amplitude_exponent)
            * (-distance_m / self.attenuation_length_m).exp()
    }
}

/// The unit-peak first-order Hermite–Rodriguez wave delayed by 3w:
/// √(2e)·(s/w)·exp(−(s/w)²), s = t − 3w; its maximum is 1 at s = w/√2 and
/// its integral is 0.
#[inline]
pub fn hermite_rodriguez(t: f64, width_s: f64) -> f64 {
    let u = (t - 3.0 * width_s) / width_s;
    (2.0 * std::f64::consts::E).sqrt() * u * (-u * u).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wave_has_unit_peak_zero_area_and_closed_form_distance() {
        let w = 0.002;
        let peak = hermite_rodriguez(3.0 * w + w / 2f64.sqrt(), w);
        assert!((peak - 1.0).abs() < 1e-14);
        let dt = 1e-6;
        let area: f64 = (0..12_000)
            .map(|k| hermite_rodriguez(k as f64 * dt, w) * dt)
            .sum();
        assert!(area.abs() < 1e-7, "{area}");
        let p = MuapParams::default();
        // straight below the electrode the distance is the depth
        assert!((p.distance(0.01, 0.3, 0.3) - 0.01).abs() < 1e-15);
        // at the opposite side it is 2R − depth
        let d = p.distance(0.01, 0.0, std::f64::consts::PI);
        assert!((d - 0.07).abs() < 1e-12);
    }
}
