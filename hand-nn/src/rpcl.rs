//! Rival-Penalized Competitive Learning (RPCL) of RBF centres and widths,
//! with frequency-sensitive distances and pruning of driven-away units.

use hand_check::InputError;
use nalgebra::{DMatrix, DVector};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::error::{check_finite, NnError, Result};
use crate::rbf::RbfNetwork;

/// Parameters of [`rpcl`]. Lengths are in the units of the data. Start from
/// `Default` and set the fields.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct RpclConfig {
    /// Number of units to start with (more than the expected clusters).
    pub initial_units: usize,
    /// Winner learning rate α_c ∈ (0, 1).
    pub winner_rate: f64,
    /// Rival de-learning rate α_r ∈ (0, α_c].
    pub rival_rate: f64,
    /// Width learning rate η > 0 of b_q ← b_q + η(‖y − c_q‖² − b_q²).
    /// The update is a contraction only while η·b < 1 (units of 1/length).
    pub width_rate: f64,
    /// Lower bound b_min > 0 that keeps every width positive.
    pub min_width: f64,
    /// Maximum number of passes over the data.
    pub max_epochs: usize,
    /// A unit winning fewer than this fraction of the samples in an epoch has
    /// been driven away and is pruned (e.g. 0.02).
    pub min_win_fraction: f64,
    /// A unit whose centre leaves the data's bounding box enlarged by this
    /// fraction of its extent on each side is pruned (e.g. 0.1).
    pub boundary_margin: f64,
    /// The rival-penalised phase ends once this many consecutive epochs have
    /// pruned nothing (the number of units has settled).
    pub settle_epochs: usize,
    /// Epochs of the refinement phase that follows: plain winner-take-all
    /// (α_r = 0, no conscience) with rates α_c/(e+1) and η/(e+1) in its epoch
    /// e = 0, 1, …, which removes the outward bias that rival penalisation
    /// leaves on the surviving centres.
    pub refine_epochs: usize,
    /// Seed of the initial centres and of the sample order.
    pub seed: u64,
}

impl Default for RpclConfig {
    fn default() -> Self {
        Self {
            initial_units: 10,
            winner_rate: 0.05,
            rival_rate: 0.01,
            width_rate: 0.05,
            min_width: 1e-6,
            max_epochs: 500,
            min_win_fraction: 0.02,
            boundary_margin: 0.5,
            settle_epochs: 50,
            refine_epochs: 30,
            seed: 0,
        }
    }
}

impl RpclConfig {
    /// Checks every parameter; the error names the offending one.
    pub fn validate(&self) -> Result<()> {
        let bad = |what: &str, reason: String| {
            Err(NnError::Input(InputError::InvalidParameter {
                what: format!("RPCL {what}"),
                reason,
            }))
        };
        if self.initial_units == 0 {
            return bad("initial_units", "must be at least 1".into());
        }
        if !(self.winner_rate > 0.0 && self.winner_rate < 1.0) {
            return bad(
                "winner_rate α_c",
                format!("must be in (0, 1), got {}", self.winner_rate),
            );
        }
        if !(self.rival_rate > 0.0 && self.rival_rate <= self.winner_rate) {
            return bad(
                "rival_rate α_r",
                format!(
                    "must be in (0, α_c = {}] (standard RPCL: rival rate ≤ winner rate), got {}",
                    self.winner_rate, self.rival_rate
                ),
            );
        }
        if !(self.width_rate > 0.0 && self.width_rate < 1.0) {
            return bad(
                "width_rate η",
                format!("must be in (0, 1), got {}", self.width_rate),
            );
        }
        if !(self.min_width > 0.0 && self.min_width.is_finite()) {
            return bad(
                "min_width",
                format!("must be finite and > 0, got {}", self.min_width),
            );
        }
        if self.max_epochs == 0 {
            return bad("max_epochs", "must be at least 1".into());
        }
        if !(0.0..1.0).contains(&self.min_win_fraction) {
            return bad(
                "min_win_fraction",
                format!("must be in [0, 1), got {}", self.min_win_fraction),
            );
        }
        if !(self.boundary_margin >= 0.0 && self.boundary_margin.is_finite()) {
            return bad(
                "boundary_margin",
                format!("must be finite and ≥ 0, got {}", self.boundary_margin),
            );
        }
        if self.settle_epochs == 0 {
            return bad("settle_epochs", "must be at least 1".into());
        }
        Ok(())
    }
}

/// What [`rpcl`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct RpclResult {
    /// Surviving centres, one per column (n×k).
    pub centres: DMatrix<f64>,
    /// Their widths b_i > 0.
    pub widths: DVector<f64>,
    /// Samples won by each surviving unit in the last epoch.
    pub wins: Vec<usize>,
    /// Epochs run in the rival-penalised phase (refinement not counted).
    pub epochs: usize,
    /// Units pruned.
    pub pruned: usize,
    /// Whether the number of units settled before `max_epochs`.
    pub converged: bool,
}

impl RpclResult {
    /// Number of surviving units k.
    pub fn n_units(&self) -> usize {
        self.centres.ncols()
    }

    /// An RBF network with these centres, widths κ·b_i and zero output
    /// weights. RPCL widths converge to the RMS radius of each unit's region
    /// (b² = E‖y − c‖²): right for well-separated clusters (κ = 1), but about a
    /// third of the centre spacing on space-filling data, where a smooth
    /// interpolant needs overlapping units (κ ≈ 3–4).
    pub fn to_network(&self, n_outputs: usize, overlap: f64) -> Result<RbfNetwork> {
        if !(overlap > 0.0 && overlap.is_finite()) {
            return Err(NnError::Input(InputError::InvalidParameter {
                what: "RBF width overlap factor κ".into(),
                reason: format!("must be finite and > 0, got {overlap}"),
            }));
        }
        RbfNetwork::new(self.centres.clone(), &self.widths * overlap, n_outputs)
    }
}

struct Unit {
    centre: Vec<f64>,
    width: f64,
    /// Cumulative wins n_i (starts at 1) for the conscience factor.
    count: f64,
    epoch_wins: usize,
}

/// Rival-Penalized Competitive Learning on the rows of `data` (N×n).
///
/// Start: `initial_units` centres at distinct random samples (seeded), widths
/// b_i = RMS distance of the data to its mean, counts n_i = 1. Each epoch
/// visits the samples in a seeded random order; for a sample y:
///
/// 1. frequency-sensitive distances β_i = γ_i ‖y − c_i‖², γ_i = n_i / Σ_j n_j;
///    winner q = argmin β_i, rival l = argmin_{i≠q} β_i;
/// 2. c_q ← c_q + α_c (y − c_q),  c_l ← c_l − α_r (y − c_l),  n_q ← n_q + 1;
/// 3. b_q ← max(b_min, b_q + η(‖y − c_q‖² − b_q²)) (the paper's width rule,
///    applied to the unit that represents y; the floor b_min keeps b_q > 0,
///    which the raw rule would violate whenever η(b_q² − ‖y − c_q‖²) ≥ b_q).
///    Its fixed point is b_q² = E‖y − c_q‖² over the samples the unit wins.
///
/// After each epoch, units that won fewer than `min_win_fraction`·N samples
/// or whose centre left the enlarged bounding box of the data are pruned
/// (at least one unit always survives). The phase ends after
/// `settle_epochs` epochs without pruning (or `max_epochs`); a refinement
/// phase of `refine_epochs` winner-only epochs with decaying rates follows.
///
/// ```
/// use hand_nn::{rpcl, RpclConfig};
/// use nalgebra::DMatrix;
/// // two tight groups of points on a line, learnt with 6 units
/// let data = DMatrix::from_fn(200, 1, |t, _| {
///     let jitter = ((t * 7919) % 101) as f64 / 1000.0;
///     if t % 2 == 0 { jitter } else { 1.0 + jitter }
/// });
/// let mut config = RpclConfig::default();
/// config.initial_units = 6;
/// config.seed = 1;
/// let found = rpcl(&data, &config).unwrap();
/// assert_eq!(found.n_units(), 2);
/// ```
///
/// # Reading of the learning rates
///
/// The source paper states 0 < α_c ≤ α_r < 1 (rival rate at least the winner
/// rate). Taken literally, every sample pushes the runner-up away at least as
/// hard as it pulls the winner, so the units of a genuinely occupied cluster
/// repel each other out of it and the centres oscillate or leave the data.
/// Xu, Krzyżak & Oja (1993), who introduced RPCL, use a de-learning rate much
/// smaller than the learning rate (α_r ≪ α_c, typically α_r ≈ α_c/10 or less):
/// the winner converges to its cluster while the rival is nudged away only
/// slightly per sample, so only units *without* a cluster of their own are
/// eventually driven out. We implement that standard reading and require
/// 0 < α_r ≤ α_c < 1 ([`RpclConfig::validate`] rejects the other order).
///
/// The defaults α_c = 0.05, α_r = 0.01 (α_r = α_c/5) were chosen on seeded
/// mixtures of 3 and 5 clusters started with 8 and 10 units (40 seeds, all
/// correct): with α_r = α_c/10 the conscience kept two or three units
/// sharing one cluster in a stable split for hundreds of epochs, and with
/// α_r = 2α_c/5 a unit that owned a cluster was sometimes expelled.
pub fn rpcl(data: &DMatrix<f64>, config: &RpclConfig) -> Result<RpclResult> {
    config.validate()?;
    let (n_samples, dim) = data.shape();
    if dim == 0 {
        return Err(NnError::Input(InputError::InvalidParameter {
            what: "RPCL data".into(),
            reason: "has no columns".into(),
        }));
    }
    if n_samples < config.initial_units {
        return Err(NnError::InsufficientData {
            what: "RPCL".into(),
            reason: format!(
                "{n_samples} samples for {} initial units",
                config.initial_units
            ),
        });
    }
    check_finite("RPCL data", data.as_slice())?;

    let samples: Vec<Vec<f64>> = (0..n_samples)
        .map(|t| data.row(t).iter().copied().collect())
        .collect();
    let lo: Vec<f64> = data.column_iter().map(|c| c.min()).collect();
    let hi: Vec<f64> = data.column_iter().map(|c| c.max()).collect();
    let mean: Vec<f64> = data.column_iter().map(|c| c.mean()).collect();
    let spread = (samples.iter().map(|y| dist2(y, &mean)).sum::<f64>() / n_samples as f64)
        .sqrt()
        .max(config.min_width);
    let box_lo: Vec<f64> = lo
        .iter()
        .zip(&hi)
        .map(|(a, b)| a - config.boundary_margin * (b - a))
        .collect();
    let box_hi: Vec<f64> = lo
        .iter()
        .zip(&hi)
        .map(|(a, b)| b + config.boundary_margin * (b - a))
        .collect();

    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let start = rand::seq::index::sample(&mut rng, n_samples, config.initial_units);
    let mut units: Vec<Unit> = start
        .iter()
        .map(|t| Unit {
            centre: samples[t].clone(),
            width: spread,
            count: 1.0,
            epoch_wins: 0,
        })
        .collect();

    let mut order: Vec<usize> = (0..n_samples).collect();
    let mut pruned = 0;
    let mut converged = false;
    let mut epochs = 0;
    let mut quiet = 0;
    let min_wins = config.min_win_fraction * n_samples as f64;
    while epochs < config.max_epochs {
        epochs += 1;
        order.shuffle(&mut rng);
        for u in units.iter_mut() {
            u.epoch_wins = 0;
        }
        for &t in &order {
            let y = &samples[t];
            if units.len() == 1 {
                step_winner(&mut units[0], y, config.winner_rate, config);
                continue;
            }
            let total: f64 = units.iter().map(|u| u.count).sum();
            let (q, l) = winner_and_rival(&units, y, |u| u.count / total);
            step_winner(&mut units[q], y, config.winner_rate, config);
            for (c, yi) in units[l].centre.iter_mut().zip(y) {
                *c -= config.rival_rate * (yi - *c);
            }
        }
        let before = units.len();
        let mut keep: Vec<bool> = units
            .iter()
            .map(|u| {
                let inside = u
                    .centre
                    .iter()
                    .zip(box_lo.iter().zip(&box_hi))
                    .all(|(c, (a, b))| *c >= *a && *c <= *b);
                inside && u.epoch_wins as f64 >= min_wins
            })
            .collect();
        if !keep.iter().any(|&k| k) {
            // Never prune the last unit: keep the most frequent winner.
            let best = (0..units.len())
                .max_by_key(|&i| units[i].epoch_wins)
                .unwrap_or(0);
            keep[best] = true;
        }
        let mut flags = keep.into_iter();
        units.retain(|_| flags.next().unwrap_or(true));
        pruned += before - units.len();
        quiet = if before == units.len() { quiet + 1 } else { 0 };
        if quiet >= config.settle_epochs {
            converged = true;
            break;
        }
    }

    for e in 0..config.refine_epochs {
        let rate = config.winner_rate / (e as f64 + 1.0);
        let width_rate = config.width_rate / (e as f64 + 1.0);
        let refine = RpclConfig {
            width_rate,
            ..config.clone()
        };
        order.shuffle(&mut rng);
        for u in units.iter_mut() {
            u.epoch_wins = 0;
        }
        for &t in &order {
            let y = &samples[t];
            let (q, _) = winner_and_rival(&units, y, |_| 1.0);
            step_winner(&mut units[q], y, rate, &refine);
        }
    }

    let k = units.len();
    let centres = DMatrix::from_fn(dim, k, |j, i| units[i].centre[j]);
    let widths = DVector::from_iterator(k, units.iter().map(|u| u.width));
    let wins = units.iter().map(|u| u.epoch_wins).collect();
    Ok(RpclResult {
        centres,
        widths,
        wins,
        epochs,
        pruned,
        converged,
    })
}

/// Indices of the smallest and second-smallest γ_i ‖y − c_i‖² (the second is
/// `usize::MAX` when there is a single unit).
fn winner_and_rival(units: &[Unit], y: &[f64], gamma: impl Fn(&Unit) -> f64) -> (usize, usize) {
    let (mut q, mut l) = (0, usize::MAX);
    let (mut bq, mut bl) = (f64::INFINITY, f64::INFINITY);
    for (i, u) in units.iter().enumerate() {
        let beta = gamma(u) * dist2(y, &u.centre);
        if beta < bq {
            (l, bl) = (q, bq);
            (q, bq) = (i, beta);
        } else if beta < bl {
            (l, bl) = (i, beta);
        }
    }
    (q, l)
}

fn step_winner(unit: &mut Unit, y: &[f64], rate: f64, config: &RpclConfig) {
    for (c, yi) in unit.centre.iter_mut().zip(y) {
        *c += rate * (yi - *c);
    }
    let d2 = dist2(y, &unit.centre);
    let b = unit.width;
    unit.width = (b + config.width_rate * (d2 - b * b)).max(config.min_width);
    unit.count += 1.0;
    unit.epoch_wins += 1;
}

fn dist2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}
