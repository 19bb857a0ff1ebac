//! Coulomb friction cones: the exact second-order cone and its linearisation
//! by m edges.

use std::f64::consts::PI;

use nalgebra::Vector3;

use crate::error::{check_non_negative, invalid, Result};
use crate::grasp::contact::tangent_basis;

/// The Coulomb friction cone ‖f_t‖ ≤ μ f_n of a contact with unit normal n,
/// where f_n = n·f and f_t = f − f_n n.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionCone {
    /// Friction coefficient μ ≥ 0.
    pub mu: f64,
}

impl FrictionCone {
    /// A cone with friction coefficient μ (finite, ≥ 0).
    pub fn new(mu: f64) -> Result<Self> {
        check_non_negative("friction coefficient μ", mu)?;
        Ok(Self { mu })
    }

    /// The margin μ f_n − ‖f_t‖ of force f at unit normal n: ≥ 0 inside the
    /// exact cone, < 0 outside.
    pub fn margin(&self, normal: &Vector3<f64>, force: &Vector3<f64>) -> f64 {
        let normal_force = normal.dot(force);
        let tangential = force - normal * normal_force;
        self.mu * normal_force - tangential.norm()
    }

    /// Whether f lies in the exact cone, up to `tolerance` (N):
    /// ‖f_t‖ ≤ μ f_n + tolerance and f_n ≥ −tolerance.
    pub fn contains(&self, normal: &Vector3<f64>, force: &Vector3<f64>, tolerance: f64) -> bool {
        normal.dot(force) >= -tolerance && self.margin(normal, force) >= -tolerance
    }

    /// The m edges of the inscribed pyramid, each with unit normal force:
    /// e_j = n + μ (cos θ_j t1 + sin θ_j t2), θ_j = 2πj/m, j = 0…m−1, with
    /// (t1, t2) from [`tangent_basis`]. Needs m ≥ 3 and a unit n.
    pub fn edges(&self, normal: &Vector3<f64>, edge_count: usize) -> Result<Vec<Vector3<f64>>> {
        check_edge_count(edge_count)?;
        let (t1, t2) = tangent_basis(normal);
        Ok((0..edge_count)
            .map(|j| {
                let theta = 2.0 * PI * j as f64 / edge_count as f64;
                normal + (t1 * theta.cos() + t2 * theta.sin()) * self.mu
            })
            .collect())
    }
}

/// m ≥ 3: fewer edges do not span a pyramid around the normal.
pub(crate) fn check_edge_count(edge_count: usize) -> Result<()> {
    if edge_count < 3 {
        Err(invalid(
            "friction cone edge count m",
            format!("{edge_count} < 3: a linearised cone needs at least 3 edges"),
        )
        .into())
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_lie_on_the_exact_cone_and_follow_the_angle_convention() {
        let cone = FrictionCone::new(0.5).unwrap();
        let n = Vector3::new(0.2, -0.4, 0.9).normalize();
        let (t1, t2) = tangent_basis(&n);
        let edges = cone.edges(&n, 6).unwrap();
        assert_eq!(edges.len(), 6);
        for (j, e) in edges.iter().enumerate() {
            assert!((n.dot(e) - 1.0).abs() < 1e-14);
            assert!(cone.margin(&n, e).abs() < 1e-14);
            let theta = 2.0 * PI * j as f64 / 6.0;
            assert!((t1.dot(e) - 0.5 * theta.cos()).abs() < 1e-14);
            assert!((t2.dot(e) - 0.5 * theta.sin()).abs() < 1e-14);
        }
        assert!(cone.contains(&n, &n, 0.0));
        assert!(!cone.contains(&n, &(n + t1), 1e-9));
        assert!(!cone.contains(&n, &(-n), 1e-9));
    }

    #[test]
    fn bad_cones_are_refused() {
        assert!(FrictionCone::new(-0.1).is_err());
        assert!(FrictionCone::new(f64::NAN).is_err());
        let e = FrictionCone::new(0.3)
            .unwrap()
            .edges(&Vector3::z(), 2)
            .unwrap_err()
            .to_string();
        assert!(e.contains("edge count"), "{e}");
    }
}
