//! Spatial (6-D) algebra in Featherstone's [angular; linear] order, in the
//! axes and about the origin of one frame: the world for most algorithms, the
//! body frames in the CRBA (see [`Force::to_parent`] and
//! [`SpatialInertia::to_parent`] for the change of frame). Internal to the
//! dynamics; the public Jacobians of `hand-kinematics` use [linear; angular].

use std::ops::{Add, AddAssign, Mul, Sub};

use hand_kinematics::Pose;
use nalgebra::{Matrix3, Vector3};

/// A spatial motion (twist or acceleration): angular part ω and the linear
/// velocity v_O of the body point at the origin O of the frame of
/// expression (the world origin except in the CRBA).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Angular part.
    pub angular: Vector3<f64>,
    /// Linear part at the origin O.
    pub linear: Vector3<f64>,
}

/// A spatial force (wrench): moment n_O about the origin O of the frame of
/// expression and force f.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Force {
    /// Moment about the origin O.
    pub angular: Vector3<f64>,
    /// Force.
    pub linear: Vector3<f64>,
}

impl Motion {
    /// The zero motion.
    pub fn zero() -> Self {
        Self::default()
    }

    /// Motion cross product a × b = (ω_a × ω_b, ω_a × v_b + v_a × ω_b).
    #[inline]
    pub fn cross(&self, b: &Motion) -> Motion {
        Motion {
            angular: self.angular.cross(&b.angular),
            linear: self.angular.cross(&b.linear) + self.linear.cross(&b.angular),
        }
    }

    /// Force cross product v ×* f = (ω × n + v × f, ω × f).
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
            linear: self.angular.cross(&f.linear),
        }
    }

    /// Power pairing m · f = ω·n + v·f.
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.angular.dot(&f.angular) + self.linear.dot(&f.linear)
    }
}

impl Add for Motion {
    type Output = Motion;
    #[inline]
    fn add(self, b: Motion) -> Motion {
        Motion {
            angular: self.angular + b.angular,
            linear: self.linear + b.linear,
        }
    }
}

impl Sub for Motion {
    type Output = Motion;
    #[inline]
    fn sub(self, b: Motion) -> Motion {
        Motion {
            angular: self.angular - b.angular,
            linear: self.linear - b.linear,
        }
    }
}

impl Mul<f64> for Motion {
    type Output = Motion;
    #[inline]
    fn mul(self, s: f64) -> Motion {
        Motion {
            angular: self.angular * s,
            linear: self.linear * s,
        }
    }
}

impl Force {
    /// The zero force.
    pub fn zero() -> Self {
        Self::default()
    }

    /// A pure force `f` applied at world point `p`: (p × f, f).
    #[inline]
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

impl Add for Force {
    type Output = Force;
    #[inline]
    fn add(self, b: Force) -> Force {
        Force {
            angular: self.angular + b.angular,
            linear: self.linear + b.linear,
        }
    }
}

impl AddAssign for Force {
    #[inline]
    fn add_assign(&mut self, b: Force) {
        self.angular += b.angular;
        self.linear += b.linear;
    }
}

impl Sub for Force {
    type Output = Force;
    #[inline]
    fn sub(self, b: Force) -> Force {
        Force {
            angular: self.angular - b.angular,
            linear: self.linear - b.linear,
        }
    }
}

impl Mul<f64> for Force {
    type Output = Force;
    #[inline]
    fn mul(self, s: f64) -> Force {
        Force {
            angular: self.angular * s,
            linear: self.linear * s,
        }
    }
}

/// A rigid-body spatial inertia about the origin O of the frame of
/// expression (the world, or a body frame in the CRBA) in the linear form
/// (m, h = m c, I_O = I_c + m(‖c‖² 1 − c cᵀ)), so that inertias of rigidly
/// joined bodies simply add. Applied to a motion (ω, v_O):
/// I·(ω, v_O) = (I_O ω + h × v_O, m v_O − h × ω).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpatialInertia {
    /// Mass m.
    pub mass: f64,
    /// First moment h = m c (c the centre of mass).
    pub first_moment: Vector3<f64>,
    /// Rotational inertia about O, in the frame's axes.
    pub rotational: Matrix3<f64>,
}

impl SpatialInertia {
    /// Body of mass m, centre of mass c and inertia I_c about c (all in the
    /// axes of one frame): h = m c, I_O = I_c + m (‖c‖² 1 − c cᵀ), entry by
    /// entry (I_O)_aa = (I_c)_aa + m (c_b² + c_c²), (I_O)_ab = (I_c)_ab − m c_a c_b.
    #[inline]
    pub fn from_com(mass: f64, com: &Vector3<f64>, inertia_com: &Matrix3<f64>) -> Self {
        let (x, y, z) = (com.x, com.y, com.z);
        let (xx, yy, zz) = (x * x, y * y, z * z);
        let (xy, xz, yz) = (mass * (x * y), mass * (x * z), mass * (y * z));
        let i = inertia_com;
        Self {
            mass,
            first_moment: com * mass,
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

    /// The same inertia about a new origin at −t (in the same axes: the old
    /// origin sits at t): h' = h + m t and, with u = h + (m/2) t,
    /// I'_O = I_O − (t uᵀ + u tᵀ) + 2 (t·u) 1 (the parallel-axis shift of the
    /// linear form, −(t×)(h×) − (h×)(t×) − m (t×)², written with
    /// (a×)(b×) = b aᵀ − (a·b) 1, a× the cross-product matrix of a).
    #[inline(always)]
    pub fn translated(&self, t: &Vector3<f64>) -> SpatialInertia {
        let m = self.mass;
        let u = self.first_moment + t * (0.5 * m);
        let d = 2.0 * t.dot(&u);
        let (xy, xz, yz) = (
            t.x * u.y + u.x * t.y,
            t.x * u.z + u.x * t.z,
            t.y * u.z + u.y * t.z,
        );
        let i = &self.rotational;
        SpatialInertia {
            mass: m,
            first_moment: self.first_moment + t * m,
            rotational: Matrix3::new(
                i.m11 + (d - 2.0 * t.x * u.x),
                i.m12 - xy,
                i.m13 - xz,
                i.m21 - xy,
                i.m22 + (d - 2.0 * t.y * u.y),
                i.m23 - yz,
                i.m31 - xz,
                i.m32 - yz,
                i.m33 + (d - 2.0 * t.z * u.z),
            ),
        }
    }

    /// The rate İ = v ×* I − I v× of this (world) inertia on a body moving
    /// with twist v = (ω, v_O): ṁ = 0, ḣ = m v_O + ω × h and
    /// İ_O = ω× I_O − I_O ω× + 2 (h·v_O) 1 − v_O hᵀ − h v_Oᵀ, returned as an
    /// inertia of mass 0 so that rates of rigidly joined bodies add and
    /// [`SpatialInertia::apply`] gives İ m.
    #[inline]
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

    /// I·m: the momentum of a motion.
    #[inline]
    pub fn apply(&self, m: &Motion) -> Force {
        Force {
            angular: self.rotational * m.angular + self.first_moment.cross(&m.linear),
            linear: m.linear * self.mass - self.first_moment.cross(&m.angular),
        }
    }
}

impl Add for SpatialInertia {
    type Output = SpatialInertia;
    #[inline]
    fn add(self, b: SpatialInertia) -> SpatialInertia {
        SpatialInertia {
            mass: self.mass + b.mass,
            first_moment: self.first_moment + b.first_moment,
            rotational: self.rotational + b.rotational,
        }
    }
}

impl AddAssign for SpatialInertia {
    #[inline]
    fn add_assign(&mut self, b: SpatialInertia) {
        self.mass += b.mass;
        self.first_moment += b.first_moment;
        self.rotational += b.rotational;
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
