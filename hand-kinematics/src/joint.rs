//! Joints: how a body moves relative to its parent.

use crate::Pose;
use nalgebra::{Rotation3, Translation3, Unit, Vector3};
use serde::{Deserialize, Serialize};

use crate::inertia::LinkInertia;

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

/// (sin x, cos x) to within an ulp of the C library's, faster for the
/// angles joints turn through (|x| < 10⁵; anything else, NaN included, goes
/// to `f64::sin_cos`). x = n π/2 + r with n the nearest integer to 2x/π and
/// r = (x − n p₁) − n p₁ₜ (p₁ the first 33 bits of π/2, exact in n p₁, p₁ₜ
/// the rest: r good to ~2⁻⁸⁵ |x|), then the minimax polynomials of fdlibm on
/// |r| ≤ π/4, sin r = r + r³ (S₁ + r² P(r²)), cos r = 1 − r²/2 + r⁴ Q(r²),
/// and (sin x, cos x) = (s, c), (c, −s), (−s, −c), (−c, s) for n mod 4 = 0…3.
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    const TO_INT: f64 = 6_755_399_441_055_744.0; // 1.5 · 2⁵²
    const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
    const PIO2_1: f64 = f64::from_bits(0x3ff921fb54400000); // 1.57079632673412561417
    const PIO2_1T: f64 = f64::from_bits(0x3dd0b4611a626331); // 6.07710050650619224932e-11
    const S1: f64 = f64::from_bits(0xbfc5555555555549); // -1.66666666666666324348e-1
    const S2: f64 = f64::from_bits(0x3f8111111110f8a6); // 8.33333333332248946124e-3
    const S3: f64 = f64::from_bits(0xbf2a01a019c161d5); // -1.98412698298579493134e-4
    const S4: f64 = f64::from_bits(0x3ec71de357b1fe7d); // 2.75573137070700676789e-6
    const S5: f64 = f64::from_bits(0xbe5ae5e68a2b9ceb); // -2.50507602534068634195e-8
    const S6: f64 = f64::from_bits(0x3de5d93a5acfd57c); // 1.58969099521155010221e-10
    const C1: f64 = f64::from_bits(0x3fa555555555554c); // 4.16666666666666019037e-2
    const C2: f64 = f64::from_bits(0xbf56c16c16c15177); // -1.38888888888741095749e-3
    const C3: f64 = f64::from_bits(0x3efa01a019cb1590); // 2.48015872894767294178e-5
    const C4: f64 = f64::from_bits(0xbe927e4f809c52ad); // -2.75573143513906633035e-7
    const C5: f64 = f64::from_bits(0x3e21ee9ebdb4b1c4); // 2.08757232129817482790e-9
    const C6: f64 = f64::from_bits(0xbda8fae9be8838d4); // -1.13596475577881948265e-11
                                                        // Large angles, ±∞ and NaN: the C library.
    if x.abs() >= 1e5 || x.is_nan() {
        return x.sin_cos();
    }
    // Round to nearest through the 2⁵² boundary (no SSE4.1 round on baseline x86-64).
    let n = x * INV_PIO2 + TO_INT - TO_INT;
    let hi = x - n * PIO2_1;
    let lo = n * PIO2_1T;
    let r = hi - lo;
    let y = (hi - r) - lo;
    let z = r * r;
    let w = z * z;
    // fdlibm __kernel_sin(r, y, 1) and __kernel_cos(r, y).
    let p = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * r;
    let sin = r - ((z * (0.5 * y - v * p) - y) - v * S1);
    let q = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus = 1.0 - hz;
    let cos = one_minus + (((1.0 - one_minus) - hz) + (z * q - r * y));
    match (n as i64) & 3 {
        0 => (sin, cos),
        1 => (cos, -sin),
        2 => (-sin, -cos),
        _ => (-cos, sin),
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn sin_cos_agrees_with_the_c_library() {
        // 200 001 angles over ±20 rad, the quadrant boundaries and the
        // exact points 0 and −0 included, then the fallback range.
        let mut worst: f64 = 0.0;
        for k in -100_000..=100_000 {
            let x = k as f64 * 2e-4;
            for x in [x, x + 1e-9, x * std::f64::consts::FRAC_PI_2] {
                let (s, c) = sin_cos(x);
                let (s0, c0) = x.sin_cos();
                worst = worst.max((s - s0).abs()).max((c - c0).abs());
            }
        }
        assert!(worst <= 2.3e-16, "worst deviation {worst:e}");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert!(sin_cos(-0.0).0.is_sign_negative());
        for x in [1e5, -3e7, f64::INFINITY, f64::NAN] {
            let ((s, c), (s0, c0)) = (sin_cos(x), x.sin_cos());
            assert!(s.to_bits() == s0.to_bits() && c.to_bits() == c0.to_bits());
        }
    }
}
