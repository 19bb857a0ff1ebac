//! Spatial (6-D) algebra in Featherstone's [angular; linear] order, in the
//! axes and about the origin of one frame: the world for most algorithms, the
//! body frames in the CRBA (see [`Force::to_parent`] and
//! [`SpatialInertia::to_parent`] for the change of frame). Internal to the
//! dynamics; the public Jacobians of `hand-kinematics` use [linear; angular].
//! The entries are any [`Real`]: `f64` for one state (the default), or the
//! lanes of several states in [`crate::batch`], through the same formulas.

use std::ops::{Add, AddAssign, Mul, Sub};

use hand_kinematics::{Pose, Real};
use nalgebra::{Matrix3, Vector3};

use crate::vector3::{add, cross, dot, mat_add, mat_vec, scale, sub};

/// A spatial motion (twist or acceleration): angular part ω and the linear
/// velocity v_O of the body point at the origin O of the frame of
/// expression (the world origin except in the CRBA).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion<T: Real = f64> {
    /// Angular part.
    pub angular: Vector3<T>,
    /// Linear part at the origin O.
    pub linear: Vector3<T>,
}

/// A spatial force (wrench): moment n_O about the origin O of the frame of
/// expression and force f.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Force<T: Real = f64> {
    /// Moment about the origin O.
    pub angular: Vector3<T>,
    /// Force.
    pub linear: Vector3<T>,
}

impl<T: Real> Motion<T> {
    /// The zero motion.
    #[inline(always)]
    pub fn zero() -> Self {
        Self {
            angular: Vector3::zeros(),
            linear: Vector3::zeros(),
        }
    }

    /// Motion cross product a × b = (ω_a × ω_b, ω_a × v_b + v_a × ω_b).
    #[inline(always)]
    pub fn cross(&self, b: &Self) -> Self {
        Motion {
            angular: cross(&self.angular, &b.angular),
            linear: add(
                &cross(&self.angular, &b.linear),
                &cross(&self.linear, &b.angular),
            ),
        }
    }

    /// Force cross product v ×* f = (ω × n + v × f, ω × f).
    #[inline(always)]
    pub fn cross_force(&self, f: &Force<T>) -> Force<T> {
        Force {
            angular: add(
                &cross(&self.angular, &f.angular),
                &cross(&self.linear, &f.linear),
            ),
            linear: cross(&self.angular, &f.linear),
        }
    }

    /// Power pairing m · f = ω·n + v·f.
    #[inline(always)]
    pub fn dot(&self, f: &Force<T>) -> T {
        dot(&self.angular, &f.angular) + dot(&self.linear, &f.linear)
    }
}

impl<T: Real> Add for Motion<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        Motion {
            angular: add(&self.angular, &b.angular),
            linear: add(&self.linear, &b.linear),
        }
    }
}

impl<T: Real> Sub for Motion<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, b: Self) -> Self {
        Motion {
            angular: sub(&self.angular, &b.angular),
            linear: sub(&self.linear, &b.linear),
        }
    }
}

impl<T: Real> Mul<T> for Motion<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: T) -> Self {
        Motion {
            angular: scale(&self.angular, s),
            linear: scale(&self.linear, s),
        }
    }
}

impl<T: Real> Force<T> {
    /// The zero force.
    #[inline(always)]
    pub fn zero() -> Self {
        Self {
            angular: Vector3::zeros(),
            linear: Vector3::zeros(),
        }
    }
}

impl Force {
    /// A pure force `f` applied at world point `p`: (p × f, f).
    #[inline(always)]
    pub fn at_point(p: &Vector3<f64>, force: &Vector3<f64>, torque: &Vector3<f64>) -> Force {
        Force {
            angular: torque + p.cross(force),
            linear: *force,
        }
    }
}

impl Force {
    /// The same force in the parent frame, where this frame sits at
    /// `pose` = (R, t): X* f = (R n + t × R f, R f).
    #[inline(always)]
    pub fn to_parent(&self, pose: &Pose) -> Force {
        let r = pose.rotation.matrix();
        let linear = r * self.linear;
        Force {
            angular: r * self.angular + pose.translation.vector.cross(&linear),
            linear,
        }
    }
}

impl<T: Real> Add for Force<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        Force {
            angular: add(&self.angular, &b.angular),
            linear: add(&self.linear, &b.linear),
        }
    }
}

impl<T: Real> AddAssign for Force<T> {
    #[inline(always)]
    fn add_assign(&mut self, b: Self) {
        self.angular = add(&self.angular, &b.angular);
        self.linear = add(&self.linear, &b.linear);
    }
}

impl<T: Real> Sub for Force<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, b: Self) -> Self {
        Force {
            angular: sub(&self.angular, &b.angular),
            linear: sub(&self.linear, &b.linear),
        }
    }
}

impl<T: Real> Mul<T> for Force<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: T) -> Self {
        Force {
            angular: scale(&self.angular, s),
            linear: scale(&self.linear, s),
        }
    }
}

/// A rigid-body spatial inertia about the origin O of the frame of
/// expression (the world, or a body frame in the CRBA) in the linear form
/// (m, h = m c, I_O = I_c + m(‖c‖² 1 − c cᵀ)), so that inertias of rigidly
/// joined bodies simply add. Applied to a motion (ω, v_O):
/// I·(ω, v_O) = (I_O ω + h × v_O, m v_O − h × ω).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpatialInertia<T: Real = f64> {
    /// Mass m.
    pub mass: T,
    /// First moment h = m c (c the centre of mass).
    pub first_moment: Vector3<T>,
    /// Rotational inertia about O, in the frame's axes.
    pub rotational: Matrix3<T>,
}

impl<T: Real> SpatialInertia<T> {
    /// Body of mass m, centre of mass c and inertia I_c about c (all in the
    /// axes of one frame): h = m c, I_O = I_c + m (‖c‖² 1 − c cᵀ), entry by
    /// entry (I_O)_aa = (I_c)_aa + m (c_b² + c_c²), (I_O)_ab = (I_c)_ab − m c_a c_b.
    #[inline(always)]
    pub fn from_com(mass: T, com: &Vector3<T>, inertia_com: &Matrix3<T>) -> Self {
        let (x, y, z) = (com.x, com.y, com.z);
        let (xx, yy, zz) = (x * x, y * y, z * z);
        let (xy, xz, yz) = (mass * (x * y), mass * (x * z), mass * (y * z));
        let i = inertia_com;
        Self {
            mass,
            first_moment: scale(com, mass),
            rotational: Matrix3::new(
                i.m11 + mass * (yy + zz),
                i.m12 - xy,
                i.m13 - xz,
                i.m21 - xy,
                i.m22 + mass * (xx + zz),
                i.m23 - yz,
                i.m31 - xz,
                i.m32 - yz,
                i.m33 + mass * (xx + yy),
            ),
        }
    }

    /// The same inertia about a new origin at −t (in the same axes: the old
    /// origin sits at t): h' = h + m t and, with u = h + (m/2) t,
    /// I'_O = I_O − (t uᵀ + u tᵀ) + 2 (t·u) 1 (the parallel-axis shift of the
    /// linear form, −(t×)(h×) − (h×)(t×) − m (t×)², written with
    /// (a×)(b×) = b aᵀ − (a·b) 1, a× the cross-product matrix of a).
    #[inline(always)]
    pub fn translated(&self, t: &Vector3<T>) -> Self {
        let m = self.mass;
        let u = add(&self.first_moment, &scale(t, m * T::splat(0.5)));
        let d = dot(t, &u) * T::splat(2.0);
        let (xy, xz, yz) = (
            t.x * u.y + u.x * t.y,
            t.x * u.z + u.x * t.z,
            t.y * u.z + u.y * t.z,
        );
        let i = &self.rotational;
        Self {
            mass: m,
            first_moment: add(&self.first_moment, &scale(t, m)),
            rotational: Matrix3::new(
                i.m11 + (d - t.x * u.x * T::splat(2.0)),
                i.m12 - xy,
                i.m13 - xz,
                i.m21 - xy,
                i.m22 + (d - t.y * u.y * T::splat(2.0)),
                i.m23 - yz,
                i.m31 - xz,
                i.m32 - yz,
                i.m33 + (d - t.z * u.z * T::splat(2.0)),
            ),
        }
    }

    /// I·m: the momentum of a motion.
    #[inline(always)]
    pub fn apply(&self, m: &Motion<T>) -> Force<T> {
        Force {
            angular: add(
                &mat_vec(&self.rotational, &m.angular),
                &cross(&self.first_moment, &m.linear),
            ),
            linear: sub(
                &scale(&m.linear, self.mass),
                &cross(&self.first_moment, &m.angular),
            ),
        }
    }
}

impl SpatialInertia {
    /// The same inertia in the parent frame, where this frame sits at
    /// `pose` = (R, t): the inertia rotated into the parent axes (h ← R h,
    /// I_O ← R I_O Rᵀ), then [`SpatialInertia::translated`] by t.
    #[inline(always)]
    pub fn to_parent(&self, pose: &Pose) -> SpatialInertia {
        let r = pose.rotation.matrix();
        SpatialInertia {
            mass: self.mass,
            first_moment: r * self.first_moment,
            rotational: r * self.rotational * r.transpose(),
        }
        .translated(&pose.translation.vector)
    }

    /// The rate İ = v ×* I − I v× of this (world) inertia on a body moving
    /// with twist v = (ω, v_O): ṁ = 0, ḣ = m v_O + ω × h and
    /// İ_O = ω× I_O − I_O ω× + 2 (h·v_O) 1 − v_O hᵀ − h v_Oᵀ, returned as an
    /// inertia of mass 0 so that rates of rigidly joined bodies add and
    /// [`SpatialInertia::apply`] gives İ m.
    #[inline(always)]
    pub fn rate(&self, v: &Motion) -> SpatialInertia {
        let (w, u, h) = (&v.angular, &v.linear, &self.first_moment);
        let wx = w.cross_matrix();
        let spin = wx * self.rotational;
        let hu = h * u.transpose();
        let shift = Matrix3::identity() * (2.0 * h.dot(u));
        SpatialInertia {
            mass: 0.0,
            first_moment: u * self.mass + w.cross(h),
            rotational: spin + spin.transpose() + shift - hu - hu.transpose(),
        }
    }
}

impl<T: Real> Add for SpatialInertia<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        SpatialInertia {
            mass: self.mass + b.mass,
            first_moment: add(&self.first_moment, &b.first_moment),
            rotational: mat_add(&self.rotational, &b.rotational),
        }
    }
}

impl<T: Real> AddAssign for SpatialInertia<T> {
    #[inline(always)]
    fn add_assign(&mut self, b: Self) {
        self.mass += b.mass;
        self.first_moment = add(&self.first_moment, &b.first_moment);
        self.rotational = mat_add(&self.rotational, &b.rotational);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inertia_applied_to_a_twist_is_the_momentum() {
        // A point mass m at c moving with the twist (ω, v_O): its velocity is
        // v_O + ω × c, momentum m(v_O + ω × c), angular momentum c × that.
        let m = 2.0;
        let c = Vector3::new(0.1, -0.2, 0.3);
        let twist = Motion {
            angular: Vector3::new(0.4, 0.5, -0.6),
            linear: Vector3::new(1.0, 2.0, 3.0),
        };
        let inertia = SpatialInertia::from_com(m, &c, &Matrix3::zeros());
        let h = inertia.apply(&twist);
        let p = (twist.linear + twist.angular.cross(&c)) * m;
        assert!((h.linear - p).norm() < 1e-14);
        assert!((h.angular - c.cross(&p)).norm() < 1e-14);
    }

    #[test]
    fn inertia_and_force_change_frame_consistently() {
        // A body given in a child frame at pose (R, t) in its parent: its
        // inertia moved to the parent equals the inertia built there from
        // the moved centre of mass and rotated I_c, and X* (I v) = I' (X v)
        // with X v = (R ω, R v + t × R ω).
        let pose = Pose::from_parts(
            nalgebra::Translation3::new(0.03, -0.02, 0.05),
            nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 1.1),
        );
        let (m, c) = (0.4, Vector3::new(0.01, 0.02, -0.03));
        let i_c = Matrix3::new(3.0, 0.2, -0.1, 0.2, 2.0, 0.3, -0.1, 0.3, 1.5) * 1e-4;
        let child = SpatialInertia::from_com(m, &c, &i_c);
        let r = pose.rotation.matrix();
        let direct = SpatialInertia::from_com(
            m,
            &(r * c + pose.translation.vector),
            &(r * i_c * r.transpose()),
        );
        let moved = child.to_parent(&pose);
        assert!((moved.first_moment - direct.first_moment).norm() < 1e-15);
        assert!((moved.rotational - direct.rotational).norm() < 1e-15);
        let v = Motion {
            angular: Vector3::new(0.4, -1.0, 0.2),
            linear: Vector3::new(0.3, 0.1, -0.5),
        };
        let angular = r * v.angular;
        let v_parent = Motion {
            angular,
            linear: r * v.linear + pose.translation.vector.cross(&angular),
        };
        let f = child.apply(&v).to_parent(&pose);
        let g = moved.apply(&v_parent);
        assert!((f.angular - g.angular).norm() < 1e-15);
        assert!((f.linear - g.linear).norm() < 1e-15);
    }

    #[test]
    fn inertia_rate_is_v_cross_star_i_minus_i_v_cross() {
        let inertia = SpatialInertia::from_com(
            0.7,
            &Vector3::new(0.02, -0.05, 0.11),
            &Matrix3::new(3.0, 0.2, -0.1, 0.2, 2.0, 0.3, -0.1, 0.3, 1.5),
        );
        let v = Motion {
            angular: Vector3::new(0.4, -1.3, 0.6),
            linear: Vector3::new(-0.2, 0.9, 0.35),
        };
        let m = Motion {
            angular: Vector3::new(1.1, 0.2, -0.7),
            linear: Vector3::new(0.3, -0.4, 0.8),
        };
        let rate = inertia.rate(&v);
        let expected = v.cross_force(&inertia.apply(&m)) - inertia.apply(&v.cross(&m));
        let got = rate.apply(&m);
        assert!((got.angular - expected.angular).norm() < 1e-14);
        assert!((got.linear - expected.linear).norm() < 1e-14);
    }

    #[test]
    fn force_cross_is_minus_the_transpose_of_motion_cross() {
        let v = Motion {
            angular: Vector3::new(0.3, -0.1, 0.2),
            linear: Vector3::new(-0.5, 0.7, 0.1),
        };
        let m = Motion {
            angular: Vector3::new(1.0, 0.2, -0.3),
            linear: Vector3::new(0.4, 0.0, 0.9),
        };
        let f = Force {
            angular: Vector3::new(0.2, 0.6, -0.4),
            linear: Vector3::new(-1.0, 0.5, 0.3),
        };
        // (v × m) · f = −m · (v ×* f)
        assert!((v.cross(&m).dot(&f) + m.dot(&v.cross_force(&f))).abs() < 1e-14);
    }
}
