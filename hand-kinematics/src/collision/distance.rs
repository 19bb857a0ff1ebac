//! Signed distance and witness points between two convex shapes:
//! d = min ‖p_A − p_B‖ over p_A ∈ A, p_B ∈ B when they are apart (papers/001),
//! and minus the penetration depth when they overlap.

use nalgebra::{Point3, Vector3};
use parry3d_f64::math::{Pose as ParryPose, Vector};
use parry3d_f64::query::details::closest_points_segment_segment_with_locations_nD;
use parry3d_f64::query::epa::EPA;
use parry3d_f64::query::gjk::{self, CsoPoint, GJKResult, VoronoiSimplex};
use parry3d_f64::shape::{Ball, Cylinder, SupportMap};

use super::convex_shape::{ConvexShape, PreparedShape};
use super::parry_conversion::{point_from_parry, pose_to_parry, vector_from_parry};
use crate::error::{check_finite, Result};
use crate::geometry::Shape;

/// Distance between the cores below which the core normal is not trusted
/// and the penetration depth comes from EPA on the full shapes (m).
const CORE_CONTACT: f64 = 1e-10;

/// How two shapes relate: the signed distance and a witness point on each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Separation {
    /// Signed distance (m): the minimum distance ‖p_A − p_B‖ when apart,
    /// −(penetration depth) when overlapping, 0 when touching.
    pub distance: f64,
    /// Witness point on the first shape, world frame. When overlapping it is
    /// the point of the first shape deepest inside the second.
    pub point_first: Point3<f64>,
    /// Witness point on the second shape, world frame.
    pub point_second: Point3<f64>,
    /// Unit contact normal from the first shape towards the second, world
    /// frame: point_second − point_first = distance · normal.
    pub normal: Vector3<f64>,
}

impl Separation {
    /// A placeholder for preallocated buffers: infinitely far apart.
    pub(crate) fn far() -> Self {
        Self {
            distance: f64::INFINITY,
            point_first: Point3::origin(),
            point_second: Point3::origin(),
            normal: Vector3::x(),
        }
    }
}

/// Reusable buffers of the EPA penetration-depth fallback.
pub(crate) struct EpaWorkspace(EPA);

impl std::fmt::Debug for EpaWorkspace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("EpaWorkspace")
    }
}

impl Clone for EpaWorkspace {
    /// A fresh workspace (the buffers are scratch space, not state).
    fn clone(&self) -> Self {
        Self::new()
    }
}

impl EpaWorkspace {
    /// A workspace whose buffers have already grown on deep penetrations of
    /// curved shapes (which run EPA to its iteration limit), so that later
    /// penetrations do not allocate.
    pub(crate) fn new() -> Self {
        let mut workspace = EpaWorkspace(EPA::new());
        let ball = Ball::new(1.0);
        let cylinder = Cylinder::new(1.0, 1.0);
        let mut simplex = VoronoiSimplex::new();
        for offset in [0.1, 0.5, 1.0] {
            let pos12 = ParryPose::from_translation(Vector::new(offset, 0.3 * offset, 0.1));
            penetration(&pos12, &ball, &ball, &mut simplex, &mut workspace);
            penetration(&pos12, &cylinder, &ball, &mut simplex, &mut workspace);
            penetration(&pos12, &cylinder, &cylinder, &mut simplex, &mut workspace);
        }
        workspace
    }
}

/// Signed distance between `s1` at `pose1` and `s2` at `pose2` (parry
/// frames, world), in parry types, by the method of [`shape_distance`].
pub(crate) fn signed_distance(
    pose1: &ParryPose,
    s1: &ConvexShape,
    pose2: &ParryPose,
    s2: &ConvexShape,
    epa: &mut EpaWorkspace,
) -> RawSeparation {
    let pos12 = pose1.inv_mul(pose2);
    let (core1, r1) = s1.core();
    let (core2, r2) = s2.core();
    let mut simplex = VoronoiSimplex::new();
    let closest = match (s1.rounded_segment(), s2.rounded_segment()) {
        // Sphere/capsule pairs: closed-form segment–segment closest points (Ericson).
        (Some((seg1, _)), Some((seg2, _))) => {
            let seg2 = seg2.transformed(&pos12);
            let (l1, l2) = closest_points_segment_segment_with_locations_nD(
                (&seg1.a, &seg1.b),
                (&seg2.a, &seg2.b),
            );
            let (p1, p2) = (seg1.point_at(&l1), seg2.point_at(&l2));
            Some((p1, p2, (p2 - p1).try_normalize().unwrap_or(Vector::X)))
        }
        _ => match run_gjk(&pos12, core1, core2, &mut simplex) {
            GJKResult::ClosestPoints(p1, p2, n) => Some((p1, p2, n)),
            _ => None,
        },
    };
    if let Some((p1, p2, n)) = closest {
        let delta = p2 - p1;
        let d_core = delta.length();
        if d_core > CORE_CONTACT || (r1 == 0.0 && r2 == 0.0) {
            let normal = if d_core > CORE_CONTACT {
                delta / d_core
            } else {
                n
            };
            let local = RawSeparation {
                distance: if d_core > CORE_CONTACT {
                    d_core - r1 - r2
                } else {
                    0.0
                },
                point1: p1 + normal * r1,
                point2: p2 - normal * r2,
                normal,
            };
            return local.to_world(pose1);
        }
    }
    penetration(&pos12, s1.full(), s2.full(), &mut simplex, epa).to_world(pose1)
}

fn run_gjk(
    pos12: &ParryPose,
    g1: &dyn SupportMap,
    g2: &dyn SupportMap,
    simplex: &mut VoronoiSimplex,
) -> GJKResult {
    let dir = pos12.translation.try_normalize().unwrap_or(Vector::X);
    simplex.reset(CsoPoint::from_shapes(pos12, g1, g2, dir));
    gjk::closest_points(pos12, g1, g2, f64::MAX, true, simplex)
}

/// Penetration depth of overlapping full shapes by EPA (frame of shape 1).
fn penetration(
    pos12: &ParryPose,
    g1: &dyn SupportMap,
    g2: &dyn SupportMap,
    simplex: &mut VoronoiSimplex,
    epa: &mut EpaWorkspace,
) -> RawSeparation {
    let found = match run_gjk(pos12, g1, g2, simplex) {
        GJKResult::ClosestPoints(p1, p2, n) => Some((p1, p2, n)),
        GJKResult::Intersection => epa.0.closest_points(pos12, g1, g2, simplex),
        GJKResult::Proximity(_) | GJKResult::NoIntersection(_) => None,
    };
    match found {
        Some((p1, p2, n)) => RawSeparation {
            distance: (p2 - p1).dot(n),
            point1: p1,
            point2: p2,
            normal: n,
        },
        // EPA gives up only on degenerate touching contacts: report touching
        // at a point of the final simplex.
        None => {
            let p = simplex.point(0);
            RawSeparation {
                distance: 0.0,
                point1: p.orig1,
                point2: p.orig1,
                normal: Vector::X,
            }
        }
    }
}

/// A separation in parry types.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RawSeparation {
    pub(crate) distance: f64,
    pub(crate) point1: Vector,
    pub(crate) point2: Vector,
    pub(crate) normal: Vector,
}

impl RawSeparation {
    fn to_world(self, pose1: &ParryPose) -> Self {
        Self {
            distance: self.distance,
            point1: pose1.transform_point(self.point1),
            point2: pose1.transform_point(self.point2),
            normal: pose1.rotation * self.normal,
        }
    }

    /// The public (nalgebra) form.
    pub(crate) fn to_separation(self) -> Separation {
        Separation {
            distance: self.distance,
            point_first: point_from_parry(self.point1),
            point_second: point_from_parry(self.point2),
            normal: vector_from_parry(self.normal),
        }
    }
}

/// Signed distance between two shapes placed in the world, d = min ‖p_A − p_B‖
/// (negative: penetration depth), with witness points. A one-off query: it
/// converts both shapes (a convex hull is computed on every call, O(n log n))
/// and allocates; for repeated queries use a [`super::CollisionModel`].
///
/// ```
/// use hand_kinematics::shape_distance;
/// use hand_kinematics::Shape;
/// use hand_kinematics::Pose;
/// let ball = Shape::Sphere { radius: 0.01 };
/// let s = shape_distance(&ball, &Pose::identity(), &ball, &Pose::translation(0.05, 0.0, 0.0)).unwrap();
/// assert!((s.distance - 0.03).abs() < 1e-12);
/// ```
///
/// Method: closest points between the shapes' *cores* (sphere → centre,
/// capsule → axis segment, other shapes → themselves) — in closed form
/// (Ericson's segment–segment) when both are spheres or capsules, by GJK
/// (parry's `gjk::closest_points`) otherwise — then
/// d = d_core − r_A − r_B with the witnesses moved out by the radii along the
/// core normal. This is exact for spheres and capsules, penetrating or not.
/// Only when the cores themselves touch or overlap (a capsule axis inside a
/// box, two boxes overlapping) does the query fall back to EPA on the full
/// shapes for the penetration depth; EPA's buffers live in an
/// EPA workspace that is reused, so after its first use it allocates only
/// if a deeper polytope than ever before is needed.
///
/// Cost: GJK needs a handful of support-point evaluations, O(1) for the
/// primitives and O(n) for a hull of n vertices; EPA (overlapping cores only)
/// a few dozen.
pub fn shape_distance(
    a: &Shape,
    pose_a: &crate::Pose,
    b: &Shape,
    pose_b: &crate::Pose,
) -> Result<Separation> {
    check_pose(|| "pose of the first shape".into(), pose_a)?;
    check_pose(|| "pose of the second shape".into(), pose_b)?;
    let pa = PreparedShape::new("first shape", a)?;
    let pb = PreparedShape::new("second shape", b)?;
    let mut epa = EpaWorkspace(EPA::new());
    let raw = signed_distance(
        &pose_to_parry(&(pose_a * pa.correction)),
        &pa.shape,
        &pose_to_parry(&(pose_b * pb.correction)),
        &pb.shape,
        &mut epa,
    );
    Ok(raw.to_separation())
}

/// Checks that a pose is finite (NaN would stall GJK); `what` names it in
/// the error and is only evaluated on failure (no allocation when finite).
pub(crate) fn check_pose(what: impl FnOnce() -> String, pose: &crate::Pose) -> Result<()> {
    let t = pose.translation.vector;
    let r = pose.rotation.matrix();
    if t.iter().chain(r.iter()).all(|v| v.is_finite()) {
        return Ok(());
    }
    let what = what();
    check_finite(&what, t.as_slice())?;
    Ok(check_finite(&what, r.as_slice())?)
}
