//! The motor-unit twitch f(t) = P·(t/T)·exp(1 − t/T) as an exact
//! two-pole recursion on the sample grid.
//!
//! Sampled at t = k·dt the twitch is h_k = P·(k·dt/T)·e·a^k = K·k·a^k,
//! a = exp(−dt/T), K = e·P·dt/T. Since
//! Z{k·a^k} = a z⁻¹/(1 − a z⁻¹)², the response to impulses u is
//!
//! y_n = 2a·y_{n−1} − a²·y_{n−2} + K·a·u_{n−1},
//!
//! which reproduces Σ_j u_j·f(t_n − t_j) exactly (up to rounding), at two
//! multiply-adds per unit and step, however many twitches overlap.

/// The recursion of one unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwitchFilter {
    decay: f64,
    input_gain: f64,
    state: [f64; 2],
    pending: f64,
}

impl TwitchFilter {
    /// The filter of a unit with peak twitch force `peak` and contraction
    /// time `contraction_time_s` on a grid of step `dt_s` (both > 0).
    pub fn new(peak: f64, contraction_time_s: f64, dt_s: f64) -> Self {
        let decay = (-dt_s / contraction_time_s).exp();
        Self {
            decay,
            input_gain: std::f64::consts::E * peak * dt_s / contraction_time_s * decay,
            state: [0.0; 2],
            pending: 0.0,
        }
    }

    /// Queues an impulse of weight `gain` at the current step (it shows
    /// from the next [`TwitchFilter::step`] on, as f(0) = 0).
    #[inline]
    pub fn spike(&mut self, gain: f64) {
        self.pending += gain;
    }

    /// Advances one step and returns the force y_n.
    #[inline]
    pub fn step(&mut self) -> f64 {
        let a = self.decay;
        let [y1, y2] = self.state;
        let y = 2.0 * a * y1 - a * a * y2 + self.input_gain * self.pending;
        self.state = [y, y1];
        self.pending = 0.0;
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn response_is_the_sum_of_sampled_twitches() {
        // per step n: y_n = step(), then the spikes of step n; so
        // y_n = Σ_{k<n} g_k·f((n − k)·dt)
        let (p, t, dt) = (37.0, 0.055, 0.001);
        let twitch = |s: f64| p * s / t * (1.0 - s / t).exp();
        let spikes = [(0usize, 1.0), (20, 0.7), (33, 0.5)];
        let mut f = TwitchFilter::new(p, t, dt);
        let mut worst: f64 = 0.0;
        let mut peak: f64 = 0.0;
        for n in 0..2000usize {
            let y = f.step();
            let expected: f64 = spikes
                .iter()
                .filter(|(k, _)| *k < n)
                .map(|(k, g)| g * twitch((n - k) as f64 * dt))
                .sum();
            worst = worst.max((y - expected).abs());
            peak = peak.max(y);
            for &(_, g) in spikes.iter().filter(|(k, _)| *k == n) {
                f.spike(g);
            }
        }
        assert!(worst < 1e-10 * p, "{worst}");
        // overlapping twitches sum above the single peak P
        assert!(peak > 1.2 * p, "{peak}");
    }
}
