//! Collision shapes in the form the page draws them: the primitives as they
//! are, convex hulls as triangle meshes.

use hand_check::invalid;
use hand_kinematics::mesh::TriangleMesh;
use hand_kinematics::Shape;
use parry3d_f64::math::Vector;
use parry3d_f64::transformation::try_convex_hull;
use serde::Serialize;

use crate::error::{Result, ViewError};

/// A shape of the page, in its own frame (metres). Capsules and cylinders
/// run along local z.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ViewShape {
    /// Points within `radius` of the segment z ∈ [−half_length, half_length].
    Capsule {
        /// Half the length of the axis segment.
        half_length: f64,
        /// Distance of the surface from the segment.
        radius: f64,
    },
    /// Box of half edge lengths `half_extents`.
    Box {
        /// Half the edge lengths along x, y, z.
        half_extents: [f64; 3],
    },
    /// Sphere at the origin.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// Cylinder along z from −half_length to half_length.
    Cylinder {
        /// Half the length along z.
        half_length: f64,
        /// Radius.
        radius: f64,
    },
    /// Triangle mesh (counter-clockwise triangles seen from outside).
    Mesh {
        /// Vertex coordinates as x, y, z triples.
        vertices: Vec<f64>,
        /// Vertex indices, three per triangle.
        triangles: Vec<u32>,
    },
}

impl ViewShape {
    /// The view of a triangle mesh.
    pub fn from_mesh(mesh: &TriangleMesh) -> Self {
        Self::Mesh {
            vertices: mesh.vertices.iter().flat_map(|v| [v.x, v.y, v.z]).collect(),
            triangles: mesh.triangles.iter().flatten().copied().collect(),
        }
    }

    /// The view of `shape`, called `name` in errors; a convex hull becomes
    /// the triangles of the hull of its vertices (parry). A dimension that
    /// is not finite and positive, and vertices that span no volume, are an
    /// `Err` naming the shape.
    pub fn new(name: &str, shape: &Shape) -> Result<Self> {
        shape.check_dimensions(name)?;
        Ok(match shape {
            Shape::Capsule {
                half_length,
                radius,
            } => Self::Capsule {
                half_length: *half_length,
                radius: *radius,
            },
            Shape::Cuboid { half_extents } => Self::Box {
                half_extents: [half_extents.x, half_extents.y, half_extents.z],
            },
            Shape::Sphere { radius } => Self::Sphere { radius: *radius },
            Shape::Cylinder {
                half_length,
                radius,
            } => Self::Cylinder {
                half_length: *half_length,
                radius: *radius,
            },
            Shape::ConvexHull { vertices } => {
                let points: Vec<Vector> = vertices
                    .iter()
                    .map(|p| Vector::new(p.x, p.y, p.z))
                    .collect();
                let (hull, triangles) = try_convex_hull(&points).map_err(|e| {
                    ViewError::from(invalid(
                        format!("convex hull of shape `{name}`"),
                        format!("{e:?} ({} vertices)", vertices.len()),
                    ))
                })?;
                Self::Mesh {
                    vertices: hull.iter().flat_map(|v| [v.x, v.y, v.z]).collect(),
                    triangles: triangles.into_iter().flatten().collect(),
                }
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    #[test]
    fn a_hull_keeps_its_corners_and_drops_inner_points() {
        let mut vertices: Vec<Point3<f64>> = (0..8)
            .map(|k| {
                let bit = |b: usize| if k & (1 << b) != 0 { 0.01 } else { -0.01 };
                Point3::new(bit(0), bit(1), bit(2))
            })
            .collect();
        vertices.push(Point3::origin());
        let Ok(ViewShape::Mesh {
            vertices,
            triangles,
        }) = ViewShape::new("cube", &Shape::ConvexHull { vertices })
        else {
            panic!("a hull is a mesh");
        };
        assert_eq!(vertices.len(), 8 * 3);
        assert_eq!(triangles.len(), 12 * 3);
        assert!(vertices.iter().all(|v| v.abs() == 0.01));
    }

    #[test]
    fn a_flat_hull_is_an_error_naming_the_shape() {
        let vertices = vec![Point3::origin(), Point3::new(1.0, 0.0, 0.0)];
        let e = ViewShape::new("tip/collision0", &Shape::ConvexHull { vertices }).unwrap_err();
        assert!(e.to_string().contains("tip/collision0"), "{e}");
    }
}
