//! Transfer (activation) functions of MLP neurons.

use serde::{Deserialize, Serialize};

/// Transfer function f applied element-wise to a layer's net input
/// n = W a + b.
///
/// | variant | f(n) | f′ written with y = f(n) | MATLAB name |
/// | --- | --- | --- | --- |
/// | `Sigmoid` | 1 / (1 + e^(−n)) | y (1 − y) | `logsig` |
/// | `Tanh` | tanh n | 1 − y² | `tansig` |
/// | `Linear` | n | 1 | `purelin` |
///
/// The source study uses `Sigmoid` in its hidden layer and a linear output.
///
/// The sigmoid's e^(−n) is a branch-free exponential (batches of it compile
/// to SIMD code), within 2 ulp of the correctly rounded value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Activation {
    /// Logistic sigmoid f(n) = 1 / (1 + e^(−n)), range (0, 1).
    Sigmoid,
    /// Hyperbolic tangent f(n) = tanh n, range (−1, 1).
    Tanh,
    /// Identity f(n) = n.
    Linear,
}

impl Activation {
    /// f(n). Finite for every finite n: the sigmoid saturates to exactly 0 or
    /// 1 when e^(−n) over- or underflows.
    #[inline]
    pub fn apply(self, n: f64) -> f64 {
        match self {
            Activation::Sigmoid => 1.0 / (1.0 + exp(-n)),
            Activation::Tanh => n.tanh(),
            Activation::Linear => n,
        }
    }

    /// f′(n) expressed through the output y = f(n) (see the table on
    /// [`Activation`]); this is what back-propagation needs, since y is
    /// already stored from the forward pass.
    #[inline]
    pub fn derivative_from_output(self, y: f64) -> f64 {
        match self {
            Activation::Sigmoid => y * (1.0 - y),
            Activation::Tanh => 1.0 - y * y,
            Activation::Linear => 1.0,
        }
    }

    /// The range of net inputs over which f is "active" (far from
    /// saturation), used by the Nguyen–Widrow initialisation: [−4, 4] for the
    /// sigmoid and [−2, 2] for tanh, as in MATLAB's `logsig`/`tansig`;
    /// `None` for the unbounded linear function.
    pub fn active_input_range(self) -> Option<(f64, f64)> {
        match self {
            Activation::Sigmoid => Some((-4.0, 4.0)),
            Activation::Tanh => Some((-2.0, 2.0)),
            Activation::Linear => None,
        }
    }

    /// The range of outputs f can produce, used as the input range of the
    /// next layer during initialisation: [0, 1] for the sigmoid, [−1, 1] for
    /// tanh, `None` for the linear function.
    pub fn output_range(self) -> Option<(f64, f64)> {
        match self {
            Activation::Sigmoid => Some((0.0, 1.0)),
            Activation::Tanh => Some((-1.0, 1.0)),
            Activation::Linear => None,
        }
    }
}

/// Largest x with e^x finite (≈ 709.78); above it [`exp`] returns +∞.
const EXP_MAX: f64 = 709.782_712_893_384;
/// Below this x (≈ −745.13) e^x rounds to 0.
const EXP_MIN: f64 = -745.133_219_101_941_1;

/// e^x without branches or table look-ups, so that loops over it
/// vectorise: x = k ln 2 + r with k = round(x / ln 2) (by the 1.5·2⁵²
/// rounding trick) and |r| ≤ ln 2 / 2, ln 2 split in a high part with 11
/// zero low bits (k · ln2_hi exact) and a low part (Cody & Waite); e^r by
/// its Taylor polynomial to degree 13 (truncation < 5e−18 relative) in
/// Horner form; 2^k applied as two exact powers of two
/// 2^⌊k/2⌋ · 2^(k − ⌊k/2⌋) so that results down to the subnormal range are
/// right. e^x = +∞ above 709.78 (overflow), 0 below −745.13, NaN for NaN.
/// Within 2 ulp of the correctly rounded e^x (checked against `f64::exp`
/// in the tests).
#[inline(always)]
pub(crate) fn exp(x: f64) -> f64 {
    const LOG2_E: f64 = std::f64::consts::LOG2_E;
    // fdlibm's split of ln 2: 6.93147180369123816490e-1 and 1.90821492927058770002e-10.
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
    const SHIFT: f64 = 6_755_399_441_055_744.0; // 1.5 · 2⁵²
    let xc = x.clamp(EXP_MIN - 1.0, EXP_MAX + 1.0);
    let shifted = xc * LOG2_E + SHIFT;
    let k_f = shifted - SHIFT;
    let k = shifted.to_bits() as i64 - SHIFT.to_bits() as i64;
    let r = (xc - k_f * LN2_HI) - k_f * LN2_LO;
    // Σ_{i=0}^{13} r^i / i!
    let mut p = 1.0 / 6_227_020_800.0;
    for c in [
        1.0 / 479_001_600.0,
        1.0 / 39_916_800.0,
        1.0 / 3_628_800.0,
        1.0 / 362_880.0,
        1.0 / 40_320.0,
        1.0 / 5_040.0,
        1.0 / 720.0,
        1.0 / 120.0,
        1.0 / 24.0,
        1.0 / 6.0,
        0.5,
        1.0,
        1.0,
    ] {
        p = p * r + c;
    }
    let k1 = k >> 1;
    let k2 = k - k1;
    let two = |e: i64| f64::from_bits(((e + 1023) as u64) << 52);
    let y = p * two(k1) * two(k2);
    let y = if x > EXP_MAX { f64::INFINITY } else { y };
    let y = if x < EXP_MIN { 0.0 } else { y };
    if x.is_nan() {
        x
    } else {
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivative_from_output_matches_central_difference() {
        for act in [Activation::Sigmoid, Activation::Tanh, Activation::Linear] {
            for &n in &[-3.0, -0.5, 0.0, 0.7, 2.5] {
                let h = 1e-6;
                let fd = (act.apply(n + h) - act.apply(n - h)) / (2.0 * h);
                let an = act.derivative_from_output(act.apply(n));
                assert!((fd - an).abs() < 1e-9, "{act:?} at {n}: {fd} vs {an}");
            }
        }
    }

    #[test]
    fn sigmoid_values_and_saturation_are_finite() {
        assert_eq!(Activation::Sigmoid.apply(0.0), 0.5);
        assert_eq!(Activation::Sigmoid.apply(-1e6), 0.0);
        assert_eq!(Activation::Sigmoid.apply(1e6), 1.0);
        assert!((Activation::Sigmoid.apply(1.0) - 1.0 / (1.0 + (-1.0f64).exp())).abs() < 3e-16);
    }

    #[test]
    fn exp_is_within_two_ulp_of_the_library_exp_over_the_whole_range() {
        let ulp = |v: f64| f64::from_bits(v.to_bits() + 1) - v;
        let mut worst: f64 = 0.0;
        let n = 200_000;
        for i in 0..=n {
            // −745 … 709.7, plus a dense grid around 0.
            let x = EXP_MIN + 0.5 + (EXP_MAX - EXP_MIN - 0.6) * i as f64 / n as f64;
            for x in [x, (i as f64 - n as f64 / 2.0) * 1e-4] {
                let (ours, lib) = (exp(x), x.exp());
                assert!(ours.is_finite() && ours >= 0.0, "exp({x}) = {ours}");
                if lib > 0.0 {
                    worst = worst.max((ours - lib).abs() / ulp(lib));
                }
            }
        }
        assert!(worst <= 2.0, "worst error {worst} ulp");
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(1000.0), f64::INFINITY);
        assert_eq!(exp(-1000.0), 0.0);
        assert!(exp(f64::NAN).is_nan());
        assert_eq!(exp(f64::NEG_INFINITY), 0.0);
        // Subnormal results are not flushed to zero.
        assert!(exp(-740.0) > 0.0 && (exp(-740.0) - (-740.0f64).exp()).abs() <= 2.0 * ulp(0.0));
    }
}
