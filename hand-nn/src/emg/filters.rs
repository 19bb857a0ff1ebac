//! Second-order IIR sections (biquads) designed by the bilinear transform:
//! Butterworth low- and high-pass, band-pass as their cascade, and a notch.

use crate::error::{NnError, Result};
use hand_check::InputError;

/// Checks that `f` is a frequency strictly between 0 and the Nyquist
/// frequency fs/2; the error names `what`.
pub fn check_frequency(what: &str, f: f64, fs: f64) -> Result<()> {
    check_sample_rate(fs)?;
    if !(f.is_finite() && f > 0.0) {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: what.to_string(),
            reason: format!("must be a finite frequency > 0 Hz, got {f}"),
        }));
    }
    if f >= 0.5 * fs {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: what.to_string(),
            reason: format!(
                "{f} Hz is at or above the Nyquist frequency {} Hz of a {fs} Hz signal",
                0.5 * fs
            ),
        }));
    }
    Ok(())
}

/// Checks that the sample rate fs is finite and > 0.
pub fn check_sample_rate(fs: f64) -> Result<()> {
    if fs.is_finite() && fs > 0.0 {
        Ok(())
    } else {
        Err(NnError::Input(InputError::InvalidParameter {
            what: "sample rate".into(),
            reason: format!("must be finite and > 0 Hz, got {fs}"),
        }))
    }
}

/// A second-order IIR section
///
/// H(z) = (b₀ + b₁ z⁻¹ + b₂ z⁻²) / (1 + a₁ z⁻¹ + a₂ z⁻²),
///
/// run in transposed direct form II: y = b₀x + s₁, s₁ ← b₁x − a₁y + s₂,
/// s₂ ← b₂x − a₂y. One sample costs 5 multiplications and no allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
    state: [f64; 2],
}

const SQRT_2: f64 = std::f64::consts::SQRT_2;

impl Biquad {
    /// A section with numerator `b` = [b₀, b₁, b₂] and denominator
    /// [1, a₁, a₂]; zero initial state.
    pub fn new(b: [f64; 3], a: [f64; 2]) -> Result<Self> {
        if let Some(v) = b.iter().chain(&a).find(|v| !v.is_finite()) {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "biquad coefficients".into(),
                reason: format!("must be finite, got {v}"),
            }));
        }
        Ok(Self {
            b,
            a,
            state: [0.0; 2],
        })
    }

    /// 2nd-order Butterworth low-pass with cut-off fc (−3 dB) at sample rate
    /// fs, by the bilinear transform with pre-warping K = tan(π fc / fs):
    /// b = [K², 2K², K²]/D, a = [2(K² − 1), 1 − √2 K + K²]/D, D = 1 + √2 K + K².
    /// Its gain is |H(e^{jω})|² = 1 / (1 + (tan(ω/2)/K)⁴).
    pub fn butterworth_lowpass(fs: f64, fc: f64) -> Result<Self> {
        check_frequency("low-pass cut-off", fc, fs)?;
        let k = (std::f64::consts::PI * fc / fs).tan();
        let d = 1.0 + SQRT_2 * k + k * k;
        let b0 = k * k / d;
        Self::new(
            [b0, 2.0 * b0, b0],
            [2.0 * (k * k - 1.0) / d, (1.0 - SQRT_2 * k + k * k) / d],
        )
    }

    /// 2nd-order Butterworth high-pass with cut-off fc at sample rate fs:
    /// b = [1, −2, 1]/D, a as for the low-pass; |H|² = 1 / (1 + (K/tan(ω/2))⁴).
    pub fn butterworth_highpass(fs: f64, fc: f64) -> Result<Self> {
        check_frequency("high-pass cut-off", fc, fs)?;
        let k = (std::f64::consts::PI * fc / fs).tan();
        let d = 1.0 + SQRT_2 * k + k * k;
        Self::new(
            [1.0 / d, -2.0 / d, 1.0 / d],
            [2.0 * (k * k - 1.0) / d, (1.0 - SQRT_2 * k + k * k) / d],
        )
    }

    /// Notch at f0 with quality factor Q (bilinear transform of
    /// (s² + ω₀²)/(s² + s ω₀/Q + ω₀²)): with w₀ = 2π f0/fs, α = sin w₀/(2Q),
    /// b = [1, −2cos w₀, 1]/(1 + α), a = [−2cos w₀, 1 − α]/(1 + α).
    /// Gain |H(e^{jω})| = |cos ω − cos w₀| / √((cos ω − cos w₀)² + α² sin² ω):
    /// exactly 0 at f0 and 1 at DC and Nyquist. Only meaningful when
    /// f0 < fs/2 (a 60 Hz notch needs fs > 120 Hz), which is checked.
    pub fn notch(fs: f64, f0: f64, q: f64) -> Result<Self> {
        check_frequency("notch frequency", f0, fs)?;
        if !(q.is_finite() && q > 0.0) {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "notch quality factor Q".into(),
                reason: format!("must be finite and > 0, got {q}"),
            }));
        }
        let w0 = 2.0 * std::f64::consts::PI * f0 / fs;
        let alpha = w0.sin() / (2.0 * q);
        let a0 = 1.0 + alpha;
        let c = -2.0 * w0.cos() / a0;
        Self::new([1.0 / a0, c, 1.0 / a0], [c, (1.0 - alpha) / a0])
    }

    /// Numerator [b₀, b₁, b₂].
    pub fn numerator(&self) -> [f64; 3] {
        self.b
    }

    /// Denominator [a₁, a₂] (a₀ = 1).
    pub fn denominator(&self) -> [f64; 2] {
        self.a
    }

    /// Clears the internal state (as before the first sample).
    pub fn reset(&mut self) {
        self.state = [0.0; 2];
    }

    /// Filters one sample (transposed direct form II).
    #[inline]
    pub fn process(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.state[0];
        self.state[0] = self.b[1] * x - self.a[0] * y + self.state[1];
        self.state[1] = self.b[2] * x - self.a[1] * y;
        y
    }

    /// Filters a whole signal from zero state into `out` (same length):
    /// [`Biquad::process`] sample by sample on a fresh copy of the section,
    /// so batch and stream share one recursion. Does not touch `self`'s state.
    pub fn filter_into(&self, input: &[f64], out: &mut [f64]) -> Result<()> {
        crate::error::check_count("filter output buffer", "samples", input.len(), out.len())?;
        let mut section = Self {
            state: [0.0; 2],
            ..*self
        };
        for (x, y) in input.iter().zip(out.iter_mut()) {
            *y = section.process(*x);
        }
        Ok(())
    }

    /// Group delay τ(f) = −dφ/dω in samples at frequency f for sample rate
    /// fs: with z⁻ⁿ = e^{−jωn}, τ = Re(Σ n b_n z⁻ⁿ / Σ b_n z⁻ⁿ) −
    /// Re(Σ n a_n z⁻ⁿ / Σ a_n z⁻ⁿ) (a₀ = 1); undefined (NaN) at a zero of
    /// the numerator on the unit circle, such as a notch's f0.
    pub fn group_delay(&self, f: f64, fs: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * f / fs;
        // Re(Σ n c_n e^{−jωn} / Σ c_n e^{−jωn}) for c = [c₀, c₁, c₂].
        let delay = |c: [f64; 3]| {
            let (mut pr, mut pi, mut dr, mut di) = (0.0, 0.0, 0.0, 0.0);
            for (n, cn) in c.iter().enumerate() {
                let (s, co) = (w * n as f64).sin_cos();
                pr += cn * co;
                pi -= cn * s;
                dr += n as f64 * cn * co;
                di -= n as f64 * cn * s;
            }
            (dr * pr + di * pi) / (pr * pr + pi * pi)
        };
        delay(self.b) - delay([1.0, self.a[0], self.a[1]])
    }

    /// Gain |H(e^{jω})| at frequency f for sample rate fs, ω = 2π f / fs,
    /// evaluated from the coefficients.
    pub fn gain(&self, f: f64, fs: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * f / fs;
        let (c1, s1) = (w.cos(), -w.sin());
        let (c2, s2) = ((2.0 * w).cos(), -(2.0 * w).sin());
        let nr = self.b[0] + self.b[1] * c1 + self.b[2] * c2;
        let ni = self.b[1] * s1 + self.b[2] * s2;
        let dr = 1.0 + self.a[0] * c1 + self.a[1] * c2;
        let di = self.a[0] * s1 + self.a[1] * s2;
        (nr.hypot(ni)) / (dr.hypot(di))
    }
}

/// Band-pass as the cascade of a 2nd-order Butterworth high-pass at `low`
/// and a 2nd-order Butterworth low-pass at `high` (0 < low < high < fs/2):
/// |H|² = 1/(1 + (K_l/t)⁴) · 1/(1 + (t/K_h)⁴), t = tan(ω/2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandPass {
    /// High-pass section (removes motion artefacts and offset).
    pub highpass: Biquad,
    /// Low-pass section (removes noise above the EMG band).
    pub lowpass: Biquad,
}

impl BandPass {
    /// Designs the band-pass [`low`, `high`] Hz at sample rate fs.
    pub fn new(fs: f64, low: f64, high: f64) -> Result<Self> {
        check_frequency("band-pass lower cut-off", low, fs)?;
        check_frequency("band-pass upper cut-off", high, fs)?;
        if low >= high {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "band-pass cut-offs".into(),
                reason: format!("lower {low} Hz must be below upper {high} Hz"),
            }));
        }
        Ok(Self {
            highpass: Biquad::butterworth_highpass(fs, low)?,
            lowpass: Biquad::butterworth_lowpass(fs, high)?,
        })
    }

    /// Filters one sample.
    #[inline]
    pub fn process(&mut self, x: f64) -> f64 {
        self.lowpass.process(self.highpass.process(x))
    }

    /// Clears both sections' state.
    pub fn reset(&mut self) {
        self.highpass.reset();
        self.lowpass.reset();
    }

    /// Gain |H(e^{jω})| at f for sample rate fs.
    pub fn gain(&self, f: f64, fs: f64) -> f64 {
        self.highpass.gain(f, fs) * self.lowpass.gain(f, fs)
    }

    /// Group delay (samples) of the cascade at f: the sum of its sections'.
    pub fn group_delay(&self, f: f64, fs: f64) -> f64 {
        self.highpass.group_delay(f, fs) + self.lowpass.group_delay(f, fs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Closed-form gain of the bilinear 2nd-order Butterworth sections.
    fn butterworth_gain(f: f64, fc: f64, fs: f64, high: bool) -> f64 {
        let t = (PI * f / fs).tan();
        let k = (PI * fc / fs).tan();
        let r = if high { k / t } else { t / k };
        1.0 / (1.0 + r.powi(4)).sqrt()
    }

    /// Steady-state amplitude of the filter's response to sin(2π f t/fs),
    /// by projection on sin and cos over whole periods after the transient.
    fn measured_gain(mut step: impl FnMut(f64) -> f64, f: f64, fs: f64) -> f64 {
        let period = (fs / f).round() as usize;
        assert!(
            (fs / f - period as f64).abs() < 1e-12,
            "choose f dividing fs"
        );
        let settle = 40_000;
        let mut s = 0.0;
        let mut c = 0.0;
        let cycles = 50 * period;
        for n in 0..settle + cycles {
            let ph = 2.0 * PI * f * n as f64 / fs;
            let y = step(ph.sin());
            if n >= settle {
                s += y * ph.sin();
                c += y * ph.cos();
            }
        }
        2.0 * s.hypot(c) / cycles as f64
    }

    #[test]
    fn butterworth_gain_matches_closed_form() {
        let fs = 1000.0;
        let lp = Biquad::butterworth_lowpass(fs, 100.0).unwrap();
        let hp = Biquad::butterworth_highpass(fs, 20.0).unwrap();
        for f in [0.5, 5.0, 20.0, 50.0, 100.0, 200.0, 450.0, 499.0] {
            assert!((lp.gain(f, fs) - butterworth_gain(f, 100.0, fs, false)).abs() < 1e-12);
            assert!((hp.gain(f, fs) - butterworth_gain(f, 20.0, fs, true)).abs() < 1e-12);
        }
        // DC, −3 dB point, and the −12 dB/octave far stop band.
        assert!((lp.gain(0.0, fs) - 1.0).abs() < 1e-14);
        assert!(hp.gain(0.0, fs) < 1e-14);
        assert!((lp.gain(100.0, fs) - 0.5f64.sqrt()).abs() < 1e-12);
        assert!((hp.gain(20.0, fs) - 0.5f64.sqrt()).abs() < 1e-12);
        assert!(lp.gain(499.999, fs) < 1e-6);
    }

    #[test]
    fn filtered_sinusoids_have_the_closed_form_amplitude() {
        let fs = 1000.0;
        for (f, fc, high) in [
            (10.0, 100.0, false),
            (100.0, 100.0, false),
            (250.0, 100.0, false),
        ]
        .into_iter()
        .chain([(10.0, 20.0, true), (50.0, 20.0, true)])
        {
            let mut filt = if high {
                Biquad::butterworth_highpass(fs, fc).unwrap()
            } else {
                Biquad::butterworth_lowpass(fs, fc).unwrap()
            };
            let g = measured_gain(|x| filt.process(x), f, fs);
            let expected = butterworth_gain(f, fc, fs, high);
            assert!((g - expected).abs() < 1e-9, "f = {f}: {g} vs {expected}");
        }
        // DC: a constant passes the low-pass unchanged and dies in the high-pass.
        let mut lp = Biquad::butterworth_lowpass(fs, 5.0).unwrap();
        let mut hp = Biquad::butterworth_highpass(fs, 20.0).unwrap();
        let (mut a, mut b) = (0.0, 0.0);
        for _ in 0..20_000 {
            a = lp.process(3.0);
            b = hp.process(3.0);
        }
        assert!((a - 3.0).abs() < 1e-12 && b.abs() < 1e-12, "{a} {b}");
    }

    /// Unwrapped phase of the section at f, from its coefficients.
    fn phase(filter: &Biquad, f: f64, fs: f64) -> f64 {
        let w = 2.0 * PI * f / fs;
        let eval = |c: [f64; 3]| {
            let re: f64 = (0..3).map(|n| c[n] * (w * n as f64).cos()).sum();
            let im: f64 = (0..3).map(|n| -c[n] * (w * n as f64).sin()).sum();
            im.atan2(re)
        };
        let [a1, a2] = filter.denominator();
        eval(filter.numerator()) - eval([1.0, a1, a2])
    }

    #[test]
    fn group_delay_is_minus_the_phase_slope() {
        let fs = 200.0;
        let sections = [
            Biquad::butterworth_lowpass(fs, 90.0).unwrap(),
            Biquad::butterworth_highpass(fs, 10.0).unwrap(),
            Biquad::butterworth_lowpass(fs, 2.0).unwrap(),
            Biquad::notch(fs, 50.0, 10.0).unwrap(),
        ];
        for s in &sections {
            for f in [0.5, 5.0, 20.0, 30.0, 45.0, 70.0] {
                let h = 1e-4;
                let dw = 2.0 * PI * 2.0 * h / fs;
                let mut dphi = phase(s, f + h, fs) - phase(s, f - h, fs);
                // unwrap a jump of 2π between the two points
                dphi -= (2.0 * PI) * (dphi / (2.0 * PI)).round();
                let fd = -dphi / dw;
                let tau = s.group_delay(f, fs);
                assert!(
                    (tau - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                    "f = {f}: {tau} vs {fd}"
                );
            }
        }
        // A 2nd-order Butterworth low-pass delays DC by √2 / (2π fc/fs)
        // samples when fc ≪ fs (the analogue √2/ω_c).
        let lp = Biquad::butterworth_lowpass(1e5, 10.0).unwrap();
        let analogue = SQRT_2 / (2.0 * PI * 10.0 / 1e5);
        assert!((lp.group_delay(0.0, 1e5) / analogue - 1.0).abs() < 1e-6);
    }

    #[test]
    fn notch_removes_mains_and_passes_the_rest() {
        let fs = 1000.0;
        let q = 5.0;
        let notch = Biquad::notch(fs, 50.0, q).unwrap();
        let w0 = 2.0 * PI * 50.0 / fs;
        let alpha = w0.sin() / (2.0 * q);
        for f in [0.0, 10.0, 45.0, 50.0, 55.0, 100.0, 400.0, 500.0] {
            let w = 2.0 * PI * f / fs;
            let d = w.cos() - w0.cos();
            let closed = d.abs() / (d * d + alpha * alpha * w.sin().powi(2)).sqrt();
            assert!((notch.gain(f, fs) - closed).abs() < 1e-12, "f = {f}");
        }
        assert!(notch.gain(50.0, fs) < 1e-12);
        assert!((notch.gain(0.0, fs) - 1.0).abs() < 1e-14);
        let mut n = notch;
        assert!(measured_gain(|x| n.process(x), 50.0, fs) < 1e-9);
        let mut n = notch;
        let g = measured_gain(|x| n.process(x), 200.0, fs);
        assert!((g - notch.gain(200.0, fs)).abs() < 1e-9);
        // A 60 Hz notch needs fs > 120 Hz; the Myo's 200 Hz allows 50 and 60 Hz.
        assert!(Biquad::notch(200.0, 60.0, q).is_ok());
        let err = Biquad::notch(100.0, 60.0, q).unwrap_err();
        assert!(err.to_string().contains("notch frequency"), "{err}");
        assert!(err.to_string().contains("Nyquist"), "{err}");
    }

    #[test]
    fn band_pass_matches_product_of_sections_and_validates_cut_offs() {
        let fs = 1000.0;
        let bp = BandPass::new(fs, 20.0, 450.0).unwrap();
        for f in [1.0, 20.0, 80.0, 450.0, 490.0] {
            let expected =
                butterworth_gain(f, 20.0, fs, true) * butterworth_gain(f, 450.0, fs, false);
            assert!((bp.gain(f, fs) - expected).abs() < 1e-12);
        }
        assert!(bp.gain(100.0, fs) > 0.95 && bp.gain(2.0, fs) < 0.02);
        // 450 Hz is above the Nyquist frequency of the 200 Hz Myo data.
        let err = BandPass::new(200.0, 20.0, 450.0).unwrap_err();
        assert!(err.to_string().contains("band-pass upper cut-off"), "{err}");
        assert!(err.to_string().contains("100 Hz"), "{err}");
        let err = BandPass::new(200.0, 60.0, 30.0).unwrap_err();
        assert!(err.to_string().contains("cut-offs"), "{err}");
        let err = Biquad::butterworth_lowpass(f64::NAN, 10.0).unwrap_err();
        assert!(err.to_string().contains("sample rate"), "{err}");
    }
}
