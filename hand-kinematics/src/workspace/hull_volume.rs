//! Volume of the convex hull of a point cloud, through parry's quickhull.

use nalgebra::{Point3, Vector3};
use parry3d_f64::math::Vector3 as ParryVector;
use parry3d_f64::transformation::try_convex_hull;

/// Volume of the convex hull of `points` (m³): parry's hull, then
/// V = Σ_faces |(a − c) · ((b − c) × (d − c))| / 6 over the hull triangles
/// (a, b, d) with c the mean of the hull vertices, a point inside the hull,
/// so the face orientation does not matter. Fewer than 4 points, or a cloud
/// parry cannot close into a solid (flat or collinear, e.g. a one-joint
/// finger's arc), has volume 0.
pub(crate) fn convex_hull_volume(points: &[Point3<f64>]) -> f64 {
    if points.len() < 4 {
        return 0.0;
    }
    let converted: Vec<ParryVector> = points.iter().map(to_parry).collect();
    let Ok((vertices, triangles)) = try_convex_hull(&converted) else {
        return 0.0;
    };
    if vertices.is_empty() {
        return 0.0;
    }
    let vertices: Vec<Vector3<f64>> = vertices.iter().map(from_parry).collect();
    let centre = vertices.iter().sum::<Vector3<f64>>() / vertices.len() as f64;
    let six_v: f64 = triangles
        .iter()
        .map(|t| {
            let a = vertices[t[0] as usize] - centre;
            let b = vertices[t[1] as usize] - centre;
            let d = vertices[t[2] as usize] - centre;
            a.dot(&b.cross(&d)).abs()
        })
        .sum();
    six_v / 6.0
}

/// nalgebra → parry (glam) point; the only crossings of the two type
/// families in the workspace code are this function and [`from_parry`].
fn to_parry(p: &Point3<f64>) -> ParryVector {
    ParryVector::new(p.x, p.y, p.z)
}

/// parry (glam) → nalgebra vector.
fn from_parry(v: &ParryVector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn unit_cube_with_interior_points_has_volume_one() {
        let mut points = Vec::new();
        for i in 0..8 {
            points.push(Point3::new(
                (i & 1) as f64,
                ((i >> 1) & 1) as f64,
                ((i >> 2) & 1) as f64,
            ));
        }
        points.push(Point3::new(0.5, 0.5, 0.5));
        points.push(Point3::new(0.2, 0.7, 0.4));
        assert_relative_eq!(convex_hull_volume(&points), 1.0, epsilon = 1e-12);
    }

    #[test]
    fn tetrahedron_has_volume_a_sixth() {
        let points = [
            Point3::origin(),
            Point3::new(2.0, 0.0, 0.0),
            Point3::new(0.0, 3.0, 0.0),
            Point3::new(0.0, 0.0, 4.0),
        ];
        assert_relative_eq!(convex_hull_volume(&points), 4.0, epsilon = 1e-12);
    }

    #[test]
    fn flat_and_tiny_clouds_have_no_volume() {
        let arc: Vec<Point3<f64>> = (0..50)
            .map(|i| {
                let a = i as f64 * 0.05;
                Point3::new(a.cos(), a.sin(), 0.3)
            })
            .collect();
        assert!(convex_hull_volume(&arc).abs() < 1e-12);
        assert_eq!(convex_hull_volume(&arc[..3]), 0.0);
    }
}
