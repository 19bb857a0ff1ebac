//! Polynomials of degree ≤ 5 on one trajectory segment: evaluation,
//! derivatives, real roots in an interval and the peak of |p|.

/// Coefficients `c[0] + c[1] τ + … + c[5] τ⁵` (unused high terms are 0).
pub(crate) type Poly = [f64; 6];

/// p(τ) by Horner's rule.
pub(crate) fn eval(c: &Poly, tau: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * tau + ci)
}

/// The coefficients of dp/dτ.
pub(crate) fn derivative(c: &Poly) -> Poly {
    let mut d = [0.0; 6];
    for m in 1..6 {
        d[m - 1] = m as f64 * c[m];
    }
    d
}

/// The coefficients of the `order`-th derivative.
pub(crate) fn nth_derivative(c: &Poly, order: usize) -> Poly {
    (0..order).fold(*c, |p, _| derivative(&p))
}

/// ∫₀ʰ p(τ)² dτ, exactly from the coefficients.
pub(crate) fn integral_of_square(c: &Poly, h: f64) -> f64 {
    let mut total = 0.0;
    for (i, &ci) in c.iter().enumerate() {
        for (j, &cj) in c.iter().enumerate() {
            let power = (i + j + 1) as i32;
            total += ci * cj * h.powi(power) / power as f64;
        }
    }
    total
}

/// A root of `c` in the closed interval `[lo, hi]` on which `c` is
/// monotone: bisection to machine precision when the signs at the ends
/// differ (or one end is a zero), `None` otherwise.
fn bisect_monotone(c: &Poly, mut lo: f64, mut hi: f64) -> Option<f64> {
    let mut f_lo = eval(c, lo);
    let f_hi = eval(c, hi);
    if f_lo == 0.0 {
        return Some(lo);
    }
    if f_hi == 0.0 {
        return Some(hi);
    }
    if f_lo.signum() == f_hi.signum() {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let f_mid = eval(c, mid);
        if f_mid == 0.0 {
            return Some(mid);
        }
        if f_mid.signum() == f_lo.signum() {
            lo = mid;
            f_lo = f_mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The real roots of `c` (degree ≤ `degree` ≤ 5) in `[lo, hi]`, ascending,
/// written to `out`; returns how many.
///
/// The roots of the derivative split `[lo, hi]` into intervals on which `c`
/// is monotone, so each holds at most one root, found by bisection; the
/// derivative's roots come from the same procedure one degree lower, down
/// to the linear case. A polynomial that vanishes identically reports the
/// interval ends.
pub(crate) fn roots_in(c: &Poly, degree: usize, lo: f64, hi: f64, out: &mut [f64; 5]) -> usize {
    match degree {
        0 => 0,
        1 => {
            if c[1] != 0.0 {
                let r = -c[0] / c[1];
                if (lo..=hi).contains(&r) {
                    out[0] = r;
                    return 1;
                }
            } else if c[0] == 0.0 {
                out[0] = lo;
                return 1;
            }
            0
        }
        _ => {
            let d = derivative(c);
            let mut critical = [0.0; 5];
            let n_critical = roots_in(&d, degree - 1, lo, hi, &mut critical);
            let mut count = 0;
            let mut start = lo;
            for end in critical[..n_critical].iter().copied().chain(Some(hi)) {
                if let Some(r) = bisect_monotone(c, start, end) {
                    if (count == 0 || r > out[count - 1]) && count < out.len() {
                        out[count] = r;
                        count += 1;
                    }
                }
                start = end;
            }
            count
        }
    }
}

/// The largest |p(τ)| over `[0, h]` and the τ where it is reached: the
/// ends and the roots of p′ (p of degree ≤ `degree`).
pub(crate) fn peak_abs(c: &Poly, degree: usize, h: f64) -> (f64, f64) {
    let mut best = (eval(c, 0.0).abs(), 0.0);
    let mut consider = |tau: f64| {
        let v = eval(c, tau).abs();
        if v > best.0 {
            best = (v, tau);
        }
    };
    consider(h);
    let mut critical = [0.0; 5];
    let n = roots_in(
        &derivative(c),
        degree.saturating_sub(1),
        0.0,
        h,
        &mut critical,
    );
    for &tau in &critical[..n] {
        consider(tau);
    }
    best
}

/// The smallest and largest p(τ) over `[0, h]`.
pub(crate) fn range(c: &Poly, degree: usize, h: f64) -> (f64, f64) {
    let (mut min, mut max) = (eval(c, 0.0), eval(c, 0.0));
    let mut critical = [0.0; 5];
    let n = roots_in(
        &derivative(c),
        degree.saturating_sub(1),
        0.0,
        h,
        &mut critical,
    );
    for tau in critical[..n].iter().copied().chain(Some(h)) {
        let v = eval(c, tau);
        min = min.min(v);
        max = max.max(v);
    }
    (min, max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_of_a_quartic_with_four_real_roots() {
        // (τ − 0.1)(τ − 0.3)(τ − 0.55)(τ − 0.9)
        let r = [0.1, 0.3, 0.55, 0.9];
        let mut c: Poly = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        for &ri in &r {
            let mut next = [0.0; 6];
            for m in 0..5 {
                next[m + 1] += c[m];
                next[m] -= ri * c[m];
            }
            c = next;
        }
        let mut out = [0.0; 5];
        let n = roots_in(&c, 4, 0.0, 1.0, &mut out);
        assert_eq!(n, 4);
        for (found, expected) in out[..n].iter().zip(r) {
            assert!((found - expected).abs() < 1e-12, "{found} vs {expected}");
        }
    }

    #[test]
    fn a_cubic_with_a_double_root_reports_nothing_spurious() {
        // (τ − 0.5)² (τ + 3): a double root at 0.5 (not a sign change, so
        // possibly unreported: it is no extremum of the integral) and a
        // simple root outside [0, 1].
        let c: Poly = [0.75, 2.0, 2.0, 1.0, 0.0, 0.0];
        let mut out = [0.0; 5];
        let n = roots_in(&c, 3, 0.0, 1.0, &mut out);
        assert!(n <= 1);
        for &r in &out[..n] {
            assert!((r - 0.5).abs() < 1e-6, "{r}");
        }
    }

    #[test]
    fn peak_of_the_rest_to_rest_velocity_profile() {
        // v(s) = 30 s² − 60 s³ + 30 s⁴ peaks at s = 1/2 with 15/8.
        let v: Poly = [0.0, 0.0, 30.0, -60.0, 30.0, 0.0];
        let (peak, at) = peak_abs(&v, 4, 1.0);
        assert!((peak - 1.875).abs() < 1e-14);
        assert!((at - 0.5).abs() < 1e-12);
    }
}
