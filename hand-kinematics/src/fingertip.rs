//! What a finger is, where its tip goes, and how to move a tip.

use hand_check::InputError;
#[cfg(feature = "urdf")]
use nalgebra::Point3;
use nalgebra::Vector3;

use crate::error::{check_finite, KinematicsError, Result};
use crate::frame::{Frame, FrameKind};
#[cfg(feature = "urdf")]
use crate::geometry::Shape;
use crate::model::Model;
use crate::Pose;

/// The estimated tip of a distal body, in the body frame, from its shapes
/// (each with its placement in the body frame) and the direction `fallback`
/// of the finger's last segment in the body frame:
///
/// 1. the finger direction d is the unit vector from the body origin (on the
///    last joint's axis) to the mean c̄ = (1/n) Σₖ cₖ of the shape centres
///    (cₖ = the placement origin of a primitive, the placed mean of the
///    vertices of a hull); when ‖c̄‖ < 1e-9 m, d = `fallback` normalised;
/// 2. the tip is the point p* of the geometry farthest along d,
///    p* = argmax over the shapes' support points sₖ(d) of d·sₖ, where sₖ(d)
///    is the point of shape k that maximises d·x (box: centre + R (h ⊙
///    sign(Rᵀd)), sphere: centre + r d, capsule / cylinder: the end cap
///    towards d plus the radius along d (cylinder: its part across the axis),
///    hull: the vertex with the largest d·x, the first on ties).
///
/// `None` when there is no shape or no direction (both vectors shorter than
/// 1e-9).
#[cfg(feature = "urdf")]
pub(crate) fn estimate_tip(
    shapes: &[(Pose, &Shape)],
    fallback: Vector3<f64>,
) -> Option<Vector3<f64>> {
    if shapes.is_empty() {
        return None;
    }
    let centres: Vector3<f64> = shapes
        .iter()
        .map(|(pose, shape)| (pose * shape_centre(shape)).coords)
        .sum::<Vector3<f64>>()
        / shapes.len() as f64;
    let d = if centres.norm() >= 1e-9 {
        centres.normalize()
    } else if fallback.norm() >= 1e-9 {
        fallback.normalize()
    } else {
        return None;
    };
    shapes
        .iter()
        .map(|(pose, shape)| {
            let local = pose.rotation.inverse() * d;
            (pose * support_point(shape, &local)).coords
        })
        .fold(None, |best: Option<Vector3<f64>>, p| match best {
            Some(b) if b.dot(&d) >= p.dot(&d) => Some(b),
            _ => Some(p),
        })
}

/// The centre of a shape in its own frame: the origin for primitives, the
/// mean of the vertices for a hull.
#[cfg(feature = "urdf")]
fn shape_centre(shape: &Shape) -> Point3<f64> {
    match shape {
        Shape::ConvexHull { vertices } if !vertices.is_empty() => Point3::from(
            vertices.iter().map(|v| v.coords).sum::<Vector3<f64>>() / vertices.len() as f64,
        ),
        _ => Point3::origin(),
    }
}

/// sign(x) with sign(0) = 0.
#[cfg(feature = "urdf")]
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// The point of `shape` (own frame) that maximises u·x, for a unit `u`.
#[cfg(feature = "urdf")]
fn support_point(shape: &Shape, u: &Vector3<f64>) -> Point3<f64> {
    match shape {
        Shape::Cuboid { half_extents } => Point3::new(
            half_extents.x * sign(u.x),
            half_extents.y * sign(u.y),
            half_extents.z * sign(u.z),
        ),
        Shape::Sphere { radius } => Point3::from(u * *radius),
        Shape::Capsule {
            half_length,
            radius,
        } => Point3::new(0.0, 0.0, half_length * sign(u.z)) + u * *radius,
        Shape::Cylinder {
            half_length,
            radius,
        } => {
            let across = Vector3::new(u.x, u.y, 0.0);
            let rim = if across.norm() > 1e-12 {
                across.normalize() * *radius
            } else {
                Vector3::zeros()
            };
            Point3::new(0.0, 0.0, half_length * sign(u.z)) + rim
        }
        Shape::ConvexHull { vertices } => vertices
            .iter()
            .copied()
            .fold(None, |best: Option<Point3<f64>>, v| match best {
                Some(b) if b.coords.dot(u) >= v.coords.dot(u) => Some(b),
                _ => Some(v),
            })
            .unwrap_or_else(Point3::origin),
    }
}

impl Model {
    /// Puts the tip of finger `finger` (its name, or the name of its current
    /// tip frame) at `offset` (metres, in the axes of frame `frame`) from frame
    /// `frame` (a link's frame or any other named frame). Returns the index of
    /// the new tip frame.
    ///
    /// With a zero offset the tip *is* `frame`; otherwise a new frame named
    /// `<finger>_tip` (`<finger>_tip_<k>` when taken) is added on the body of
    /// `frame` at ᵇT = ᵇT_frame · Trans(offset). The finger's joints and
    /// coordinates become the chain of that body, its tip is no longer
    /// [`estimated`](crate::Finger::tip_estimated), the new tip frame is a
    /// [`FrameKind::Fingertip`], and a former tip frame that ends no finger
    /// any more becomes [`FrameKind::Operational`]. A [`crate::Data`] made
    /// before the call has no room for an added frame: make a new one.
    ///
    /// Errors: an unknown finger or frame, a non-finite offset, or a frame
    /// on the base (no joint moves it, so it cannot end a finger).
    ///
    /// ```
    /// use hand_kinematics::builtin;
    /// use nalgebra::Vector3;
    /// let mut model = builtin::seed_finger().unwrap();
    /// let tip = model.set_fingertip("finger", "finger_tip", Vector3::new(0.0, 0.0, 0.01)).unwrap();
    /// assert_eq!(model.fingers()[0].tip_frame, tip);
    /// ```
    pub fn set_fingertip(
        &mut self,
        finger: &str,
        frame: &str,
        offset: Vector3<f64>,
    ) -> Result<usize> {
        let f = self
            .fingers
            .iter()
            .position(|f| f.name == finger)
            .or_else(|| {
                self.fingers
                    .iter()
                    .position(|f| self.frames[f.tip_frame].name == finger)
            })
            .ok_or_else(|| {
                KinematicsError::Input(InputError::InvalidParameter {
                    what: format!("finger `{finger}`"),
                    reason: format!(
                        "no such finger (the fingers are {})",
                        self.fingers
                            .iter()
                            .map(|f| format!("`{}`", f.name))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                })
            })?;
        let what = format!("tip of finger `{}`", self.fingers[f].name);
        check_finite(&format!("offset of the {what}"), offset.as_slice())?;
        let at = self.frame_index(frame)?;
        let Some(body) = self.frames[at].parent else {
            return Err(KinematicsError::Input(InputError::InvalidParameter {
                what,
                reason: format!(
                    "frame `{frame}` is on the base `{}`, which no joint moves",
                    self.base_name
                ),
            }));
        };
        let tip = if offset == Vector3::zeros() {
            at
        } else {
            let stem = format!("{}_tip", self.fingers[f].name);
            let mut name = stem.clone();
            let mut k = 1;
            while self.frames.iter().any(|fr| fr.name == name) {
                name = format!("{stem}_{k}");
                k += 1;
            }
            let placement =
                self.frames[at].placement * Pose::translation(offset.x, offset.y, offset.z);
            self.frames.push(Frame {
                name,
                parent: Some(body),
                placement,
                kind: FrameKind::Fingertip,
            });
            self.frames.len() - 1
        };
        let old = self.fingers[f].tip_frame;
        let joints = self.chain_to(Some(body));
        let mut coordinates: Vec<usize> = joints
            .iter()
            .map(|&j| self.joints[j].coupling.coordinate)
            .collect();
        coordinates.sort_unstable();
        coordinates.dedup();
        let finger = &mut self.fingers[f];
        finger.tip_frame = tip;
        finger.joints = joints;
        finger.coordinates = coordinates;
        finger.tip_estimated = false;
        self.frames[tip].kind = FrameKind::Fingertip;
        if old != tip && !self.fingers.iter().any(|f| f.tip_frame == old) {
            self.frames[old].kind = FrameKind::Operational;
        }
        Ok(tip)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Support points by hand: a box at (0, 0.01, 0.03) with half edges
    /// 0.01 has d = (0, 1, 3)/√10 and its farthest corner (0, 0.02, 0.04)
    /// (x component of d is 0, so the face centre in x).
    #[test]
    fn estimated_tip_is_the_far_corner_along_the_centre_direction() {
        let cube = Shape::Cuboid {
            half_extents: Vector3::repeat(0.01),
        };
        let tip =
            estimate_tip(&[(Pose::translation(0.0, 0.01, 0.03), &cube)], Vector3::x()).unwrap();
        assert!(
            (tip - Vector3::new(0.0, 0.02, 0.04)).norm() < 1e-15,
            "{tip}"
        );
        // A sphere centred on the joint: the direction is the fallback.
        let ball = Shape::Sphere { radius: 0.02 };
        let tip = estimate_tip(&[(Pose::identity(), &ball)], Vector3::new(0.0, 0.0, 3.0)).unwrap();
        assert!((tip - Vector3::new(0.0, 0.0, 0.02)).norm() < 1e-15);
        assert!(estimate_tip(&[], Vector3::z()).is_none());
        assert!(estimate_tip(&[(Pose::identity(), &ball)], Vector3::zeros()).is_none());
    }
}
