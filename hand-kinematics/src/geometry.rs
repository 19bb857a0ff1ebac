//! Collision geometry attached to the bodies of a model (description only;
//! the `collision` module turns it into parry shapes).

use crate::error::{KinematicsError, Result};
use crate::Pose;
use hand_check::InputError;
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

/// A collision primitive in its own local frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    /// Capsule: the points within `radius` of the segment from
    /// (0, 0, −half_length) to (0, 0, +half_length).
    Capsule {
        /// Half the length of the axis segment (m).
        half_length: f64,
        /// Distance of the surface from the segment (m).
        radius: f64,
    },
    /// Box with half edge lengths `half_extents`, centred at the origin.
    Cuboid {
        /// Half the edge lengths along x, y, z (m).
        half_extents: Vector3<f64>,
    },
    /// Sphere centred at the origin.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// Cylinder along local z from −half_length to +half_length.
    Cylinder {
        /// Half the length along z (m).
        half_length: f64,
        /// Radius (m).
        radius: f64,
    },
    /// Convex hull of the given vertices (meshes are loaded as their hull).
    ConvexHull {
        /// The points whose hull is the shape, in the shape frame (m).
        vertices: Vec<Point3<f64>>,
    },
}

impl Shape {
    /// Checks the dimensions: radii, half extents and a cylinder's half
    /// length finite and > 0, a capsule's half length finite and ≥ 0, a
    /// hull's vertices finite; the `Err` names the dimension and the shape
    /// `name`. (Whether a hull spans a volume is checked where it is built.)
    pub fn check_dimensions(&self, name: &str) -> Result<()> {
        match self {
            Self::Sphere { radius } => positive_dimension("radius", name, *radius, false).map(drop),
            Self::Capsule {
                half_length,
                radius,
            } => {
                positive_dimension("half_length", name, *half_length, true)?;
                positive_dimension("radius", name, *radius, false).map(drop)
            }
            Self::Cylinder {
                half_length,
                radius,
            } => {
                positive_dimension("half_length", name, *half_length, false)?;
                positive_dimension("radius", name, *radius, false).map(drop)
            }
            Self::Cuboid { half_extents } => {
                for (k, value) in half_extents.iter().enumerate() {
                    positive_dimension(&format!("half_extents[{k}]"), name, *value, false)?;
                }
                Ok(())
            }
            Self::ConvexHull { vertices } => {
                for (k, v) in vertices.iter().enumerate() {
                    crate::error::check_finite(
                        &format!("vertex {k} of convex hull `{name}`"),
                        v.coords.as_slice(),
                    )?;
                }
                Ok(())
            }
        }
    }
}

/// `value` when it is finite and > 0 (or = 0 with `allow_zero`), else an
/// `Err` naming the dimension `what` of shape `name`.
pub(crate) fn positive_dimension(
    what: &str,
    name: &str,
    value: f64,
    allow_zero: bool,
) -> Result<f64> {
    let ok = value.is_finite() && (value > 0.0 || (allow_zero && value == 0.0));
    if ok {
        Ok(value)
    } else {
        Err(KinematicsError::Input(InputError::InvalidParameter {
            what: format!("{what} of shape `{name}`"),
            reason: format!(
                "must be finite and {} (got {value})",
                if allow_zero { "≥ 0" } else { "> 0" }
            ),
        }))
    }
}

/// One collision shape rigidly attached to a body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Geometry {
    /// Unique name, such as `index_link2` or `link_3.0_tip/collision0`.
    pub name: String,
    /// Joint whose body carries the shape; `None` for the palm / base.
    pub parent: Option<usize>,
    /// Shape frame in the body frame.
    pub placement: Pose,
    /// The primitive.
    pub shape: Shape,
}

/// A capsule of `radius` around the segment from body point `a` to `b`, as a
/// shape and its placement. A zero-length segment gives a sphere.
#[cfg(feature = "hand-files")]
pub(crate) fn capsule_between(a: Vector3<f64>, b: Vector3<f64>, radius: f64) -> (Pose, Shape) {
    let seg = b - a;
    let length = seg.norm();
    let center = (a + b) * 0.5;
    if length < 1e-12 {
        return (
            Pose::translation(center.x, center.y, center.z),
            Shape::Sphere { radius },
        );
    }
    let rotation =
        nalgebra::Rotation3::rotation_between(&Vector3::z(), &seg).unwrap_or_else(|| {
            // seg is anti-parallel to z: a half turn about x.
            nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
        });
    (
        Pose::from_parts(center.into(), rotation),
        Shape::Capsule {
            half_length: 0.5 * length,
            radius,
        },
    )
}
