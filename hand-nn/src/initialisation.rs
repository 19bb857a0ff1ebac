//! Nguyen–Widrow initial weights, seeded and reproducible.

use hand_check::InputError;
use nalgebra::DVector;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{NnError, Result};
use crate::mlp::Architecture;

/// Initial parameters (layout of [`crate::Mlp`]) for `architecture` by the
/// Nguyen–Widrow rule as MATLAB's `initnw` applies it, drawn from a
/// `ChaCha8Rng` seeded with `seed`: the same seed gives the same vector bit
/// for bit on every platform.
///
/// For a layer of S neurons with R inputs and a bounded transfer function:
/// 1. β = 0.7 S^{1/R}; each row of W is drawn uniformly in [−1, 1]^R and
///    rescaled to Euclidean length β;
/// 2. b_j = β · (−1 + 2(j−1)/(S−1)) · sign(W_{j1}) (evenly spaced in
///    [−β, β]; b = 0 when S = 1), which spreads the neurons' active regions
///    over the input space (Nguyen & Widrow, IJCNN 1990);
/// 3. mapped onto the active net-input range [n₋, n₊] of the transfer function
///    ([−4, 4] sigmoid, [−2, 2] tanh, see
///    [`crate::Activation::active_input_range`]): W ← c W, b ← c b + m with
///    c = (n₊ − n₋)/2, m = (n₊ + n₋)/2;
/// 4. mapped from inputs in [−1, 1] to the actual input range [p₋, p₊]:
///    with c_i = 2/(p₊ − p₋), m_i = 1 − p₊ c_i: b ← b + W m, W ← W diag(c).
///
/// The input range of the first layer is `input_range` ((0, 1) for min–max
/// scaled inputs); that of a later layer is the output range of the previous
/// transfer function ([−1, 1] assumed after a linear layer). Layers with the
/// unbounded linear function get weights and biases uniform in [−1, 1], as
/// `initnw` does for `purelin`.
pub fn nguyen_widrow(
    architecture: &Architecture,
    input_range: (f64, f64),
    seed: u64,
) -> Result<DVector<f64>> {
    architecture.validate()?;
    let (lo, hi) = input_range;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: "Nguyen-Widrow input range".into(),
            reason: format!("({lo}, {hi}) is not a finite interval with lo < hi"),
        }));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut params = DVector::zeros(architecture.n_params());
    let mut range = (lo, hi);
    for (l, spec) in architecture.layers().iter().enumerate() {
        let r = architecture.layer_inputs(l);
        let s = spec.neurons;
        let offset = architecture.layer_offset(l);
        let block = &mut params.as_mut_slice()[offset..offset + s * (r + 1)];
        let (w, b) = block.split_at_mut(s * r);
        match spec.activation.active_input_range() {
            None => {
                for v in w.iter_mut().chain(b.iter_mut()) {
                    *v = rng.random_range(-1.0..=1.0);
                }
            }
            Some((n_lo, n_hi)) => {
                let beta = 0.7 * (s as f64).powf(1.0 / r as f64);
                for j in 0..s {
                    let row = &mut w[j * r..(j + 1) * r];
                    let norm = loop {
                        for v in row.iter_mut() {
                            *v = rng.random_range(-1.0..=1.0);
                        }
                        let n = row.iter().map(|v| v * v).sum::<f64>().sqrt();
                        if n > 1e-12 {
                            break n;
                        }
                    };
                    row.iter_mut().for_each(|v| *v *= beta / norm);
                    b[j] = if s == 1 {
                        0.0
                    } else {
                        beta * (-1.0 + 2.0 * j as f64 / (s - 1) as f64) * row[0].signum()
                    };
                }
                let (c, m) = (0.5 * (n_hi - n_lo), 0.5 * (n_hi + n_lo));
                w.iter_mut().for_each(|v| *v *= c);
                b.iter_mut().for_each(|v| *v = c * *v + m);
                let ci = 2.0 / (range.1 - range.0);
                let mi = 1.0 - range.1 * ci;
                for j in 0..s {
                    let row = &mut w[j * r..(j + 1) * r];
                    b[j] += row.iter().sum::<f64>() * mi;
                    row.iter_mut().for_each(|v| *v *= ci);
                }
            }
        }
        range = spec.activation.output_range().unwrap_or((-1.0, 1.0));
    }
    Ok(params)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::activation::Activation;
    use crate::mlp::{LayerSpec, Mlp};

    #[test]
    fn same_seed_same_bits_other_seed_differs() {
        let arch = Architecture::paper_default(8, 1).unwrap();
        let a = nguyen_widrow(&arch, (0.0, 1.0), 7).unwrap();
        let b = nguyen_widrow(&arch, (0.0, 1.0), 7).unwrap();
        let c = nguyen_widrow(&arch, (0.0, 1.0), 8).unwrap();
        assert!(a
            .iter()
            .zip(b.iter())
            .all(|(x, y)| x.to_bits() == y.to_bits()));
        assert_ne!(a, c);
    }

    #[test]
    fn hidden_neurons_are_spread_over_the_active_region() {
        // One input in [0, 1], 5 sigmoid neurons: the net input n_j = w_j x + b_j
        // crosses zero (the centre of the active region) inside [0, 1] for the
        // evenly spaced biases, and |w_j| = 2·4·β with β = 0.7·5.
        let arch = Architecture::new(
            1,
            &[LayerSpec::new(5, Activation::Sigmoid)],
            LayerSpec::new(1, Activation::Linear),
        )
        .unwrap();
        let p = nguyen_widrow(&arch, (0.0, 1.0), 3).unwrap();
        let beta = 0.7 * 5.0;
        for j in 0..5 {
            let (w, b) = (p[j], p[5 + j]);
            assert!((w.abs() - 8.0 * beta).abs() < 1e-12, "w = {w}");
            let centre = -b / w;
            assert!(
                (-1e-12..=1.0 + 1e-12).contains(&centre),
                "neuron {j} centred at {centre}"
            );
        }
        // Centres evenly spaced over [0, 1].
        let mut centres: Vec<f64> = (0..5).map(|j| -p[5 + j] / p[j]).collect();
        centres.sort_by(f64::total_cmp);
        for (k, c) in centres.iter().enumerate() {
            assert!((c - k as f64 / 4.0).abs() < 1e-12, "{centres:?}");
        }
        assert!(Mlp::new(arch, p).is_ok());
    }

    #[test]
    fn bad_range_is_named() {
        let arch = Architecture::paper_default(2, 1).unwrap();
        let e = nguyen_widrow(&arch, (1.0, 1.0), 0).unwrap_err();
        assert!(e.to_string().contains("input range"), "{e}");
    }
}
