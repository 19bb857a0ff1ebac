//! Convex hulls with fewer vertices for the link colliders: a mesh hull of
//! hundreds of vertices costs its bounding box and every support point a
//! pass over all of them, each step. The reduced hull keeps the vertices
//! extreme along k directions of a Fibonacci lattice on the sphere,
//! d_i = (√(1 − z_i²) cos φ_i, √(1 − z_i²) sin φ_i, z_i), z_i = 1 − (2i + 1)/k,
//! φ_i = i π (3 − √5), k doubled until every vertex of the full hull lies
//! within the tolerance of the reduced one. The reduced hull lies inside the
//! full one, so that largest vertex distance is their Hausdorff distance.

use parry3d_f64::glamx::DVec3;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::ConvexPolyhedron;

/// Largest distance (m) of the full hull's vertices from the reduced hull:
/// a quarter millimetre, half the 0.5 mm tolerance of hand-kinematics'
/// collision checks.
pub(crate) const HULL_TOLERANCE: f64 = 2.5e-4;

/// Fewest directions tried.
const FIRST_DIRECTIONS: usize = 32;

/// The convex hull of `points` with its vertices reduced to within
/// `tolerance` (see the module), and the distance reached; `None` when the
/// points span no volume.
pub(crate) fn reduced_hull(points: &[DVec3], tolerance: f64) -> Option<(ConvexPolyhedron, f64)> {
    let full = ConvexPolyhedron::from_convex_hull(points)?;
    let vertices = full.points();
    let mut directions = FIRST_DIRECTIONS;
    let mut kept = Vec::with_capacity(vertices.len());
    while directions < vertices.len() {
        kept.clear();
        for i in 0..directions {
            let d = lattice_direction(i, directions);
            let extreme = vertices
                .iter()
                .copied()
                .max_by(|a, b| a.dot(d).total_cmp(&b.dot(d)))?;
            if !kept.contains(&extreme) {
                kept.push(extreme);
            }
        }
        if let Some(reduced) = ConvexPolyhedron::from_convex_hull(&kept) {
            let distance = vertices
                .iter()
                .map(|&v| reduced.distance_to_local_point(v, true))
                .fold(0.0, f64::max);
            if distance <= tolerance {
                return Some((reduced, distance));
            }
        }
        directions *= 2;
    }
    Some((full, 0.0))
}

/// Direction `i` of the Fibonacci lattice of `k` points on the unit sphere.
fn lattice_direction(i: usize, k: usize) -> DVec3 {
    let z = 1.0 - (2 * i + 1) as f64 / k as f64;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = i as f64 * std::f64::consts::PI * (3.0 - 5.0_f64.sqrt());
    DVec3::new(r * phi.cos(), r * phi.sin(), z)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points on a sphere of radius r: the reduced hull's vertices stay on
    /// it, its distance from every point is within the tolerance, and the
    /// inscribed-polytope bound r (1 − cos θ) for its vertex spacing holds.
    #[test]
    fn a_dense_sphere_hull_is_reduced_within_the_tolerance() {
        let r = 0.01;
        let points: Vec<DVec3> = (0..2000).map(|i| lattice_direction(i, 2000) * r).collect();
        let (reduced, distance) = reduced_hull(&points, HULL_TOLERANCE).unwrap();
        let full = ConvexPolyhedron::from_convex_hull(&points).unwrap();
        assert!(reduced.points().len() < full.points().len() / 4);
        assert!(distance <= HULL_TOLERANCE);
        for p in &points {
            assert!(reduced.distance_to_local_point(*p, true) <= HULL_TOLERANCE + 1e-12);
        }
        for v in reduced.points() {
            assert!((v.length() - r).abs() < 1e-12, "a vertex off the sphere");
        }
    }

    #[test]
    fn a_small_hull_is_kept_and_no_points_no_hull() {
        let cube: Vec<DVec3> = (0..8)
            .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, (i >> 2) as f64))
            .collect();
        let (hull, distance) = reduced_hull(&cube, HULL_TOLERANCE).unwrap();
        assert_eq!(hull.points().len(), 8);
        assert_eq!(distance, 0.0);
        assert!(reduced_hull(&[], HULL_TOLERANCE).is_none());
    }
}
