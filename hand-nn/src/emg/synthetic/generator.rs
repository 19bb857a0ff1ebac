//! The generator: motor-unit pools of the four muscles driven by a force
//! controller, their twitches summed into the thumb fingertip force and
//! their action potentials into the armband's EMG.
//!
//! Per simulation step n (dt = 1/fs_sim):
//!
//! 1. excitation e_n ∈ [0, 1] (fraction of E_max) of the force muscle (FPL):
//!    closed loop, e = F̄⁻¹(F*(t)/F_MVC) + u with the integral correction
//!    u̇ = k_i·(F*(t) − F(t − dt))/F_MVC (clamped with anti-windup), where
//!    F̄ is the pool's steady-state force curve ([`MotorUnitPool::mean_force`])
//!    and F the measured (delayed) fingertip force; or open loop, e given.
//!    Muscle m receives E_m = min(w_m·e, 1)·E_max, w = [`Grasp::synergy`];
//! 2. every unit with E_m ≥ RTE_i fires when its next spike time is reached
//!    (at once on recruitment); the next interval is
//!    ISI = (1 + cv·z)/FR_i(E_m), z ~ N(0, 1) truncated at ±3;
//! 3. a spike of an FPL unit adds g(T_i/ISI_prev)·f_i(t − t_spike) to the
//!    muscle force, run exactly as the 2-pole recursion of the sampled
//!    twitch ([`super::twitch::TwitchFilter`]);
//! 4. a spike of any unit adds its MUAP template (precomputed per unit and
//!    channel, [`super::muap`]) to every channel;
//! 5. fingertip force F(t) = (F_MVC/F̄(E_max))·F_muscle(t − EMD).
//!
//! Afterwards EMG, force, target and excitation are decimated by
//! [`super::decimation::decimate`] when fs_out < fs_sim; then white Gaussian
//! noise of standard deviation RMS_c/10^{SNR/20} is added to each EMG
//! channel c (RMS_c of that channel's clean output), and white noise of
//! σ_F to the force.
//!
//! Random streams: ChaCha8 seeded with `seed`; stream 0 for the unit
//! geometry, stream 1 for the measurement noise, stream 2 + m for the spike
//! trains of muscle m. So the noise level does not change the spikes, and
//! the FPL spikes (hence the force) for a given excitation do not depend on
//! the grasp's synergy. Same seed, same bits.

use hand_check::invalid;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::decimation::decimate;
use super::grasp::Grasp;
use super::motor_unit_pool::{force_frequency_gain, MotorUnitPool, PoolParams};
use super::muap::{hermite_rodriguez, MuapParams};
use super::muscles::{FORCE_MUSCLE, MUSCLES, N_MUSCLES};
use super::normal::standard_normal;
use super::profile::TaskProfile;
use super::twitch::TwitchFilter;
use crate::emg::pipeline::EmgConfig;
use crate::emg::recording::Recording;
use crate::error::{check_finite, Result};

/// Everything the generator needs besides the grasp and the seed: start
/// from `Default` and set the fields.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SyntheticConfig {
    /// Motor-unit pool of each muscle (all four share it).
    pub pool: PoolParams,
    /// Volume conductor and MUAP shape.
    pub muap: MuapParams,
    /// Number of electrodes C, evenly spaced around the forearm (electrode c
    /// at angle 2πc/C). Default 8 (Myo armband).
    pub n_channels: usize,
    /// Simulation rate fs_sim, Hz, at least 200. Default 1000 (the study's
    /// EMG rate; MUAPs of 1.2–10 ms width need ≳ 1 kHz to be resolved, so
    /// lower output rates should come from decimation).
    pub simulation_rate_hz: f64,
    /// Output rate fs_out, Hz: fs_sim divided by a whole factor. Default
    /// 1000; 200 gives the Myo's rate through the anti-alias filter.
    pub output_rate_hz: f64,
    /// Duration, s. Default 30.
    pub duration_s: f64,
    /// Target force profile. Default [`TaskProfile::default`].
    pub profile: TaskProfile,
    /// Thumb fingertip force at maximal excitation F_MVC, N. Default 40
    /// (adult tip-pinch strength is ≈ 35–60 N).
    pub mvc_force_n: f64,
    /// Electromechanical delay EMD between the motor units' twitches and the
    /// fingertip force, s. Default 0.04 (reported 30–100 ms).
    pub electromechanical_delay_s: f64,
    /// Integral gain k_i of the force controller, 1/s. Default 2.
    pub feedback_gain_per_s: f64,
    /// EMG signal-to-noise ratio, dB; `None` for noiseless EMG. Default 20.
    pub snr_db: Option<f64>,
    /// Standard deviation σ_F of the force sensor noise, N. Default 0.02.
    pub force_noise_n: f64,
}

impl Default for SyntheticConfig {
    fn default() -> Self {
        Self {
            pool: PoolParams::default(),
            muap: MuapParams::default(),
            n_channels: 8,
            simulation_rate_hz: 1000.0,
            output_rate_hz: 1000.0,
            duration_s: 30.0,
            profile: TaskProfile::default(),
            mvc_force_n: 40.0,
            electromechanical_delay_s: 0.04,
            feedback_gain_per_s: 2.0,
            snr_db: Some(20.0),
            force_noise_n: 0.02,
        }
    }
}

impl SyntheticConfig {
    /// The Myo-like setting: simulated at 1 kHz, output at 200 Hz.
    pub fn myo_200hz() -> Self {
        Self {
            output_rate_hz: 200.0,
            ..Self::default()
        }
    }

    /// Decimation factor fs_sim/fs_out (checked to be a whole number ≥ 1).
    pub fn decimation(&self) -> Result<usize> {
        let ratio = self.simulation_rate_hz / self.output_rate_hz;
        let factor = ratio.round();
        if !(self.output_rate_hz.is_finite() && self.output_rate_hz > 0.0)
            || factor < 1.0
            || (ratio - factor).abs() > 1e-9 * ratio
        {
            return Err(invalid(
                "output rate",
                format!(
                    "must divide the simulation rate {} Hz by a whole factor ≥ 1, got {} Hz",
                    self.simulation_rate_hz, self.output_rate_hz
                ),
            )
            .into());
        }
        Ok(factor as usize)
    }

    /// Checks every parameter; the error names the offending one.
    pub fn validate(&self) -> Result<()> {
        self.pool.validate()?;
        self.muap.validate()?;
        self.profile.validate()?;
        if self.n_channels == 0 {
            return Err(invalid("EMG channel count", "must be at least 1").into());
        }
        let fs = self.simulation_rate_hz;
        if !(fs.is_finite() && fs >= 200.0) {
            return Err(invalid(
                "simulation rate",
                format!("must be finite and ≥ 200 Hz, got {fs}"),
            )
            .into());
        }
        self.decimation()?;
        if !(self.duration_s.is_finite() && self.duration_s * fs >= 1.0) {
            return Err(invalid(
                "duration",
                format!(
                    "must be finite and last at least one sample, got {} s",
                    self.duration_s
                ),
            )
            .into());
        }
        if !(self.mvc_force_n.is_finite() && self.mvc_force_n > 0.0) {
            return Err(invalid(
                "MVC force",
                format!("must be finite and > 0 N, got {}", self.mvc_force_n),
            )
            .into());
        }
        let emd = self.electromechanical_delay_s;
        if !(emd.is_finite() && emd >= 0.0 && emd < self.duration_s) {
            return Err(invalid(
                "electromechanical delay",
                format!("must be finite, ≥ 0 s and shorter than the duration, got {emd} s"),
            )
            .into());
        }
        if !(self.feedback_gain_per_s.is_finite() && self.feedback_gain_per_s >= 0.0) {
            return Err(invalid(
                "feedback gain",
                format!(
                    "must be finite and ≥ 0 /s, got {}",
                    self.feedback_gain_per_s
                ),
            )
            .into());
        }
        if let Some(snr) = self.snr_db {
            if !snr.is_finite() {
                return Err(invalid("SNR", format!("must be finite dB, got {snr}")).into());
            }
        }
        if !(self.force_noise_n.is_finite() && self.force_noise_n >= 0.0) {
            return Err(invalid(
                "force noise",
                format!("must be finite and ≥ 0 N, got {}", self.force_noise_n),
            )
            .into());
        }
        Ok(())
    }

    /// Number of simulation steps round(duration·fs_sim).
    fn n_steps(&self) -> usize {
        (self.duration_s * self.simulation_rate_hz).round() as usize
    }
}

/// A generated recording: EMG and thumb fingertip force on one clock.
///
/// The force trails the EMG by the electromechanical delay plus the twitch
/// rise (contraction times 30–90 ms): with the pipeline's 5 Hz envelope the
/// envelope–force cross-correlation peaks 0.08–0.1 s + EMD later (0.12–0.14 s
/// at the default 40 ms).
#[derive(Debug, Clone, PartialEq)]
pub struct SyntheticRecording {
    /// Surface EMG, N samples × C channels, V.
    pub emg: DMatrix<f64>,
    /// Thumb fingertip force, N samples, N (with sensor noise).
    pub force: DVector<f64>,
    /// Target force F*(t) of the profile, N (zero in open loop).
    pub target_force: DVector<f64>,
    /// Excitation e(t) of the force muscle (FPL), fraction of E_max.
    pub excitation: DVector<f64>,
    /// Sample rate of all the signals, Hz.
    pub sample_rate_hz: f64,
    /// The grasp.
    pub grasp: Grasp,
    /// The seed.
    pub seed: u64,
    /// Standard deviation of the noise added to each EMG channel, V.
    pub emg_noise_std_v: Vec<f64>,
}

impl From<SyntheticRecording> for Recording {
    /// The generated session as a [`Recording`] named `synthetic <grasp>
    /// seed <seed>`: its EMG and force at its rate, every force sample
    /// measured, none dropped; `emg_updates` counts the rows whose EMG
    /// differs from the previous row's.
    fn from(r: SyntheticRecording) -> Self {
        let n = r.n_samples();
        let emg_updates = (1..r.emg.nrows())
            .filter(|&t| r.emg.row(t) != r.emg.row(t - 1))
            .count();
        Recording {
            name: format!("synthetic {} seed {}", r.grasp.name(), r.seed),
            sample_rate_hz: r.sample_rate_hz,
            emg: r.emg,
            force: r.force,
            force_valid: vec![true; n],
            dropped: Vec::new(),
            emg_updates,
        }
    }
}

impl SyntheticRecording {
    /// Number of samples N.
    pub fn n_samples(&self) -> usize {
        self.force.len()
    }

    /// Duration N/fs, s.
    pub fn duration_s(&self) -> f64 {
        self.n_samples() as f64 / self.sample_rate_hz
    }

    /// Settings of the EMG pipeline for this recording: band
    /// [min(20, fs/10), min(450, 0.45 fs)] Hz (20–450 Hz at 1 kHz, 10–90 Hz at
    /// 200 Hz, as [`EmgConfig::surface_1khz`] and [`EmgConfig::myo_200hz`]),
    /// no notch (there is no mains hum here), 5 Hz envelope, windows of
    /// 200 ms every 50 ms, zero-crossing threshold twice the mean noise
    /// standard deviation (10 nV without noise).
    pub fn emg_config(&self) -> EmgConfig {
        let fs = self.sample_rate_hz;
        let noise = if self.emg_noise_std_v.is_empty() {
            0.0
        } else {
            self.emg_noise_std_v.iter().sum::<f64>() / self.emg_noise_std_v.len() as f64
        };
        EmgConfig {
            sample_rate_hz: fs,
            band_hz: Some(((0.1 * fs).min(20.0), (0.45 * fs).min(450.0))),
            notch_hz: None,
            notch_q: 10.0,
            envelope_cutoff_hz: 5.0,
            window: ((0.2 * fs).round() as usize).max(2),
            hop: ((0.05 * fs).round() as usize).max(1),
            zc_threshold: if noise > 0.0 { 2.0 * noise } else { 1e-8 },
        }
    }
}

/// How the force muscle is driven.
enum Drive<'a> {
    /// Follow the grasp's target profile (closed loop).
    Profile,
    /// Given excitation per simulation step, fraction of E_max.
    OpenLoop(&'a [f64]),
}

/// Generates a recording of `grasp` that follows the configured target
/// profile with plateau force [`Grasp::plateau_fraction_mvc`]·F_MVC.
///
/// ```
/// use hand_nn::emg::synthetic::{generate, Grasp, SyntheticConfig};
/// let mut config = SyntheticConfig::default();
/// config.duration_s = 2.0;
/// let rec = generate(&config, Grasp::LateralPinch, 1).unwrap();
/// assert_eq!(rec.emg.shape(), (2000, 8));
/// assert_eq!(rec.force.len(), 2000);
/// ```
pub fn generate(config: &SyntheticConfig, grasp: Grasp, seed: u64) -> Result<SyntheticRecording> {
    simulate(config, grasp, seed, Drive::Profile)
}

/// Generates a recording with a prescribed excitation of the force muscle,
/// one value per simulation step (round(duration·fs_sim) values, each in
/// [0, 1] as a fraction of E_max); the other muscles follow the grasp's
/// synergy. No feedback; `target_force` is zero.
pub fn generate_open_loop(
    config: &SyntheticConfig,
    grasp: Grasp,
    excitation: &[f64],
    seed: u64,
) -> Result<SyntheticRecording> {
    config.validate()?;
    crate::error::check_count(
        "open-loop excitation",
        "samples",
        config.n_steps(),
        excitation.len(),
    )?;
    check_finite("open-loop excitation", excitation)?;
    if let Some((k, v)) = excitation
        .iter()
        .enumerate()
        .find(|(_, v)| !(0.0..=1.0).contains(*v))
    {
        return Err(invalid(
            format!("open-loop excitation sample {k}"),
            format!("must lie in [0, 1], got {v}"),
        )
        .into());
    }
    simulate(config, grasp, seed, Drive::OpenLoop(excitation))
}

/// Number of points of the tabulated steady-state force curve.
const CURVE_POINTS: usize = 1024;

/// e = F̄⁻¹(φ) on the table φ_j = F̄(j/(J−1)·E_max)/F̄(E_max), by bisection
/// and linear interpolation (the curve is non-decreasing).
fn inverse_curve(curve: &[f64], phi: f64) -> f64 {
    let last = curve.len() - 1;
    if phi <= curve[0] {
        return 0.0;
    }
    if phi >= curve[last] {
        return 1.0;
    }
    let j = curve.partition_point(|&c| c < phi).max(1);
    let (c0, c1) = (curve[j - 1], curve[j]);
    let frac = if c1 > c0 { (phi - c0) / (c1 - c0) } else { 0.0 };
    ((j - 1) as f64 + frac) / last as f64
}

fn simulate(
    config: &SyntheticConfig,
    grasp: Grasp,
    seed: u64,
    drive: Drive<'_>,
) -> Result<SyntheticRecording> {
    config.validate()?;
    let pool = MotorUnitPool::new(&config.pool)?;
    let n_units = pool.n_units();
    let n_total = N_MUSCLES * n_units;
    let n_ch = config.n_channels;
    let fs = config.simulation_rate_hz;
    let dt = 1.0 / fs;
    let n_steps = config.n_steps();
    let e_max = pool.max_excitation();
    let cv = config.pool.isi_cv;
    let synergy = grasp.synergy();
    let stream = |k: u64| {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(k);
        rng
    };
    let mut rng = stream(0);
    let mut spike_rngs: Vec<ChaCha8Rng> = (0..N_MUSCLES as u64).map(|m| stream(2 + m)).collect();

    // Unit geometry and MUAP templates [unit][channel][k], k < len (stride),
    // of which the first spans[unit·C + channel] = ⌈6w·fs⌉ + 1 are used.
    let mp = &config.muap;
    let electrode = |c: usize| 2.0 * std::f64::consts::PI * c as f64 / n_ch as f64;
    let mut placement = Vec::with_capacity(n_total);
    for muscle in &MUSCLES {
        for _ in 0..n_units {
            let (lo, hi) = muscle.depth_m;
            let depth = lo + (hi - lo) * rng.random::<f64>();
            let angle = muscle.angle_rad + mp.territory_spread_rad * standard_normal(&mut rng);
            placement.push((depth, angle));
        }
    }
    if let Some(&(depth, _)) = placement.iter().find(|(d, _)| *d >= mp.forearm_radius_m) {
        return Err(invalid(
            "forearm radius",
            format!(
                "must exceed the deepest motor unit ({depth} m), got {} m",
                mp.forearm_radius_m
            ),
        )
        .into());
    }
    let max_width = placement
        .iter()
        .flat_map(|&(d, a)| (0..n_ch).map(move |c| (d, a, c)))
        .map(|(d, a, c)| mp.width(mp.distance(d, a, electrode(c))))
        .fold(0.0, f64::max);
    let len = (6.0 * max_width * fs).ceil() as usize + 1;
    let mut templates = vec![0.0; n_total * n_ch * len];
    let mut spans = vec![0usize; n_total * n_ch];
    for (u, &(depth, angle)) in placement.iter().enumerate() {
        let p = pool.peak_forces()[u % n_units];
        for c in 0..n_ch {
            let d = mp.distance(depth, angle, electrode(c));
            let (w, amp) = (
                mp.width(d),
                mp.amplitude(p, config.pool.twitch_force_range, d),
            );
            let span = ((6.0 * w * fs).ceil() as usize + 1).min(len);
            spans[u * n_ch + c] = span;
            let start = (u * n_ch + c) * len;
            for (k, v) in templates[start..start + span].iter_mut().enumerate() {
                *v = amp * hermite_rodriguez(k as f64 * dt, w);
            }
        }
    }

    // Twitch recursions of the force muscle.
    let mut twitches: Vec<TwitchFilter> = (0..n_units)
        .map(|i| TwitchFilter::new(pool.peak_forces()[i], pool.contraction_times()[i], dt))
        .collect();

    // Steady-state curve for the feed-forward and the force scale.
    let f_max = pool.mean_force(e_max);
    let curve: Vec<f64> = (0..CURVE_POINTS)
        .map(|j| pool.mean_force(e_max * j as f64 / (CURVE_POINTS - 1) as f64) / f_max)
        .collect();
    let force_scale = config.mvc_force_n / f_max;
    let plateau_n = grasp.plateau_fraction_mvc() * config.mvc_force_n;
    let delay_steps = (config.electromechanical_delay_s * fs).round() as usize;

    // Spike-train state.
    let mut next_spike = vec![f64::NEG_INFINITY; n_total];
    let mut last_spike = vec![f64::NAN; n_total];
    let mut active = vec![false; n_total];

    let mut emg = DMatrix::<f64>::zeros(n_steps, n_ch);
    let mut muscle_force = vec![0.0f64; n_steps];
    let mut force = vec![0.0f64; n_steps];
    let mut target = vec![0.0f64; n_steps];
    let mut excitation = vec![0.0f64; n_steps];
    let mut integral = 0.0f64;

    for n in 0..n_steps {
        let t = n as f64 * dt;
        let e = match drive {
            Drive::OpenLoop(x) => x[n],
            Drive::Profile => {
                let f_star = config.profile.target(t, plateau_n);
                target[n] = f_star;
                let measured = if n > 0 { force[n - 1] } else { 0.0 };
                let ff = inverse_curve(&curve, f_star / config.mvc_force_n);
                let step =
                    dt * config.feedback_gain_per_s * (f_star - measured) / config.mvc_force_n;
                let raw = ff + integral + step;
                // anti-windup: integrate only while the output is not
                // saturated in the direction of the step
                if (0.0..=1.0).contains(&raw)
                    || (raw > 1.0 && step < 0.0)
                    || (raw < 0.0 && step > 0.0)
                {
                    integral += step;
                }
                (ff + integral).clamp(0.0, 1.0)
            }
        };
        excitation[n] = e;

        // Twitch recursion (spikes of step n − 1 enter here).
        let f: f64 = twitches.iter_mut().map(TwitchFilter::step).sum();
        muscle_force[n] = f;
        force[n] = if n >= delay_steps {
            force_scale * muscle_force[n - delay_steps]
        } else {
            0.0
        };

        // Spikes of step n.
        for (m, (w, rng)) in synergy.iter().zip(spike_rngs.iter_mut()).enumerate() {
            let drive_m = (w * e).min(1.0) * e_max;
            // `twitches` holds the FPL units; other muscles only make EMG
            for (i, twitch) in twitches.iter_mut().enumerate() {
                let u = m * n_units + i;
                let rate = pool.firing_rate(i, drive_m);
                if rate <= 0.0 {
                    active[u] = false;
                    continue;
                }
                if !active[u] {
                    active[u] = true;
                    next_spike[u] = t;
                    last_spike[u] = f64::NAN;
                }
                if t + 0.5 * dt < next_spike[u] {
                    continue;
                }
                if m == FORCE_MUSCLE {
                    let previous = last_spike[u];
                    let x = if previous.is_nan() {
                        0.0
                    } else {
                        pool.contraction_times()[i] / (t - previous)
                    };
                    twitch.spike(force_frequency_gain(x));
                }
                for c in 0..n_ch {
                    let start = (u * n_ch + c) * len;
                    let span = spans[u * n_ch + c];
                    let tmpl = &templates[start..start + span];
                    let end = (n + span).min(n_steps);
                    let column = &mut emg.column_mut(c);
                    let out = &mut column.as_mut_slice()[n..end];
                    for (o, v) in out.iter_mut().zip(tmpl) {
                        *o += v;
                    }
                }
                let z = standard_normal(rng).clamp(-3.0, 3.0);
                last_spike[u] = t;
                next_spike[u] = t + (1.0 + cv * z) / rate;
            }
        }
    }

    // Decimation to the output rate.
    let factor = config.decimation()?;
    let fs_out = fs / factor as f64;
    let force_out = decimate(&force, fs, factor)?;
    let target_out = decimate(&target, fs, factor)?;
    let excitation_out = decimate(&excitation, fs, factor)?;
    let n_out = force_out.len();
    let mut emg_out = DMatrix::<f64>::zeros(n_out, n_ch);
    for c in 0..n_ch {
        let col = decimate(emg.column(c).as_slice(), fs, factor)?;
        emg_out.column_mut(c).copy_from_slice(&col);
    }
    drop(emg);

    // Measurement noise (stream 1).
    let mut noise_rng = stream(1);
    let mut noise_std = vec![0.0; n_ch];
    if let Some(snr) = config.snr_db {
        for (c, sigma) in noise_std.iter_mut().enumerate() {
            let mut col = emg_out.column_mut(c);
            let rms = (col.iter().map(|v| v * v).sum::<f64>() / n_out as f64).sqrt();
            *sigma = rms / 10f64.powf(snr / 20.0);
            for v in col.iter_mut() {
                *v += *sigma * standard_normal(&mut noise_rng);
            }
        }
    }
    let mut force_out = DVector::from_vec(force_out);
    if config.force_noise_n > 0.0 {
        for v in force_out.iter_mut() {
            *v += config.force_noise_n * standard_normal(&mut noise_rng);
        }
    }

    Ok(SyntheticRecording {
        emg: emg_out,
        force: force_out,
        target_force: DVector::from_vec(target_out),
        excitation: DVector::from_vec(excitation_out),
        sample_rate_hz: fs_out,
        grasp,
        seed,
        emg_noise_std_v: noise_std,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_curve_inverts_the_table() {
        let curve: Vec<f64> = (0..11).map(|j| (j as f64 / 10.0).powi(2)).collect();
        assert_eq!(inverse_curve(&curve, 0.0), 0.0);
        assert_eq!(inverse_curve(&curve, 1.0), 1.0);
        assert!((inverse_curve(&curve, 0.25) - 0.5).abs() < 1e-12);
        // between 0.16 (0.4) and 0.25 (0.5)
        assert!((inverse_curve(&curve, 0.205) - 0.45).abs() < 1e-12);
    }
}
