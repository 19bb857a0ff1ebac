//! What the plots draw, built with or without the `png` feature (a
//! program's JSON and text outputs use it too).

use hand_kinematics::{Model, Shape};
use nalgebra::{Point3, Vector3};

/// An axis-aligned box drawn under the workspace clouds (the palm), world
/// frame, metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outline {
    /// Lowest corner.
    pub min: Point3<f64>,
    /// Highest corner.
    pub max: Point3<f64>,
}

impl Outline {
    /// The world bounding box of the collision geometry fixed to the base (the
    /// palm), from the corners of its boxes and the extreme points of its other
    /// shapes; `None` when the base carries no geometry.
    pub fn palm(model: &Model) -> Option<Self> {
        let mut min = Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
        let mut max = -min;
        for g in model.geometries().iter().filter(|g| g.parent.is_none()) {
            for corner in shape_box_corners(&g.shape) {
                let p = g.placement.transform_point(&corner);
                min = min.inf(&p);
                max = max.sup(&p);
            }
        }
        min.x.is_finite().then_some(Outline { min, max })
    }
}

/// Corners of the local bounding box of a shape.
fn shape_box_corners(shape: &Shape) -> Vec<Point3<f64>> {
    let half = match shape {
        Shape::Cuboid { half_extents } => *half_extents,
        Shape::Sphere { radius } => Vector3::repeat(*radius),
        Shape::Capsule {
            half_length,
            radius,
        } => Vector3::new(*radius, *radius, half_length + radius),
        Shape::Cylinder {
            half_length,
            radius,
        } => Vector3::new(*radius, *radius, *half_length),
        Shape::ConvexHull { vertices } => return vertices.clone(),
    };
    (0..8)
        .map(|k| {
            let s = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
            Point3::new(s(1) * half.x, s(2) * half.y, s(4) * half.z)
        })
        .collect()
}

/// Measured and predicted force of one test recording, one value per
/// feature window.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceSeries {
    /// Recording or grasp name.
    pub name: String,
    /// Measured (normalised) force.
    pub measured: Vec<f64>,
    /// Predicted (normalised) force.
    pub predicted: Vec<f64>,
}
