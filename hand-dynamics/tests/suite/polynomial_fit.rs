//! Least-squares polynomial fits recover noise-free polynomials (any degree
//! up to 4, abscissae far from the origin) and, with noise, leave residuals
//! orthogonal to every power of x.

use hand_dynamics::actuator::{fit_polynomial, Polynomial};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn noise_free_polynomials_are_recovered(
        coefficients in prop::collection::vec(-2.0f64..2.0, 1..=5),
        centre in -800.0f64..800.0,
        spread in 0.5f64..400.0,
        extra in 0usize..12,
        jitter in prop::collection::vec(-0.3f64..0.3, 17),
    ) {
        let degree = coefficients.len() - 1;
        // Scale a_k by spread^-k so every term matters over the range.
        let truth = Polynomial::new(
            coefficients.iter().enumerate().map(|(k, a)| a / spread.powi(k as i32)).collect(),
        ).unwrap();
        let n = degree + 1 + extra;
        let x: Vec<f64> = (0..n)
            .map(|i| centre + spread * (2.0 * (i as f64 + jitter[i]) / n as f64 - 1.0))
            .collect();
        let y: Vec<f64> = x.iter().map(|&v| truth.eval(v)).collect();
        let fit = fit_polynomial(&x, &y, degree).unwrap();
        let scale = y.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
        for (&xi, &yi) in x.iter().zip(&y) {
            prop_assert!((fit.polynomial.eval(xi) - yi).abs() <= 1e-8 * scale,
                "degree {degree} at x = {xi}: {} vs {yi}", fit.polynomial.eval(xi));
        }
        prop_assert!(fit.rms_error <= 1e-8 * scale);
    }

    #[test]
    fn noisy_fit_residuals_are_orthogonal_to_the_powers(
        degree in 0usize..=3,
        noise in prop::collection::vec(-1.0f64..1.0, 12),
    ) {
        let x: Vec<f64> = (0..12).map(|i| 0.1 + 0.05 * i as f64).collect(); // currents in A
        let y: Vec<f64> = x.iter().zip(&noise).map(|(v, e)| 3.0 * v - 1.0 + 0.1 * e).collect();
        let fit = fit_polynomial(&x, &y, degree).unwrap();
        for k in 0..=degree {
            let dot: f64 = x.iter().zip(&fit.residuals).map(|(v, r)| v.powi(k as i32) * r).sum();
            prop_assert!(dot.abs() < 1e-10, "power {k}: {dot}");
        }
        prop_assert!(fit.r_squared <= 1.0 + 1e-12);
    }
}
