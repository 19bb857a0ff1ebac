//! `Lanes<N>`: N f64 values, one per state of a block, with element-wise
//! arithmetic. The operations are plain loops over a fixed-size array, which
//! the compiler turns into vector instructions of the target it compiles for
//! (two SSE2 registers for N = 4 on baseline x86-64, one AVX2 register inside
//! a `#[target_feature(enable = "avx2,fma")]` function). No operation is fused
//! (no `mul_add`), so every target rounds alike.

use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

use hand_kinematics::Real;
use num_traits::{One, Zero};

/// One f64 per state of a block.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub(crate) struct Lanes<const N: usize>(pub(crate) [f64; N]);

impl<const N: usize> Lanes<N> {
    #[inline(always)]
    fn zip(self, b: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut out = [0.0; N];
        for ((o, x), y) in out.iter_mut().zip(&self.0).zip(&b.0) {
            *o = f(*x, *y);
        }
        Self(out)
    }
}

impl<const N: usize> Add for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        self.zip(b, |x, y| x + y)
    }
}

impl<const N: usize> Sub for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, b: Self) -> Self {
        self.zip(b, |x, y| x - y)
    }
}

impl<const N: usize> Mul for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, b: Self) -> Self {
        self.zip(b, |x, y| x * y)
    }
}

impl<const N: usize> Div for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn div(self, b: Self) -> Self {
        self.zip(b, |x, y| x / y)
    }
}

impl<const N: usize> Mul<f64> for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, b: f64) -> Self {
        self * <Self as Real>::splat(b)
    }
}

impl<const N: usize> Neg for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let mut out = self.0;
        for x in &mut out {
            *x = -*x;
        }
        Self(out)
    }
}

impl<const N: usize> AddAssign for Lanes<N> {
    #[inline(always)]
    fn add_assign(&mut self, b: Self) {
        *self = *self + b;
    }
}

impl<const N: usize> SubAssign for Lanes<N> {
    #[inline(always)]
    fn sub_assign(&mut self, b: Self) {
        *self = *self - b;
    }
}

impl<const N: usize> MulAssign for Lanes<N> {
    #[inline(always)]
    fn mul_assign(&mut self, b: Self) {
        *self = *self * b;
    }
}

impl<const N: usize> Default for Lanes<N> {
    #[inline(always)]
    fn default() -> Self {
        Self::zero()
    }
}

impl<const N: usize> Zero for Lanes<N> {
    #[inline(always)]
    fn zero() -> Self {
        Self([0.0; N])
    }
    #[inline(always)]
    fn is_zero(&self) -> bool {
        self.0.iter().all(|x| *x == 0.0)
    }
}

impl<const N: usize> One for Lanes<N> {
    #[inline(always)]
    fn one() -> Self {
        Self([1.0; N])
    }
}

impl<const N: usize> Real for Lanes<N> {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Self([x; N])
    }

    /// Per lane, branch-free: odd quadrants swap s and c (a mask from bit 0
    /// of n), quadrants 2, 3 negate the sine and 1, 2 the cosine (bit 1 of
    /// n, of n + 1, into the sign bit); lanes with |x| ≥ 10⁵ or NaN then
    /// take `f64::sin_cos`.
    #[inline(always)]
    fn sin_cos_of_quadrant(x: Self, shifted: Self, s: Self, c: Self) -> (Self, Self) {
        let mut out_sin = [0.0; N];
        let mut out_cos = [0.0; N];
        for i in 0..N {
            let quadrant = shifted.0[i].to_bits();
            let swap = (quadrant & 1).wrapping_neg();
            let (s, c) = (s.0[i].to_bits(), c.0[i].to_bits());
            let sin_sign = (quadrant & 2) << 62;
            let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
            out_sin[i] = f64::from_bits(((c & swap) | (s & !swap)) ^ sin_sign);
            out_cos[i] = f64::from_bits(((s & swap) | (c & !swap)) ^ cos_sign);
        }
        let mut large = false;
        for x in &x.0 {
            large |= x.abs() >= 1e5 || x.is_nan();
        }
        if large {
            for i in 0..N {
                if x.0[i].abs() >= 1e5 || x.0[i].is_nan() {
                    (out_sin[i], out_cos[i]) = x.0[i].sin_cos();
                }
            }
        }
        (Self(out_sin), Self(out_cos))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lane_sin_cos_is_the_scalar_sin_cos_in_every_lane() {
        // 4 × 100 001 angles over ±20 rad, quadrant boundaries, ±0 and the
        // fallback range: every lane has the bits of the f64 call.
        let same = |xs: [f64; 4]| {
            let (s, c) = hand_kinematics::sin_cos(Lanes(xs));
            for (i, x) in xs.into_iter().enumerate() {
                let (s0, c0) = hand_kinematics::sin_cos(x);
                assert_eq!(
                    (s.0[i].to_bits(), c.0[i].to_bits()),
                    (s0.to_bits(), c0.to_bits()),
                    "{x}"
                );
            }
        };
        for k in -50_000..=50_000 {
            let x = k as f64 * 4e-4;
            same([x, x + 1e-9, x * std::f64::consts::FRAC_PI_2, -x * 0.37]);
        }
        same([0.0, -0.0, 1e5, -3e7]);
        same([f64::NAN, f64::INFINITY, 0.3, -1e5]);
    }
}
