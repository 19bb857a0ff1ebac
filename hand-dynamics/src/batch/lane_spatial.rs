//! The spatial algebra of [`crate::spatial`] with [`Lanes`] entries: 3-vectors,
//! 3 × 3 matrices, motions, forces and rigid-body inertias of N states at
//! once, with the same formulas.

use std::ops::{Add, AddAssign, Mul, Sub};

use nalgebra::{Matrix3, Vector3};

use super::lanes::Lanes;

/// A 3-vector per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct V3<const N: usize> {
    pub(crate) x: Lanes<N>,
    pub(crate) y: Lanes<N>,
    pub(crate) z: Lanes<N>,
}

impl<const N: usize> V3<N> {
    #[inline(always)]
    pub(crate) fn zero() -> Self {
        Self::splat(&Vector3::zeros())
    }

    /// `v` in every lane.
    #[inline(always)]
    pub(crate) fn splat(v: &Vector3<f64>) -> Self {
        Self {
            x: Lanes::splat(v.x),
            y: Lanes::splat(v.y),
            z: Lanes::splat(v.z),
        }
    }

    #[inline(always)]
    pub(crate) fn get(&self, k: usize) -> Lanes<N> {
        match k {
            0 => self.x,
            1 => self.y,
            _ => self.z,
        }
    }

    #[inline(always)]
    pub(crate) fn cross(&self, b: &Self) -> Self {
        Self {
            x: self.y * b.z - self.z * b.y,
            y: self.z * b.x - self.x * b.z,
            z: self.x * b.y - self.y * b.x,
        }
    }

    #[inline(always)]
    pub(crate) fn dot(&self, b: &Self) -> Lanes<N> {
        self.x * b.x + self.y * b.y + self.z * b.z
    }

    #[inline(always)]
    pub(crate) fn scale(&self, s: Lanes<N>) -> Self {
        Self {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }

    /// R(e_k, φ) v with (c, s) = (cos φ, sin φ) ([`crate::local_transform`]'s turn).
    #[inline(always)]
    pub(crate) fn turned(&self, k: usize, c: Lanes<N>, s: Lanes<N>) -> Self {
        let v = self;
        match k {
            0 => Self {
                x: v.x,
                y: c * v.y - s * v.z,
                z: s * v.y + c * v.z,
            },
            1 => Self {
                x: s * v.z + c * v.x,
                y: v.y,
                z: c * v.z - s * v.x,
            },
            _ => Self {
                x: c * v.x - s * v.y,
                y: s * v.x + c * v.y,
                z: v.z,
            },
        }
    }
}

impl<const N: usize> Add for V3<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        Self {
            x: self.x + b.x,
            y: self.y + b.y,
            z: self.z + b.z,
        }
    }
}

impl<const N: usize> Sub for V3<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, b: Self) -> Self {
        Self {
            x: self.x - b.x,
            y: self.y - b.y,
            z: self.z - b.z,
        }
    }
}

impl<const N: usize> AddAssign for V3<N> {
    #[inline(always)]
    fn add_assign(&mut self, b: Self) {
        *self = *self + b;
    }
}

/// A 3 × 3 matrix per lane, `m[row][column]`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct M3<const N: usize> {
    pub(crate) m: [[Lanes<N>; 3]; 3],
}

impl<const N: usize> M3<N> {
    /// `a` in every lane.
    #[inline(always)]
    pub(crate) fn splat(a: &Matrix3<f64>) -> Self {
        let mut m = [[Lanes::zero(); 3]; 3];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = Lanes::splat(a[(i, j)]);
            }
        }
        Self { m }
    }

    #[inline(always)]
    pub(crate) fn column(&self, j: usize) -> V3<N> {
        V3 {
            x: self.m[0][j],
            y: self.m[1][j],
            z: self.m[2][j],
        }
    }

    #[inline(always)]
    fn row_dot(&self, i: usize, v: &V3<N>) -> Lanes<N> {
        self.m[i][0] * v.x + self.m[i][1] * v.y + self.m[i][2] * v.z
    }

    /// R v.
    #[inline(always)]
    pub(crate) fn apply(&self, v: &V3<N>) -> V3<N> {
        V3 {
            x: self.row_dot(0, v),
            y: self.row_dot(1, v),
            z: self.row_dot(2, v),
        }
    }

    /// A B.
    #[inline(always)]
    pub(crate) fn mul(&self, b: &Self) -> Self {
        let mut out = Self {
            m: [[Lanes::zero(); 3]; 3],
        };
        self.mul_into(b, &mut out);
        out
    }

    /// A B into `out`.
    #[inline(always)]
    pub(crate) fn mul_into(&self, b: &Self, out: &mut Self) {
        for (i, row) in out.m.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = self.m[i][0] * b.m[0][j] + self.m[i][1] * b.m[1][j] + self.m[i][2] * b.m[2][j];
            }
        }
    }

    /// A B for a B that is the same in every lane.
    #[inline(always)]
    pub(crate) fn mul_constant(&self, b: &Matrix3<f64>) -> Self {
        let mut m = [[Lanes::zero(); 3]; 3];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = self.m[i][0] * b[(0, j)] + self.m[i][1] * b[(1, j)] + self.m[i][2] * b[(2, j)];
            }
        }
        Self { m }
    }

    /// R S Rᵀ for a symmetric S the same in every lane, only the upper
    /// triangle formed and mirrored.
    #[inline(always)]
    pub(crate) fn congruence(&self, s: &Matrix3<f64>) -> Self {
        let rs = self.mul_constant(s);
        let entry = |i: usize, j: usize| {
            rs.m[i][0] * self.m[j][0] + rs.m[i][1] * self.m[j][1] + rs.m[i][2] * self.m[j][2]
        };
        let (xy, xz, yz) = (entry(0, 1), entry(0, 2), entry(1, 2));
        Self {
            m: [
                [entry(0, 0), xy, xz],
                [xy, entry(1, 1), yz],
                [xz, yz, entry(2, 2)],
            ],
        }
    }
}

impl<const N: usize> Add for M3<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        let mut m = self.m;
        for (row, other) in m.iter_mut().zip(&b.m) {
            for (x, y) in row.iter_mut().zip(other) {
                *x += *y;
            }
        }
        Self { m }
    }
}

/// A spatial motion (ω, v_O) per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneMotion<const N: usize> {
    pub(crate) angular: V3<N>,
    pub(crate) linear: V3<N>,
}

/// A spatial force (n_O, f) per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneForce<const N: usize> {
    pub(crate) angular: V3<N>,
    pub(crate) linear: V3<N>,
}

impl<const N: usize> LaneMotion<N> {
    #[inline(always)]
    pub(crate) fn zero() -> Self {
        Self {
            angular: V3::zero(),
            linear: V3::zero(),
        }
    }

    /// a × b = (ω_a × ω_b, ω_a × v_b + v_a × ω_b).
    #[inline(always)]
    pub(crate) fn cross(&self, b: &Self) -> Self {
        Self {
            angular: self.angular.cross(&b.angular),
            linear: self.angular.cross(&b.linear) + self.linear.cross(&b.angular),
        }
    }

    /// v ×* f = (ω × n + v × f, ω × f).
    #[inline(always)]
    pub(crate) fn cross_force(&self, f: &LaneForce<N>) -> LaneForce<N> {
        LaneForce {
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
            linear: self.angular.cross(&f.linear),
        }
    }

    /// m · f = ω·n + v·f.
    #[inline(always)]
    pub(crate) fn dot(&self, f: &LaneForce<N>) -> Lanes<N> {
        self.angular.dot(&f.angular) + self.linear.dot(&f.linear)
    }

    #[inline(always)]
    pub(crate) fn scale(&self, s: Lanes<N>) -> Self {
        Self {
            angular: self.angular.scale(s),
            linear: self.linear.scale(s),
        }
    }
}

impl<const N: usize> Add for LaneMotion<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        Self {
            angular: self.angular + b.angular,
            linear: self.linear + b.linear,
        }
    }
}

impl<const N: usize> LaneForce<N> {
    #[inline(always)]
    pub(crate) fn zero() -> Self {
        Self {
            angular: V3::zero(),
            linear: V3::zero(),
        }
    }
}

impl<const N: usize> Add for LaneForce<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        Self {
            angular: self.angular + b.angular,
            linear: self.linear + b.linear,
        }
    }
}

impl<const N: usize> AddAssign for LaneForce<N> {
    #[inline(always)]
    fn add_assign(&mut self, b: Self) {
        *self = *self + b;
    }
}

impl<const N: usize> Mul<Lanes<N>> for LaneForce<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: Lanes<N>) -> Self {
        Self {
            angular: self.angular.scale(s),
            linear: self.linear.scale(s),
        }
    }
}

/// A rigid-body inertia (m, h = m c, I_O) per lane, the linear form of
/// [`crate::spatial::SpatialInertia`]; `rotational` symmetric.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneInertia<const N: usize> {
    pub(crate) mass: Lanes<N>,
    pub(crate) first_moment: V3<N>,
    pub(crate) rotational: M3<N>,
}

impl<const N: usize> LaneInertia<N> {
    /// [`crate::spatial::SpatialInertia::from_com`] per lane into `out`, for
    /// a mass the same in every lane: h = m c, I_O = I_c + m (‖c‖² 1 − c cᵀ).
    #[inline(always)]
    pub(crate) fn from_com_into(mass: f64, com: &V3<N>, inertia_com: &M3<N>, out: &mut Self) {
        let (x, y, z) = (com.x, com.y, com.z);
        let (xx, yy, zz) = (x * x, y * y, z * z);
        let (xy, xz, yz) = ((x * y) * mass, (x * z) * mass, (y * z) * mass);
        let i = &inertia_com.m;
        let m = Lanes::splat(mass);
        out.mass = m;
        out.first_moment = com.scale(m);
        let r = &mut out.rotational.m;
        (r[0][0], r[0][1], r[0][2]) = (i[0][0] + (yy + zz) * mass, i[0][1] - xy, i[0][2] - xz);
        (r[1][0], r[1][1], r[1][2]) = (i[1][0] - xy, i[1][1] + (xx + zz) * mass, i[1][2] - yz);
        (r[2][0], r[2][1], r[2][2]) = (i[2][0] - xz, i[2][1] - yz, i[2][2] + (xx + yy) * mass);
    }

    /// I·m = (I_O ω + h × v_O, m v_O − h × ω).
    #[inline(always)]
    pub(crate) fn apply(&self, m: &LaneMotion<N>) -> LaneForce<N> {
        LaneForce {
            angular: self.rotational.apply(&m.angular) + self.first_moment.cross(&m.linear),
            linear: m.linear.scale(self.mass) - self.first_moment.cross(&m.angular),
        }
    }
}
