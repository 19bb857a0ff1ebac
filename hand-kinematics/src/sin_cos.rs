//! (sin x, cos x) of joint angles: fdlibm's reduction and kernels, for one
//! angle (`f64`) or several at once (any [`Real`]).

use crate::real::Real;

/// (sin x, cos x) to within an ulp of the C library's, faster for the
/// angles joints turn through (|x| < 10⁵; anything else, NaN included, goes
/// to `f64::sin_cos`). x = n π/2 + r with n the nearest integer to 2x/π and
/// r = (x − n p₁) − n p₁ₜ (p₁ the first 33 bits of π/2, exact in n p₁, p₁ₜ
/// the rest: r good to ~2⁻⁸⁵ |x|), then the minimax polynomials of fdlibm on
/// |r| ≤ π/4, sin r = r + r³ (S₁ + r² P(r²)), cos r = 1 − r²/2 + r⁴ Q(r²),
/// and (sin x, cos x) = (s, c), (c, −s), (−s, −c), (−c, s) for n mod 4 = 0…3
/// ([`Real::sin_cos_of_quadrant`]). Branch-free up to that last step, so a
/// lane type runs it in vector registers; no operation is fused, so every
/// element of every `T` rounds as the `f64` call.
#[inline(always)]
pub fn sin_cos<T: Real>(x: T) -> (T, T) {
    const TO_INT: f64 = 6_755_399_441_055_744.0; // 1.5 · 2⁵²
    const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
    const PIO2_1: f64 = f64::from_bits(0x3ff921fb54400000); // 1.57079632673412561417
    const PIO2_1T: f64 = f64::from_bits(0x3dd0b4611a626331); // 6.07710050650619224932e-11
    const S1: f64 = f64::from_bits(0xbfc5555555555549); // -1.66666666666666324348e-1
    const S2: f64 = f64::from_bits(0x3f8111111110f8a6); // 8.33333333332248946124e-3
    const S3: f64 = f64::from_bits(0xbf2a01a019c161d5); // -1.98412698298579493134e-4
    const S4: f64 = f64::from_bits(0x3ec71de357b1fe7d); // 2.75573137070700676789e-6
    const S5: f64 = f64::from_bits(0xbe5ae5e68a2b9ceb); // -2.50507602534068634195e-8
    const S6: f64 = f64::from_bits(0x3de5d93a5acfd57c); // 1.58969099521155010221e-10
    const C1: f64 = f64::from_bits(0x3fa555555555554c); // 4.16666666666666019037e-2
    const C2: f64 = f64::from_bits(0xbf56c16c16c15177); // -1.38888888888741095749e-3
    const C3: f64 = f64::from_bits(0x3efa01a019cb1590); // 2.48015872894767294178e-5
    const C4: f64 = f64::from_bits(0xbe927e4f809c52ad); // -2.75573143513906633035e-7
    const C5: f64 = f64::from_bits(0x3e21ee9ebdb4b1c4); // 2.08757232129817482790e-9
    const C6: f64 = f64::from_bits(0xbda8fae9be8838d4); // -1.13596475577881948265e-11
    let k = T::splat;
    // Round to nearest through the 2⁵² boundary (no SSE4.1 round on baseline x86-64).
    let shifted = x * k(INV_PIO2) + k(TO_INT);
    let n = shifted - k(TO_INT);
    let hi = x - n * k(PIO2_1);
    let lo = n * k(PIO2_1T);
    let r = hi - lo;
    let y = (hi - r) - lo;
    let z = r * r;
    let w = z * z;
    // fdlibm __kernel_sin(r, y, 1) and __kernel_cos(r, y).
    let p = k(S2) + z * (k(S3) + z * k(S4)) + z * w * (k(S5) + z * k(S6));
    let v = z * r;
    let sin = r - ((z * (y * k(0.5) - v * p) - y) - v * k(S1));
    let q = z * (k(C1) + z * (k(C2) + z * k(C3))) + w * w * (k(C4) + z * (k(C5) + z * k(C6)));
    let hz = z * k(0.5);
    let one_minus = k(1.0) - hz;
    let cos = one_minus + (((k(1.0) - one_minus) - hz) + (z * q - r * y));
    T::sin_cos_of_quadrant(x, shifted, sin, cos)
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn sin_cos_agrees_with_the_c_library() {
        // 200 001 angles over ±20 rad, the quadrant boundaries and the
        // exact points 0 and −0 included, then the fallback range.
        let mut worst: f64 = 0.0;
        for k in -100_000..=100_000 {
            let x = k as f64 * 2e-4;
            for x in [x, x + 1e-9, x * std::f64::consts::FRAC_PI_2] {
                let (s, c) = sin_cos(x);
                let (s0, c0) = x.sin_cos();
                worst = worst.max((s - s0).abs()).max((c - c0).abs());
            }
        }
        assert!(worst <= 2.3e-16, "worst deviation {worst:e}");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert!(sin_cos(-0.0).0.is_sign_negative());
        for x in [1e5, -3e7, f64::INFINITY, f64::NAN] {
            let ((s, c), (s0, c0)) = (sin_cos(x), x.sin_cos());
            assert!(s.to_bits() == s0.to_bits() && c.to_bits() == c0.to_bits());
        }
    }
}
