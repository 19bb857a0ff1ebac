//! Joints: how a body moves relative to its parent.

use crate::Pose;
use nalgebra::{Rotation3, Translation3, Unit, Vector3};
use serde::{Deserialize, Serialize};

use crate::inertia::LinkInertia;
use crate::sin_cos::sin_cos;

/// The motion a joint allows. Fixed joints are merged into their parent body
/// when a model is built, so they never appear here.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum JointKind {
    /// Rotation by θ about `axis` (continuous joints are revolute joints
    /// with infinite limits).
    Revolute,
    /// Translation by θ along `axis`.
    Prismatic,
}

/// Limits of one joint position, speed and effort (SI units). Serialized
/// with `null` for an absent (infinite) bound, since JSON has no infinity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointLimits {
    /// Lowest position (rad or m); `-inf` for a continuous joint.
    #[serde(with = "unbounded_below")]
    pub lower: f64,
    /// Highest position (rad or m); `+inf` for a continuous joint.
    #[serde(with = "unbounded_above")]
    pub upper: f64,
    /// Largest speed (rad/s or m/s); `+inf` when unknown.
    #[serde(with = "unbounded_above")]
    pub velocity: f64,
    /// Largest effort (N·m or N); `+inf` when unknown.
    #[serde(with = "unbounded_above")]
    pub effort: f64,
}

/// A bound that may be +∞, serialized as `null` when infinite.
mod unbounded_above {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        v.is_finite().then_some(*v).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
    }
}

/// A bound that may be −∞, serialized as `null` when infinite.
mod unbounded_below {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        v.is_finite().then_some(*v).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NEG_INFINITY))
    }
}

impl JointLimits {
    /// Limits `[lower, upper]` with unknown speed and effort bounds.
    pub fn position(lower: f64, upper: f64) -> Self {
        Self {
            lower,
            upper,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        }
    }

    /// No limits at all (a continuous joint).
    pub fn unbounded() -> Self {
        Self::position(f64::NEG_INFINITY, f64::INFINITY)
    }

    /// `value` clamped into `[lower, upper]`.
    pub fn clamp(&self, value: f64) -> f64 {
        value.max(self.lower).min(self.upper)
    }
}

/// Passive joint dynamics read from URDF `<dynamics>` or a hand file:
/// τ_passive = −damping·θ̇ − friction·sgn(θ̇), and the rotor armature that adds
/// to the diagonal of the mass matrix.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct JointDynamics {
    /// Viscous damping (N·m·s/rad or N·s/m).
    pub damping: f64,
    /// Coulomb friction (N·m or N).
    pub friction: f64,
    /// Reflected rotor inertia (kg·m² or kg).
    pub armature: f64,
}

/// How a physical joint position θ follows the independent coordinates q:
/// θ = ratio · q\[coordinate\] + offset. Independent joints have ratio 1 and
/// offset 0; mimic joints share their leader's coordinate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Coupling {
    /// Index of the independent coordinate that drives this joint.
    pub coordinate: usize,
    /// dθ/dq.
    pub ratio: f64,
    /// θ at q = 0.
    pub offset: f64,
}

impl Coupling {
    /// θ = ratio · q + offset.
    #[inline]
    pub fn position(&self, q: f64) -> f64 {
        self.ratio * q + self.offset
    }
}

/// One physical joint and the body it moves.
///
/// The body frame is the joint frame after the joint motion:
/// `⁰T_body = ⁰T_parent · placement · motion(θ)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    /// Joint name, unique in the model.
    pub name: String,
    /// Name of the body (link) this joint moves.
    pub body_name: String,
    /// Parent joint (whose body carries this joint), `None` for the base.
    pub parent: Option<usize>,
    /// Joint frame in the parent body frame.
    pub placement: Pose,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Motion axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Physical limits of θ.
    pub limits: JointLimits,
    /// θ = ratio · q\[coordinate\] + offset.
    pub coupling: Coupling,
    /// Inertia of the body, in the body frame.
    pub inertia: LinkInertia,
    /// Damping, friction and armature.
    pub dynamics: JointDynamics,
}

impl Joint {
    /// The joint motion `motion(θ)` as a rigid transform of the joint frame.
    #[inline]
    pub fn motion(&self, theta: f64) -> Pose {
        match self.kind {
            JointKind::Revolute => Pose::from_parts(
                Translation3::identity(),
                Rotation3::from_axis_angle(&self.axis, theta),
            ),
            JointKind::Prismatic => Pose::from_parts(
                Translation3::from(self.axis.into_inner() * theta),
                Rotation3::identity(),
            ),
        }
    }

    /// `placement · motion(θ)`: the body frame in the parent body frame.
    /// A revolute joint keeps the placement's origin and turns its rotation:
    /// (t_p, R_p · R(axis, θ)); a prismatic joint keeps the rotation and moves
    /// the origin: (t_p + R_p · axis · θ, R_p). Axes along ±x, ±y, ±z (every
    /// D-H joint, most URDF joints) combine two columns of R_p instead of
    /// forming R(axis, θ).
    #[inline]
    pub fn local_pose(&self, theta: f64) -> Pose {
        let p = &self.placement;
        match self.kind {
            JointKind::Revolute => {
                Pose::from_parts(p.translation, turned(&p.rotation, &self.axis, theta))
            }
            JointKind::Prismatic => Pose::from_parts(
                (p.translation.vector + p.rotation * (self.axis.into_inner() * theta)).into(),
                p.rotation,
            ),
        }
    }
}

/// R · R(axis, θ). For a coordinate axis e_k (k = x, y, z, sign σ), with
/// (i, j) the other two axes in cyclic order, R(e_k, σθ) mixes columns i and
/// j of R: c_i' = c_i cos θ + σ c_j sin θ, c_j' = c_j cos θ − σ c_i sin θ.
#[inline(always)]
fn turned(r: &Rotation3<f64>, axis: &Unit<Vector3<f64>>, theta: f64) -> Rotation3<f64> {
    let a = axis.as_ref();
    let (k, sign) = if a.x == 0.0 && a.y == 0.0 {
        (2, a.z)
    } else if a.y == 0.0 && a.z == 0.0 {
        (0, a.x)
    } else if a.x == 0.0 && a.z == 0.0 {
        (1, a.y)
    } else {
        return r * Rotation3::from_axis_angle(axis, theta);
    };
    let (s, c) = sin_cos(sign * theta);
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let m = r.matrix();
    let (ci, cj) = (m.column(i), m.column(j));
    let mut out = *m;
    out.set_column(i, &(ci * c + cj * s));
    out.set_column(j, &(cj * c - ci * s));
    Rotation3::from_matrix_unchecked(out)
}
