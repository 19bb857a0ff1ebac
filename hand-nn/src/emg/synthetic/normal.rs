//! Standard normal deviates from any [`rand::Rng`] (Marsaglia's polar
//! method), so the generator needs no distribution crate and stays
//! reproducible bit for bit for a given ChaCha stream.

use rand::Rng;

/// One N(0, 1) deviate by Marsaglia's polar method: draw u, v uniform on
/// (−1, 1) until s = u² + v² ∈ (0, 1), return u·√(−2 ln s / s).
/// (The second deviate v·√(−2 ln s / s) is discarded, so each call consumes
/// a whole number of draws and the result does not depend on call history.)
pub fn standard_normal<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    loop {
        let u: f64 = 2.0 * rng.random::<f64>() - 1.0;
        let v: f64 = 2.0 * rng.random::<f64>() - 1.0;
        let s = u * u + v * v;
        if s > 0.0 && s < 1.0 {
            return u * (-2.0 * s.ln() / s).sqrt();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn moments_are_those_of_a_standard_normal() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| standard_normal(&mut rng)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        let kurt = xs.iter().map(|x| (x - mean).powi(4)).sum::<f64>() / n as f64 / (var * var);
        // standard errors: mean 1/√n ≈ 0.0022, variance √(2/n) ≈ 0.0032
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.015, "{var}");
        assert!((kurt - 3.0).abs() < 0.08, "{kurt}");
        let within_1 = xs.iter().filter(|x| x.abs() < 1.0).count() as f64 / n as f64;
        assert!((within_1 - 0.682_689).abs() < 0.005, "{within_1}");
    }
}
