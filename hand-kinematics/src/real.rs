//! [`Real`]: the number the joint sin/cos and hand-dynamics' spatial algebra
//! are written over, `f64` for one state, or several f64 lanes (one per
//! state, hand-dynamics' batch) with element-wise arithmetic, so that one
//! source serves both.

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use num_traits::{One, Zero};

/// A real number, or a fixed set of them operated on element by element:
/// the arithmetic nalgebra's `Vector3<T>` and `Matrix3<T>` need, a
/// constant in every element, and the last step of [`crate::sin_cos`].
pub trait Real:
    Copy
    + Debug
    + PartialEq
    + 'static
    + Zero
    + One
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
{
    /// `x` in every element.
    fn splat(x: f64) -> Self;

    /// (sin x, cos x) from the kernels' (s, c) = (sin r, cos r) of the
    /// reduced angle r = x − n π/2, where `shifted` = 2x/π + 1.5·2⁵² holds n
    /// in its low mantissa bits: (s, c), (c, −s), (−s, −c), (−c, s) for
    /// n mod 4 = 0…3; an element with |x| ≥ 10⁵ or NaN takes `f64::sin_cos`.
    fn sin_cos_of_quadrant(x: Self, shifted: Self, s: Self, c: Self) -> (Self, Self);
}

impl Real for f64 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }

    #[inline(always)]
    fn sin_cos_of_quadrant(x: f64, shifted: f64, s: f64, c: f64) -> (f64, f64) {
        if x.abs() >= 1e5 || x.is_nan() {
            return x.sin_cos();
        }
        match shifted.to_bits() & 3 {
            0 => (s, c),
            1 => (c, -s),
            2 => (-s, -c),
            _ => (-c, s),
        }
    }
}
