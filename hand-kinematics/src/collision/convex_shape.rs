//! A model [`Shape`] turned into a parry shape once, split into a *core* and
//! a *margin* so that spheres and capsules get exact signed distances.
//!
//! A sphere is a point inflated by its radius, a capsule a segment inflated by
//! its radius; boxes, cylinders and convex hulls are their own core with a zero
//! margin. For two such shapes with cores C₁, C₂ and margins r₁, r₂,
//! d(A, B) = d(C₁, C₂) − r₁ − r₂ whenever the cores are disjoint, which is
//! exact for penetrating spheres and capsules too.

use crate::Pose;
use hand_check::InputError;
use nalgebra::{Point3, Rotation3, Vector3};
use parry3d_f64::math::Vector;
use parry3d_f64::shape::{Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder, Segment, SupportMap};

use super::parry_conversion::point_to_parry;
use crate::error::{KinematicsError, Result};
use crate::geometry::{positive_dimension, Shape};

/// The parry form of one convex shape.
#[derive(Debug, Clone)]
pub(crate) enum ConvexShape {
    /// A sphere: core = its centre (a zero-radius ball).
    Sphere { full: Ball, core: Ball },
    /// A capsule along z: core = its axis segment.
    Capsule { full: Capsule },
    /// A box, its own core.
    Cuboid(Cuboid),
    /// A cylinder (parry's is along y; the correction pose turns it onto z).
    Cylinder(Cylinder),
    /// A convex hull, computed once.
    Hull(ConvexPolyhedron),
}

/// A converted shape with the pose correction from the model's shape frame to
/// parry's shape frame, and a bounding sphere in the model's shape frame.
#[derive(Debug, Clone)]
pub(crate) struct PreparedShape {
    pub(crate) shape: ConvexShape,
    /// Shape frame of parry in the model's shape frame.
    pub(crate) correction: Pose,
    /// Bounding sphere centre in the model's shape frame.
    pub(crate) bounding_center: Vector3<f64>,
    /// Bounding sphere radius.
    pub(crate) bounding_radius: f64,
}

impl PreparedShape {
    /// Converts `shape` (called `name` in messages). Costs O(1) for the
    /// primitives and O(n log n) for a convex hull of n vertices (the hull is
    /// computed here, once). Degenerate or non-finite input is an `Err` naming
    /// the shape.
    pub(crate) fn new(name: &str, shape: &Shape) -> Result<Self> {
        let identity = Pose::identity();
        Ok(match shape {
            Shape::Sphere { radius } => {
                let r = positive_dimension("radius", name, *radius, false)?;
                PreparedShape {
                    shape: ConvexShape::Sphere {
                        full: Ball::new(r),
                        core: Ball::new(0.0),
                    },
                    correction: identity,
                    bounding_center: Vector3::zeros(),
                    bounding_radius: r,
                }
            }
            Shape::Capsule {
                half_length,
                radius,
            } => {
                let h = positive_dimension("half_length", name, *half_length, true)?;
                let r = positive_dimension("radius", name, *radius, false)?;
                PreparedShape {
                    shape: ConvexShape::Capsule {
                        full: Capsule::new_z(h, r),
                    },
                    correction: identity,
                    bounding_center: Vector3::zeros(),
                    bounding_radius: h + r,
                }
            }
            Shape::Cuboid { half_extents } => {
                let mut he = [0.0; 3];
                for (k, (slot, value)) in he.iter_mut().zip(half_extents.iter()).enumerate() {
                    *slot = positive_dimension(&format!("half_extents[{k}]"), name, *value, false)?;
                }
                PreparedShape {
                    shape: ConvexShape::Cuboid(Cuboid::new(Vector::new(he[0], he[1], he[2]))),
                    correction: identity,
                    bounding_center: Vector3::zeros(),
                    bounding_radius: Vector3::from(he).norm(),
                }
            }
            Shape::Cylinder {
                half_length,
                radius,
            } => {
                let h = positive_dimension("half_length", name, *half_length, false)?;
                let r = positive_dimension("radius", name, *radius, false)?;
                // parry's cylinder axis is y; a quarter turn about x maps y onto z.
                let correction = Pose::from_parts(
                    nalgebra::Translation3::identity(),
                    Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
                );
                PreparedShape {
                    shape: ConvexShape::Cylinder(Cylinder::new(h, r)),
                    correction,
                    bounding_center: Vector3::zeros(),
                    bounding_radius: (h * h + r * r).sqrt(),
                }
            }
            Shape::ConvexHull { vertices } => {
                shape.check_dimensions(name)?;
                let points: Vec<Vector> = vertices.iter().map(point_to_parry).collect();
                let hull = if spans_volume(vertices) {
                    ConvexPolyhedron::from_convex_hull(&points)
                } else {
                    None
                };
                let hull = hull.ok_or_else(|| {
                    KinematicsError::Input(InputError::InvalidParameter {
                        what: format!("convex hull `{name}`"),
                        reason: format!(
                            "its {} vertices do not span a volume (need ≥ 4 non-coplanar points)",
                            vertices.len()
                        ),
                    })
                })?;
                let (center, radius) = bounding_sphere_of(vertices);
                PreparedShape {
                    shape: ConvexShape::Hull(hull),
                    correction: identity,
                    bounding_center: center,
                    bounding_radius: radius,
                }
            }
        })
    }
}

/// True when the points do not all lie on one plane: with p₀ the first
/// point, p₁ the farthest from it, p₂ the farthest from the line p₀p₁, some
/// point lies farther than 10⁻⁹ · diameter from the plane p₀p₁p₂.
fn spans_volume(vertices: &[Point3<f64>]) -> bool {
    let Some(p0) = vertices.first() else {
        return false;
    };
    let farthest = |f: &dyn Fn(&Point3<f64>) -> f64| {
        vertices
            .iter()
            .map(|v| (f(v), *v))
            .fold((0.0, *p0), |best, c| if c.0 > best.0 { c } else { best })
    };
    let (diameter, p1) = farthest(&|v| (v - p0).norm());
    if diameter <= 0.0 {
        return false;
    }
    let axis = (p1 - p0) / diameter;
    let (_, p2) = farthest(&|v| (v - p0).cross(&axis).norm());
    let normal = (p1 - p0).cross(&(p2 - p0));
    let n = normal.norm();
    if n <= 1e-18 * diameter * diameter {
        return false;
    }
    let (height, _) = farthest(&|v| ((v - p0).dot(&normal) / n).abs());
    height > 1e-9 * diameter
}

/// Centre of the axis-aligned box of `vertices` and the largest distance
/// from it to a vertex: a bounding sphere (not the smallest one).
fn bounding_sphere_of(vertices: &[Point3<f64>]) -> (Vector3<f64>, f64) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for v in vertices {
        lo = lo.inf(&v.coords);
        hi = hi.sup(&v.coords);
    }
    let center = (lo + hi) * 0.5;
    let radius = vertices
        .iter()
        .map(|v| (v.coords - center).norm())
        .fold(0.0, f64::max);
    (center, radius)
}

impl ConvexShape {
    /// The full shape as a parry support map.
    pub(crate) fn full(&self) -> &dyn SupportMap {
        match self {
            ConvexShape::Sphere { full, .. } => full,
            ConvexShape::Capsule { full } => full,
            ConvexShape::Cuboid(c) => c,
            ConvexShape::Cylinder(c) => c,
            ConvexShape::Hull(h) => h,
        }
    }

    /// For a sphere or capsule, its core as a segment (a point for a sphere:
    /// a = b) in the shape frame and its radius.
    pub(crate) fn rounded_segment(&self) -> Option<(Segment, f64)> {
        match self {
            ConvexShape::Sphere { full, .. } => {
                Some((Segment::new(Vector::ZERO, Vector::ZERO), full.radius))
            }
            ConvexShape::Capsule { full } => Some((full.segment, full.radius)),
            _ => None,
        }
    }

    /// The core as a parry support map and the margin r such that the full
    /// shape is the core inflated by r.
    pub(crate) fn core(&self) -> (&dyn SupportMap, f64) {
        match self {
            ConvexShape::Sphere { full, core } => (core, full.radius),
            ConvexShape::Capsule { full } => (&full.segment as &Segment, full.radius),
            ConvexShape::Cuboid(c) => (c, 0.0),
            ConvexShape::Cylinder(c) => (c, 0.0),
            ConvexShape::Hull(h) => (h, 0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degenerate_hull_is_an_error_naming_it() {
        let flat = Shape::ConvexHull {
            vertices: vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
                Point3::new(1.0, 1.0, 0.0),
            ],
        };
        let err = PreparedShape::new("flat_plate", &flat).unwrap_err();
        assert!(err.to_string().contains("flat_plate"), "{err}");
        let bad = Shape::Sphere { radius: -1.0 };
        assert!(PreparedShape::new("s", &bad).is_err());
        let nan = Shape::Cylinder {
            half_length: f64::NAN,
            radius: 1.0,
        };
        assert!(PreparedShape::new("c", &nan).is_err());
    }

    #[test]
    fn hull_bounding_sphere_contains_vertices() {
        let vertices: Vec<Point3<f64>> = (0..20)
            .map(|k| {
                let t = k as f64;
                Point3::new(t.sin(), (2.0 * t).cos(), 0.1 * t)
            })
            .collect();
        let (c, r) = bounding_sphere_of(&vertices);
        for v in &vertices {
            assert!((v.coords - c).norm() <= r + 1e-12);
        }
    }
}
