//! The motor-unit pool of Fuglevand, Winter & Patla (1993), "Models of
//! recruitment and rate coding organization in motor-unit pools",
//! J. Neurophysiol. 70(6):2470–2488.
//!
//! Units are numbered i = 1 … n in the formulas (index i − 1 in the slices):
//!
//! * recruitment threshold excitation RTE_i = exp(a·i), a = ln(RR)/n, so
//!   RTE_1 = RR^{1/n} ≈ 1 and RTE_n = RR;
//! * peak twitch force P_i = exp(b·i), b = ln(RP)/n (P_n = RP);
//! * contraction time T_i = T_L·(1/P_i)^c, c = ln(RT)/ln(RP), so the
//!   strongest unit is the fastest, T_n = T_L/RT;
//! * peak firing rate PFR_i = PFR_1 − PFRD·RTE_i/RTE_n (eq. 5 of the paper);
//! * firing rate FR_i(E) = g_e·(E − RTE_i) + MFR for E ≥ RTE_i, capped at
//!   PFR_i, and 0 below threshold;
//! * maximal excitation E_max = RTE_n + (PFR_n − MFR)/g_e, the excitation at
//!   which the last unit reaches its peak rate;
//! * twitch f_i(t) = P_i·(t/T_i)·exp(1 − t/T_i), peak P_i at t = T_i, area
//!   ∫f_i = e·P_i·T_i;
//! * force–frequency gain ([`force_frequency_gain`]) of each twitch as a
//!   function of the normalised stimulus rate x = T_i/ISI.

use crate::error::Result;
use hand_check::invalid;

/// Parameters of the pool. Defaults are the values of Fuglevand et al.
/// (1993) listed in the field docs.
#[derive(Debug, Clone, PartialEq)]
pub struct PoolParams {
    /// Number of motor units n. Default 120.
    pub n_units: usize,
    /// Range of recruitment thresholds RR = RTE_n (RTE_1 = RR^{1/n}). Default 30.
    pub recruitment_range: f64,
    /// Range of peak twitch forces RP = P_n. Default 100.
    pub twitch_force_range: f64,
    /// Longest contraction time T_L in s. Default 0.090.
    pub longest_contraction_time_s: f64,
    /// Range of contraction times RT = T_L/T_n. Default 3.
    pub contraction_time_range: f64,
    /// Minimum firing rate MFR at recruitment, Hz. Default 8.
    pub min_firing_rate_hz: f64,
    /// Excitatory drive–firing rate gain g_e, Hz per excitation unit.
    /// Default 1.
    pub excitation_gain: f64,
    /// Peak firing rate PFR_1 of the first unit (before the RTE_1/RTE_n
    /// correction), Hz. Default 35.
    pub first_peak_rate_hz: f64,
    /// Difference PFRD between the first and last peak rates, Hz. Default
    /// 10 (PFR_n = 25 Hz).
    pub peak_rate_difference_hz: f64,
    /// Coefficient of variation of the inter-spike intervals. Default 0.2.
    pub isi_cv: f64,
}

impl Default for PoolParams {
    fn default() -> Self {
        Self {
            n_units: 120,
            recruitment_range: 30.0,
            twitch_force_range: 100.0,
            longest_contraction_time_s: 0.090,
            contraction_time_range: 3.0,
            min_firing_rate_hz: 8.0,
            excitation_gain: 1.0,
            first_peak_rate_hz: 35.0,
            peak_rate_difference_hz: 10.0,
            isi_cv: 0.2,
        }
    }
}

fn check_above(what: &str, v: f64, lower: f64) -> Result<()> {
    if v.is_finite() && v > lower {
        Ok(())
    } else {
        Err(invalid(what, format!("must be finite and > {lower}, got {v}")).into())
    }
}

impl PoolParams {
    /// Checks every parameter; the error names the offending one.
    pub fn validate(&self) -> Result<()> {
        if self.n_units < 2 {
            return Err(invalid(
                "motor-unit count n_units",
                format!("must be at least 2, got {}", self.n_units),
            )
            .into());
        }
        check_above("recruitment range RR", self.recruitment_range, 1.0)?;
        check_above("twitch force range RP", self.twitch_force_range, 1.0)?;
        check_above(
            "longest contraction time T_L",
            self.longest_contraction_time_s,
            0.0,
        )?;
        check_above(
            "contraction time range RT",
            self.contraction_time_range,
            1.0,
        )?;
        check_above("minimum firing rate MFR", self.min_firing_rate_hz, 0.0)?;
        check_above("excitation gain g_e", self.excitation_gain, 0.0)?;
        check_above("first peak firing rate PFR_1", self.first_peak_rate_hz, 0.0)?;
        if !(self.peak_rate_difference_hz.is_finite() && self.peak_rate_difference_hz >= 0.0) {
            return Err(invalid(
                "peak firing rate difference PFRD",
                format!(
                    "must be finite and ≥ 0, got {}",
                    self.peak_rate_difference_hz
                ),
            )
            .into());
        }
        if self.first_peak_rate_hz - self.peak_rate_difference_hz <= self.min_firing_rate_hz {
            return Err(invalid(
                "peak firing rate difference PFRD",
                format!(
                    "the last unit's peak rate PFR_1 − PFRD = {} Hz must exceed MFR = {} Hz",
                    self.first_peak_rate_hz - self.peak_rate_difference_hz,
                    self.min_firing_rate_hz
                ),
            )
            .into());
        }
        if !(self.isi_cv.is_finite() && (0.0..=0.3).contains(&self.isi_cv)) {
            return Err(invalid(
                "inter-spike interval CV isi_cv",
                format!(
                    "must lie in [0, 0.3] (intervals are truncated at ±3σ), got {}",
                    self.isi_cv
                ),
            )
            .into());
        }
        Ok(())
    }
}

/// Fuglevand's force–frequency gain of one twitch at normalised stimulus
/// rate x = T/ISI (contraction time over the interval since the previous
/// spike of the unit):
///
/// g(x) = 1 for x ≤ 0.4, g(x) = [S(x)/x] / [S(0.4)/0.4] for x > 0.4,
/// with the sigmoid S(x) = 1 − exp(−2x³).
///
/// At low rates twitches add linearly (g = 1). Above the knee the mean
/// force of the unit, ∝ x·g(x) = 0.4·S(x)/S(0.4), follows the sigmoid: it
/// is continuous at x = 0.4 and rises monotonically to its plateau
/// 0.4/S(0.4) ≈ 3.33 (in units of e·P), so the per-twitch gain exceeds 1
/// (fused twitches give extra force; g(1) ≈ 2.88) up to x ≈ 3.3 and falls
/// below 1 beyond.
pub fn force_frequency_gain(normalised_rate: f64) -> f64 {
    const X0: f64 = 0.4;
    if normalised_rate <= X0 {
        return 1.0;
    }
    let s = |x: f64| 1.0 - (-2.0 * x * x * x).exp();
    (s(normalised_rate) / normalised_rate) / (s(X0) / X0)
}

/// A pool built from [`PoolParams`]: the per-unit constants of the module
/// formulas, computed once.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorUnitPool {
    params: PoolParams,
    thresholds: Vec<f64>,
    peak_forces: Vec<f64>,
    contraction_times: Vec<f64>,
    peak_rates: Vec<f64>,
    max_excitation: f64,
}

impl MotorUnitPool {
    /// Builds the pool; errors name an invalid parameter.
    pub fn new(params: &PoolParams) -> Result<Self> {
        params.validate()?;
        let n = params.n_units;
        let a = params.recruitment_range.ln() / n as f64;
        let b = params.twitch_force_range.ln() / n as f64;
        let c = params.contraction_time_range.ln() / params.twitch_force_range.ln();
        let thresholds: Vec<f64> = (1..=n).map(|i| (a * i as f64).exp()).collect();
        let peak_forces: Vec<f64> = (1..=n).map(|i| (b * i as f64).exp()).collect();
        let contraction_times = peak_forces
            .iter()
            .map(|p| params.longest_contraction_time_s * p.powf(-c))
            .collect();
        let rte_n = thresholds[n - 1];
        let peak_rates: Vec<f64> = thresholds
            .iter()
            .map(|r| params.first_peak_rate_hz - params.peak_rate_difference_hz * r / rte_n)
            .collect();
        let max_excitation =
            rte_n + (peak_rates[n - 1] - params.min_firing_rate_hz) / params.excitation_gain;
        Ok(Self {
            params: params.clone(),
            thresholds,
            peak_forces,
            contraction_times,
            peak_rates,
            max_excitation,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &PoolParams {
        &self.params
    }

    /// Number of units n.
    pub fn n_units(&self) -> usize {
        self.thresholds.len()
    }

    /// Recruitment thresholds RTE_i (excitation units).
    pub fn thresholds(&self) -> &[f64] {
        &self.thresholds
    }

    /// Peak twitch forces P_i (pool force units, P_n = RP).
    pub fn peak_forces(&self) -> &[f64] {
        &self.peak_forces
    }

    /// Contraction times T_i in s.
    pub fn contraction_times(&self) -> &[f64] {
        &self.contraction_times
    }

    /// Peak firing rates PFR_i in Hz.
    pub fn peak_rates(&self) -> &[f64] {
        &self.peak_rates
    }

    /// E_max = RTE_n + (PFR_n − MFR)/g_e.
    pub fn max_excitation(&self) -> f64 {
        self.max_excitation
    }

    /// Firing rate of unit `i` (0-based) at excitation E:
    /// min(g_e·(E − RTE_i) + MFR, PFR_i) for E ≥ RTE_i, else 0.
    #[inline]
    pub fn firing_rate(&self, i: usize, excitation: f64) -> f64 {
        let rte = self.thresholds[i];
        if excitation < rte {
            return 0.0;
        }
        (self.params.excitation_gain * (excitation - rte) + self.params.min_firing_rate_hz)
            .min(self.peak_rates[i])
    }

    /// Twitch of unit `i` at time t ≥ 0 after its spike:
    /// f_i(t) = P_i·(t/T_i)·exp(1 − t/T_i).
    pub fn twitch(&self, i: usize, t: f64) -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        let tt = self.contraction_times[i];
        self.peak_forces[i] * t / tt * (1.0 - t / tt).exp()
    }

    /// Steady-state mean force of the pool at constant excitation E with
    /// regular firing: F̄(E) = Σ_i FR_i·g(T_i·FR_i)·e·P_i·T_i (rate × gain ×
    /// twitch area). Monotone non-decreasing in E.
    pub fn mean_force(&self, excitation: f64) -> f64 {
        (0..self.n_units())
            .map(|i| {
                let r = self.firing_rate(i, excitation);
                let t = self.contraction_times[i];
                r * force_frequency_gain(t * r) * std::f64::consts::E * self.peak_forces[i] * t
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gain_is_one_below_0_4_and_continuous_there() {
        assert_eq!(force_frequency_gain(0.0), 1.0);
        assert_eq!(force_frequency_gain(0.4), 1.0);
        assert!((force_frequency_gain(0.400_001) - 1.0).abs() < 1e-5);
        assert!(force_frequency_gain(1.0) > 1.0);
    }

    #[test]
    fn twitch_peaks_at_contraction_time() {
        let pool = MotorUnitPool::new(&PoolParams::default()).unwrap();
        for i in [0, 60, 119] {
            let t = pool.contraction_times()[i];
            assert!((pool.twitch(i, t) - pool.peak_forces()[i]).abs() < 1e-12);
            assert!(pool.twitch(i, 0.99 * t) < pool.peak_forces()[i]);
            assert!(pool.twitch(i, 1.01 * t) < pool.peak_forces()[i]);
        }
    }
}
