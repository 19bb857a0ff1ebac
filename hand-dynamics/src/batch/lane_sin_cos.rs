//! (sin x, cos x) of every lane, branch-free: the reduction and minimax
//! polynomials of hand-kinematics' joint `sin_cos` (fdlibm's
//! `__kernel_sin` / `__kernel_cos`, within an ulp of the C library), lane by
//! lane in vector registers.

use super::lanes::Lanes;

const TO_INT: f64 = 6_755_399_441_055_744.0; // 1.5 · 2⁵²
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
const PIO2_1: f64 = f64::from_bits(0x3ff921fb54400000);
const PIO2_1T: f64 = f64::from_bits(0x3dd0b4611a626331);
const S1: f64 = f64::from_bits(0xbfc5555555555549);
const S2: f64 = f64::from_bits(0x3f8111111110f8a6);
const S3: f64 = f64::from_bits(0xbf2a01a019c161d5);
const S4: f64 = f64::from_bits(0x3ec71de357b1fe7d);
const S5: f64 = f64::from_bits(0xbe5ae5e68a2b9ceb);
const S6: f64 = f64::from_bits(0x3de5d93a5acfd57c);
const C1: f64 = f64::from_bits(0x3fa555555555554c);
const C2: f64 = f64::from_bits(0xbf56c16c16c15177);
const C3: f64 = f64::from_bits(0x3efa01a019cb1590);
const C4: f64 = f64::from_bits(0xbe927e4f809c52ad);
const C5: f64 = f64::from_bits(0x3e21ee9ebdb4b1c4);
const C6: f64 = f64::from_bits(0xbda8fae9be8838d4);

/// (sin x, cos x) per lane. x = n π/2 + r with n the nearest integer to
/// 2x/π, read from the low mantissa bits of 2x/π + 1.5·2⁵² (two's
/// complement, so n mod 4 for negative n too), r = (x − n p₁) − n p₁ₜ; the
/// polynomials on |r| ≤ π/4 give (s, c) and the quadrant n mod 4 maps them
/// to (s, c), (c, −s), (−s, −c), (−c, s). Lanes with |x| ≥ 10⁵ or NaN (never
/// a joint angle of a checked state) take `f64::sin_cos`.
#[inline(always)]
pub(crate) fn sin_cos<const N: usize>(x: Lanes<N>) -> (Lanes<N>, Lanes<N>) {
    let shifted = x * INV_PIO2 + Lanes::splat(TO_INT);
    let n = shifted - Lanes::splat(TO_INT);
    let hi = x - n * PIO2_1;
    let lo = n * PIO2_1T;
    let r = hi - lo;
    let y = (hi - r) - lo;
    let z = r * r;
    let w = z * z;
    let p =
        Lanes::splat(S2) + z * (Lanes::splat(S3) + z * S4) + z * w * (Lanes::splat(S5) + z * S6);
    let v = z * r;
    let sin = r - ((z * (y * 0.5 - v * p) - y) - v * S1);
    let q = z * (Lanes::splat(C1) + z * (Lanes::splat(C2) + z * C3))
        + w * w * (Lanes::splat(C4) + z * (Lanes::splat(C5) + z * C6));
    let hz = z * 0.5;
    let one_minus = Lanes::splat(1.0) - hz;
    let cos = one_minus + (((Lanes::splat(1.0) - one_minus) - hz) + (z * q - r * y));
    let mut out_sin = [0.0; N];
    let mut out_cos = [0.0; N];
    for i in 0..N {
        let quadrant = shifted.0[i].to_bits();
        // Odd quadrants swap sin and cos; quadrants 2, 3 negate sin, 1, 2 cos.
        let swap = (quadrant & 1).wrapping_neg();
        let (s, c) = (sin.0[i].to_bits(), cos.0[i].to_bits());
        let sin_sign = (quadrant & 2) << 62;
        let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
        out_sin[i] = f64::from_bits(((c & swap) | (s & !swap)) ^ sin_sign);
        out_cos[i] = f64::from_bits(((s & swap) | (c & !swap)) ^ cos_sign);
    }
    let mut large = false;
    for i in 0..N {
        large |= x.0[i].abs() >= 1e5 || x.0[i].is_nan();
    }
    if large {
        for i in 0..N {
            if x.0[i].abs() >= 1e5 || x.0[i].is_nan() {
                (out_sin[i], out_cos[i]) = x.0[i].sin_cos();
            }
        }
    }
    (Lanes(out_sin), Lanes(out_cos))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lane_sin_cos_agrees_with_the_c_library() {
        // 4 × 100 001 angles over ±20 rad, quadrant boundaries, ±0 and the
        // fallback range.
        let mut worst: f64 = 0.0;
        for k in -50_000..=50_000 {
            let x = k as f64 * 4e-4;
            let xs = Lanes([x, x + 1e-9, x * std::f64::consts::FRAC_PI_2, -x * 0.37]);
            let (s, c) = sin_cos(xs);
            for i in 0..4 {
                let (s0, c0) = xs.0[i].sin_cos();
                worst = worst.max((s.0[i] - s0).abs()).max((c.0[i] - c0).abs());
            }
        }
        assert!(worst <= 2.3e-16, "worst deviation {worst:e}");
        let (s, c) = sin_cos(Lanes([0.0, -0.0, 1e5, -3e7]));
        assert_eq!((s.0[0], c.0[0]), (0.0, 1.0));
        assert!(s.0[1] == 0.0 && s.0[1].is_sign_negative());
        for (i, x) in [(2, 1e5f64), (3, -3e7)] {
            assert_eq!((s.0[i].to_bits(), c.0[i].to_bits()), {
                let (s0, c0) = x.sin_cos();
                (s0.to_bits(), c0.to_bits())
            });
        }
    }
}
