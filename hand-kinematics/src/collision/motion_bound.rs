//! How far any point of a geometry can move along a straight joint-space
//! segment: the bound behind the conservative advancement of
//! [`super::CollisionModel::check_trajectory`].
//!
//! Along q(s) = q_a + s (q_b − q_a), θ_j(s) is linear too (θ_j = ratio_j q_c + offset_j),
//! and a point p of a geometry on body B moves with
//! ṗ = Σ_{j ∈ chain(B)} θ̇_j · (ẑ_j × (p − o_j)) (revolute) or θ̇_j ẑ_j (prismatic), so
//!
//! ‖p(s₁) − p(s₀)‖ ≤ |s₁ − s₀| · Σ_j |θ_j(b) − θ_j(a)| · r_j,
//!
//! with r_j = 1 for a prismatic joint and, for a revolute joint, any bound on
//! the distance from joint j's axis to the geometry over the segment:
//! r_j = Σ_{k after j in the chain} (‖t_k‖ + [k prismatic] max|θ_k|) + ‖c‖ + ρ,
//! where t_k is joint k's placement offset, (c, ρ) the geometry's bounding
//! sphere in its body frame and max|θ_k| = max(|θ_k(a)|, |θ_k(b)|). The static
//! part is computed once per model; couplings enter through θ (|ratio|).

use super::collision_geometry::CollisionGeometry;
use crate::joint::JointKind;
use crate::model::Model;

/// One joint of the chain carrying a geometry.
#[derive(Debug, Clone)]
struct ChainLink {
    joint: usize,
    kind: JointKind,
    /// Σ ‖t_k‖ over the later joints + ‖c‖ + ρ (revolute radius without the
    /// prismatic travel).
    static_radius: f64,
    /// Prismatic joints after this one in the chain.
    prismatic_after: Vec<usize>,
}

/// The per-geometry chains, computed once per model.
#[derive(Debug, Clone)]
pub(crate) struct MotionBounds {
    chains: Vec<Vec<ChainLink>>,
}

impl MotionBounds {
    pub(crate) fn new(model: &Model, geometries: &[CollisionGeometry]) -> Self {
        let joints = model.joints();
        let chains = geometries
            .iter()
            .map(|g| {
                let chain = model.chain_to(g.parent);
                let reach = g.bounding_center.norm() + g.shape.bounding_radius;
                chain
                    .iter()
                    .enumerate()
                    .map(|(i, &j)| {
                        let later = &chain[i + 1..];
                        ChainLink {
                            joint: j,
                            kind: joints[j].kind,
                            static_radius: reach
                                + later
                                    .iter()
                                    .map(|&k| joints[k].placement.translation.vector.norm())
                                    .sum::<f64>(),
                            prismatic_after: later
                                .iter()
                                .copied()
                                .filter(|&k| joints[k].kind == JointKind::Prismatic)
                                .collect(),
                        }
                    })
                    .collect()
            })
            .collect();
        Self { chains }
    }

    /// Bound on the displacement of any point of geometry `g` per unit of the
    /// segment parameter s, between physical joint positions `theta_a` and
    /// `theta_b` (length nj): Σ_j |Δθ_j| r_j. O(chain length²), no allocation.
    pub(crate) fn rate(&self, g: usize, theta_a: &[f64], theta_b: &[f64]) -> f64 {
        self.chains[g]
            .iter()
            .map(|link| {
                let delta = (theta_b[link.joint] - theta_a[link.joint]).abs();
                match link.kind {
                    JointKind::Prismatic => delta,
                    JointKind::Revolute => {
                        let travel: f64 = link
                            .prismatic_after
                            .iter()
                            .map(|&k| theta_a[k].abs().max(theta_b[k].abs()))
                            .sum();
                        delta * (link.static_radius + travel)
                    }
                }
            })
            .sum()
    }
}
