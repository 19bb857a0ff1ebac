//! Samples of a finger, the RPCL bases on them and the least-squares fit of
//! the nominal D_x, C_x, G_x on those bases (the optional initial weights
//! and the scale of the projection radii).

use hand_dynamics::DynamicsData;
use hand_kinematics::Model;
use hand_nn::least_squares;
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::basis::GaussianBasis;
use super::config::RbfBasisConfig;
use super::task::{largest_eigenvalue, Task};

/// Samples with λ_max(D_x) above this multiple of the median are left out
/// of the bases and the fit.
pub(crate) const WELL_CONDITIONED: f64 = 4.0;
use super::{C, D, G};
use crate::error::{invalid, Result};

/// Bases and the nominal fit of one finger.
pub(crate) struct Fit {
    pub(crate) q_basis: GaussianBasis,
    pub(crate) z_basis: GaussianBasis,
    /// Θ, A, B in the layout of the controller (network ij contiguous).
    pub(crate) weights: [Vec<f64>; 3],
    /// Largest |entry| of the D_x, C_x, G_x targets.
    target_max: [f64; 3],
    /// λ_max(D_x) of every posture sample.
    #[cfg(test)]
    sizes: Vec<f64>,
}

impl Fit {
    /// Projection radii R = `factor` × Y_max √(outputs × units) per
    /// network, with Y_max the largest |entry| of the nominal targets over
    /// the samples: a weight matrix that reproduces a function bounded by
    /// Y_max on Gaussians that sum to ≳ 1 has entries of about Y_max, so R
    /// leaves room for a plant `factor` times larger than the nominal (a
    /// payload, a mass error). A term whose nominal target vanishes (no
    /// gravity in a horizontal task) takes D's Y_max × 9.81 (G) or
    /// × `velocity_range` (C), the size of such a term for that inertia.
    pub(crate) fn radii(&self, factor: f64, velocity_range: f64) -> [f64; 3] {
        let [d, c, g] = self.target_max;
        let d = d.max(f64::MIN_POSITIVE);
        let c = c.max(d * velocity_range);
        let g = g.max(d * 9.81);
        let size = |w: &Vec<f64>| (w.len() as f64).sqrt();
        [
            factor * d * size(&self.weights[D]),
            factor * c * size(&self.weights[C]),
            factor * g * size(&self.weights[G]),
        ]
    }
}

/// Samples postures (and states) of the finger's coordinates inside their
/// limits (others at neutral), drops singular ones, runs RPCL for ξ(q) and
/// ζ(q, q̇), and fits the nominal terms by ridge-regularised least squares
/// (`hand_nn::least_squares` on [Φ; √μ 1] W = [Y; 0], μ = 10⁻⁶ tr(ΦᵀΦ)/k,
/// which keeps overlapping Gaussians from cancelling with huge weights).
pub(crate) fn fit(
    model: &Model,
    task: &mut Task,
    coords: &[usize],
    m: usize,
    config: &RbfBasisConfig,
    seed: u64,
) -> Result<Fit> {
    let k = coords.len();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut data = DynamicsData::new(model);
    let (lower, upper): (Vec<f64>, Vec<f64>) = coords
        .iter()
        .map(|&c| {
            let l = model.coordinates()[c].limits;
            let (lo, hi) = (
                l.lower.max(-std::f64::consts::PI),
                l.upper.min(std::f64::consts::PI),
            );
            let pad = config.margin * (hi - lo);
            (lo + pad, hi - pad)
        })
        .unzip();
    let mut q = model.neutral().as_slice().to_vec();
    let mut qd = vec![0.0; model.nq()];
    let (mut d, mut c, mut g) = (vec![0.0; m * m], vec![0.0; m * m], vec![0.0; m]);

    // Postures: D_x and G_x targets.
    let mut q_rows = Vec::new();
    let mut dg_rows = Vec::new();
    let mut q_size = Vec::new();
    let attempts = 4 * config.posture_samples;
    for _ in 0..attempts {
        if q_rows.len() == config.posture_samples {
            break;
        }
        for (a, &ci) in coords.iter().enumerate() {
            q[ci] = rng.random_range(lower[a]..=upper[a]);
        }
        qd.fill(0.0);
        if task
            .nominal(model, &mut data, coords, &q, &qd, (&mut d, &mut c, &mut g))
            .is_err()
        {
            continue;
        }
        q_rows.push(coords.iter().map(|&ci| q[ci]).collect::<Vec<_>>());
        dg_rows.push(d.iter().chain(&g).copied().collect::<Vec<_>>());
        q_size.push(largest_eigenvalue(&d, m));
    }
    // States: C_x targets.
    let mut z_rows = Vec::new();
    let mut c_rows = Vec::new();
    let mut z_size = Vec::new();
    let v = config.velocity_range;
    for _ in 0..4 * config.state_samples {
        if z_rows.len() == config.state_samples {
            break;
        }
        for (a, &ci) in coords.iter().enumerate() {
            q[ci] = rng.random_range(lower[a]..=upper[a]);
            qd[ci] = rng.random_range(-v..=v);
        }
        if task
            .nominal(model, &mut data, coords, &q, &qd, (&mut d, &mut c, &mut g))
            .is_err()
        {
            continue;
        }
        z_rows.push(
            coords
                .iter()
                .map(|&ci| q[ci])
                .chain(coords.iter().map(|&ci| qd[ci]))
                .collect::<Vec<_>>(),
        );
        c_rows.push(c.clone());
        z_size.push(largest_eigenvalue(&d, m));
    }
    // Near a singular posture of a tip task D_x ~ 1/σ_min(J)² blows up
    // (10⁴ kg on the seed finger at the edge of its range): such samples
    // would dominate the fit. Keep the well-conditioned workspace,
    // λ_max(D_x) ≤ WELL_CONDITIONED × the median.
    let keep = |rows: &mut Vec<Vec<f64>>, targets: &mut Vec<Vec<f64>>, size: &[f64]| {
        let mut sorted = size.to_vec();
        sorted.sort_by(|a, b| a.total_cmp(b));
        let limit = WELL_CONDITIONED * sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
        let mut i = 0;
        rows.retain(|_| {
            i += 1;
            size[i - 1] <= limit
        });
        let mut i = 0;
        targets.retain(|_| {
            i += 1;
            size[i - 1] <= limit
        });
    };
    keep(&mut q_rows, &mut dg_rows, &q_size);
    keep(&mut z_rows, &mut c_rows, &z_size);
    if q_rows.len() < 2 * config.posture_units || z_rows.len() < 2 * config.state_units {
        return Err(invalid(
            "RBF basis samples",
            format!(
                "only {} postures and {} states of {} and {} attempts are not singular",
                q_rows.len(),
                z_rows.len(),
                attempts,
                4 * config.state_samples
            ),
        )
        .into());
    }
    let to_matrix =
        |rows: &[Vec<f64>]| DMatrix::from_fn(rows.len(), rows[0].len(), |t, j| rows[t][j]);
    let (q_samples, z_samples) = (to_matrix(&q_rows), to_matrix(&z_rows));
    let q_basis = GaussianBasis::fit(
        "xi(q)",
        &q_samples,
        &lower,
        &upper,
        config.posture_units,
        config.overlap,
        seed,
    )?;
    let z_lower: Vec<f64> = lower.iter().copied().chain((0..k).map(|_| -v)).collect();
    let z_upper: Vec<f64> = upper.iter().copied().chain((0..k).map(|_| v)).collect();
    let z_basis = GaussianBasis::fit(
        "zeta(q, qd)",
        &z_samples,
        &z_lower,
        &z_upper,
        config.state_units,
        config.overlap,
        seed.wrapping_add(1),
    )?;

    let mut q_basis = q_basis;
    let mut z_basis = z_basis;
    let phi_q = design(&mut q_basis, &q_rows, k);
    let phi_z = design(&mut z_basis, &z_rows, k);
    let w_dg = ridge(&phi_q, &to_matrix(&dg_rows))?;
    let w_c = ridge(&phi_z, &to_matrix(&c_rows))?;
    // Columns of w_dg: D entries ij (m²) then G entries i (m).
    let (nx, nz) = (q_basis.len(), z_basis.len());
    let mut weights = [
        vec![0.0; m * m * nx],
        vec![0.0; m * m * nz],
        vec![0.0; m * nx],
    ];
    for ij in 0..m * m {
        for l in 0..nx {
            weights[D][ij * nx + l] = w_dg[(l, ij)];
        }
        for l in 0..nz {
            weights[C][ij * nz + l] = w_c[(l, ij)];
        }
    }
    for i in 0..m {
        for l in 0..nx {
            weights[G][i * nx + l] = w_dg[(l, m * m + i)];
        }
    }
    let largest = |rows: &[Vec<f64>], range: std::ops::Range<usize>| {
        rows.iter()
            .flat_map(|r| r[range.clone()].iter())
            .fold(0.0f64, |a, v| a.max(v.abs()))
    };
    let target_max = [
        largest(&dg_rows, 0..m * m),
        largest(&c_rows, 0..m * m),
        largest(&dg_rows, m * m..m * m + m),
    ];
    Ok(Fit {
        q_basis,
        z_basis,
        weights,
        target_max,
        #[cfg(test)]
        sizes: q_size,
    })
}

fn design(basis: &mut GaussianBasis, rows: &[Vec<f64>], k: usize) -> DMatrix<f64> {
    let mut phi = DMatrix::zeros(rows.len(), basis.len());
    let mut h = vec![0.0; basis.len()];
    for (t, row) in rows.iter().enumerate() {
        basis.evaluate(&row[..k], &row[k..], &mut h);
        for (l, v) in h.iter().enumerate() {
            phi[(t, l)] = *v;
        }
    }
    phi
}

fn ridge(phi: &DMatrix<f64>, y: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let (n, k) = phi.shape();
    let trace: f64 = phi.iter().map(|v| v * v).sum();
    let mu = (1e-6 * trace / k as f64).max(1e-300).sqrt();
    let mut a = DMatrix::zeros(n + k, k);
    a.view_mut((0, 0), (n, k)).copy_from(phi);
    for l in 0..k {
        a[(n + l, l)] = mu;
    }
    let mut b = DMatrix::zeros(n + k, y.ncols());
    b.view_mut((0, 0), (n, y.ncols())).copy_from(y);
    least_squares(&a, &b).map_err(|e| invalid("RBF least-squares fit", e.to_string()).into())
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;

    /// The ridge fit reproduces the nominal D_x and G_x (relative RMS error)
    /// at well-conditioned postures it was not fitted on. G_x is smooth (≈ 7 %
    /// RMS); D_x grows like 1/σ_min(J)² towards the singular
    /// edge of the range, which 20 Gaussians in 3-D follow only to ≈ 40 %
    /// RMS: the initial fit is a head start, the online law does the rest.
    #[test]
    fn nominal_fit_reproduces_the_task_dynamics_off_sample() {
        let model = hand_kinematics::builtin::seed_finger_coupled().unwrap();
        let coords = model.fingers()[0].coordinates.clone();
        let mut task = Task::new(&model, 0).unwrap();
        let config = RbfBasisConfig::default();
        let mut fit = fit(&model, &mut task, &coords, 3, &config, 3).unwrap();
        let mut sizes: Vec<f64> = fit.sizes.clone();
        sizes.sort_by(|a, b| a.total_cmp(b));
        let median = sizes[sizes.len() / 2];
        let mut tested = 0;
        let mut rng = ChaCha8Rng::seed_from_u64(99);
        let mut data = DynamicsData::new(&model);
        let (mut d, mut c, mut g) = (vec![0.0; 9], vec![0.0; 9], vec![0.0; 3]);
        let mut q = vec![0.0; 3];
        let (nx, mut xi) = (fit.q_basis.len(), vec![0.0; fit.q_basis.len()]);
        let (mut worst_d, mut worst_g, mut scale_d, mut scale_g) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for _ in 0..50 {
            for (a, &ci) in coords.iter().enumerate() {
                let l = model.coordinates()[ci].limits;
                q[a] = rng.random_range(
                    l.lower + 0.2 * (l.upper - l.lower)..l.upper - 0.2 * (l.upper - l.lower),
                );
            }
            task.nominal(
                &model,
                &mut data,
                &coords,
                &q,
                &[0.0; 3],
                (&mut d, &mut c, &mut g),
            )
            .unwrap();
            if largest_eigenvalue(&d, 3) > 2.0 * median {
                continue;
            }
            tested += 1;
            fit.q_basis.evaluate(&q, &[], &mut xi);
            for ij in 0..9 {
                let est: f64 = (0..nx).map(|l| fit.weights[D][ij * nx + l] * xi[l]).sum();
                worst_d += (est - d[ij]).powi(2);
                scale_d += d[ij].powi(2);
            }
            for i in 0..3 {
                let est: f64 = (0..nx).map(|l| fit.weights[G][i * nx + l] * xi[l]).sum();
                worst_g += (est - g[i]).powi(2);
                scale_g += g[i].powi(2);
            }
        }
        assert!(tested > 20, "{tested} well-conditioned postures");
        let (worst_d, worst_g) = ((worst_d / scale_d).sqrt(), (worst_g / scale_g).sqrt());
        assert!(worst_d < 0.5, "relative RMS D_x fit error {worst_d}");
        assert!(worst_g < 0.1, "relative RMS G_x fit error {worst_g}");
    }
}
