//! The pose of a body frame in its parent body frame, ^λT_j = placement_j ·
//! motion_j(θ_j), specialised for the joints hands are made of, and the
//! change of frame of forces and inertias it carries out, and the joint's
//! motion subspace in its own body frame.

use hand_kinematics::{Joint, JointKind, Pose};
use nalgebra::{Matrix3, Vector3};

use crate::spatial::{Force, Motion, SpatialInertia};

/// The motion subspace S_j of a joint in its own body frame, sorted by how
/// cheaply it pairs with a force: a revolute joint about ±e_k (every D-H
/// joint, most URDF joints) reads one component, S_jᵀ f = σ n_k.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum LocalSubspace {
    /// Revolute about σ e_k: S = (σ e_k, 0).
    Coordinate { k: usize, sign: f64 },
    /// Any other joint: S = (a, 0) (revolute) or (0, a) (prismatic).
    General(Motion),
}

impl LocalSubspace {
    /// S_j of `joint` in its body frame.
    #[inline]
    pub(crate) fn of(joint: &Joint) -> Self {
        let a = joint.axis.into_inner();
        match joint.kind {
            JointKind::Revolute => match coordinate_axis(&a) {
                Some((k, sign)) => LocalSubspace::Coordinate { k, sign },
                None => LocalSubspace::General(Motion {
                    angular: a,
                    linear: Vector3::zeros(),
                }),
            },
            JointKind::Prismatic => LocalSubspace::General(Motion {
                angular: Vector3::zeros(),
                linear: a,
            }),
        }
    }

    /// The power pairing S_jᵀ f.
    #[inline(always)]
    pub(crate) fn dot(&self, f: &Force) -> f64 {
        match *self {
            LocalSubspace::Coordinate { k, sign } => sign * f.angular[k],
            LocalSubspace::General(s) => s.dot(f),
        }
    }

    /// (F, S_jᵀ F) with F = I S_j: for S = σ e_k, F = σ (I_O e_k, e_k × h)
    /// and S_jᵀ F = (I_O)_kk.
    #[inline(always)]
    pub(crate) fn momentum(&self, inertia: &SpatialInertia) -> (Force, f64) {
        match *self {
            LocalSubspace::Coordinate { k, sign } => {
                let h = &inertia.first_moment;
                let e_cross_h = match k {
                    0 => Vector3::new(0.0, -h.z, h.y),
                    1 => Vector3::new(h.z, 0.0, -h.x),
                    _ => Vector3::new(-h.y, h.x, 0.0),
                };
                let force = Force {
                    angular: inertia.rotational.column(k) * sign,
                    linear: e_cross_h * sign,
                };
                (force, inertia.rotational[(k, k)])
            }
            LocalSubspace::General(s) => {
                let force = inertia.apply(&s);
                (force, s.dot(&force))
            }
        }
    }
}

/// `Some((k, σ))` when `a` = σ e_k exactly.
#[inline(always)]
pub(crate) fn coordinate_axis(a: &Vector3<f64>) -> Option<(usize, f64)> {
    if a.x == 0.0 && a.y == 0.0 {
        Some((2, a.z))
    } else if a.y == 0.0 && a.z == 0.0 {
        Some((0, a.x))
    } else if a.x == 0.0 && a.z == 0.0 {
        Some((1, a.y))
    } else {
        None
    }
}

/// ^λT_j, specialised when it is a turn about a coordinate axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum LocalTransform {
    /// A revolute joint about σ e_k whose placement does not rotate (most
    /// Allegro joints, every D-H joint with α = 0): R = R(e_k, φ) with
    /// φ = σ θ, (cos φ, sin φ) = (c, s), t = the placement's translation.
    /// With (i, j) the axes after k in cyclic order, R v = v except
    /// (R v)_i = c v_i − s v_j, (R v)_j = s v_i + c v_j.
    AxisTurn {
        k: usize,
        c: f64,
        s: f64,
        t: Vector3<f64>,
    },
    /// Any other joint: (R, t) = placement · motion(θ).
    General(Pose),
}

impl LocalTransform {
    /// ^λT_j of `joint` at joint position θ; `subspace` is its
    /// [`LocalSubspace::of`].
    #[inline]
    pub(crate) fn of(joint: &Joint, theta: f64, subspace: &LocalSubspace) -> Self {
        let placement = &joint.placement;
        if let LocalSubspace::Coordinate { k, sign } = *subspace {
            if placement.rotation.matrix() == &Matrix3::identity() {
                let (s, c) = (sign * theta).sin_cos();
                return LocalTransform::AxisTurn {
                    k,
                    c,
                    s,
                    t: placement.translation.vector,
                };
            }
        }
        LocalTransform::General(joint.local_pose(theta))
    }

    /// A force of frame j in the parent frame: X* f = (R n + t × R f, R f).
    #[inline(always)]
    pub(crate) fn force_to_parent(&self, f: &Force) -> Force {
        match *self {
            LocalTransform::AxisTurn { k, c, s, t } => {
                let linear = turn(k, c, s, &f.linear);
                Force {
                    angular: turn(k, c, s, &f.angular) + t.cross(&linear),
                    linear,
                }
            }
            LocalTransform::General(ref pose) => f.to_parent(pose),
        }
    }

    /// S_λᵀ (X* f): the pairing of a force of frame j, moved to the parent,
    /// with the parent's motion subspace, for the last step of a chain. For
    /// S_λ = σ e_k only component k is formed, for a general (R, t)
    /// σ (R_k · n + t_a (R_b · f) − t_b (R_a · f)) with R_k the k-th row of R
    /// and (a, b) the axes after k.
    #[inline(always)]
    pub(crate) fn project_to_parent(&self, subspace: &LocalSubspace, f: &Force) -> f64 {
        match (self, *subspace) {
            (LocalTransform::General(pose), LocalSubspace::Coordinate { k, sign }) => {
                let r = pose.rotation.matrix();
                let t = &pose.translation.vector;
                let (a, b) = match k {
                    0 => (1, 2),
                    1 => (2, 0),
                    _ => (0, 1),
                };
                let row = |i: usize, v: &Vector3<f64>| {
                    r[(i, 0)] * v.x + r[(i, 1)] * v.y + r[(i, 2)] * v.z
                };
                sign * (row(k, &f.angular) + t[a] * row(b, &f.linear) - t[b] * row(a, &f.linear))
            }
            (
                &LocalTransform::AxisTurn { k: axis, c, s, t },
                LocalSubspace::Coordinate { k, sign },
            ) => {
                let n = turn(axis, c, s, &f.angular);
                let g = turn(axis, c, s, &f.linear);
                let (a, b) = match k {
                    0 => (1, 2),
                    1 => (2, 0),
                    _ => (0, 1),
                };
                sign * (n[k] + t[a] * g[b] - t[b] * g[a])
            }
            _ => subspace.dot(&self.force_to_parent(f)),
        }
    }

    /// An inertia of frame j in the parent frame: rotated (h ← R h,
    /// I_O ← R I_O Rᵀ), then translated by t. For a turn about e_k only the
    /// (i, j) block and the (i, k), (j, k) entries of I_O change:
    /// I'_ii = c² I_ii − 2cs I_ij + s² I_jj, I'_jj = s² I_ii + 2cs I_ij + c² I_jj,
    /// I'_ij = cs (I_ii − I_jj) + (c² − s²) I_ij, I'_ik = c I_ik − s I_jk,
    /// I'_jk = s I_ik + c I_jk.
    #[inline(always)]
    pub(crate) fn inertia_to_parent(&self, inertia: &SpatialInertia) -> SpatialInertia {
        match *self {
            LocalTransform::AxisTurn { k, c, s, t } => {
                let rotational = match k {
                    0 => turn_symmetric::<1, 2, 0>(c, s, &inertia.rotational),
                    1 => turn_symmetric::<2, 0, 1>(c, s, &inertia.rotational),
                    _ => turn_symmetric::<0, 1, 2>(c, s, &inertia.rotational),
                };
                SpatialInertia {
                    mass: inertia.mass,
                    first_moment: turn(k, c, s, &inertia.first_moment),
                    rotational,
                }
                .translated(&t)
            }
            LocalTransform::General(ref pose) => inertia.to_parent(pose),
        }
    }
}

/// R(e_k, φ) v.
#[inline(always)]
fn turn(k: usize, c: f64, s: f64, v: &Vector3<f64>) -> Vector3<f64> {
    match k {
        0 => Vector3::new(v.x, c * v.y - s * v.z, s * v.y + c * v.z),
        1 => Vector3::new(s * v.z + c * v.x, v.y, c * v.z - s * v.x),
        _ => Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z),
    }
}

/// R(e_K, φ) S R(e_K, φ)ᵀ for a symmetric S, (I, J) the axes after K.
#[inline(always)]
fn turn_symmetric<const I: usize, const J: usize, const K: usize>(
    c: f64,
    s: f64,
    m: &Matrix3<f64>,
) -> Matrix3<f64> {
    let (sii, sjj, sij) = (m[(I, I)], m[(J, J)], m[(I, J)]);
    let (sik, sjk) = (m[(I, K)], m[(J, K)]);
    let (cc, ss, cs) = (c * c, s * s, c * s);
    let cs2 = 2.0 * cs * sij;
    let mut out = Matrix3::zeros();
    out[(I, I)] = cc * sii - cs2 + ss * sjj;
    out[(J, J)] = ss * sii + cs2 + cc * sjj;
    let ij = cs * (sii - sjj) + (cc - ss) * sij;
    out[(I, J)] = ij;
    out[(J, I)] = ij;
    let ik = c * sik - s * sjk;
    let jk = s * sik + c * sjk;
    out[(I, K)] = ik;
    out[(K, I)] = ik;
    out[(J, K)] = jk;
    out[(K, J)] = jk;
    out[(K, K)] = m[(K, K)];
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use hand_kinematics::JointSpec;

    /// Every specialised joint agrees with the general (R, t) of
    /// `Joint::local_pose` on forces and inertias.
    #[test]
    fn axis_turns_agree_with_the_general_transform() {
        let inertia = SpatialInertia::from_com(
            0.3,
            &Vector3::new(0.01, -0.02, 0.015),
            &(Matrix3::new(3.0, 0.2, -0.1, 0.2, 2.0, 0.3, -0.1, 0.3, 1.5) * 1e-4),
        );
        let f = Force {
            angular: Vector3::new(0.3, -0.2, 0.5),
            linear: Vector3::new(-1.0, 0.4, 0.7),
        };
        for axis in [
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            -Vector3::x(),
            -Vector3::y(),
            -Vector3::z(),
        ] {
            let mut builder = hand_kinematics::ModelBuilder::new("m");
            builder
                .add_joint(JointSpec::revolute(
                    "j",
                    None,
                    Pose::translation(0.02, -0.01, 0.03),
                    axis,
                    -2.0,
                    2.0,
                ))
                .unwrap();
            let model = builder.build().unwrap();
            let joint = &model.joints()[0];
            let theta = 0.7;
            let special = LocalTransform::of(joint, theta, &LocalSubspace::of(joint));
            assert!(matches!(special, LocalTransform::AxisTurn { .. }), "{axis}");
            let general = LocalTransform::General(joint.local_pose(theta));
            let (a, b) = (special.force_to_parent(&f), general.force_to_parent(&f));
            assert!((a.angular - b.angular).norm() + (a.linear - b.linear).norm() < 1e-15);
            let (a, b) = (
                special.inertia_to_parent(&inertia),
                general.inertia_to_parent(&inertia),
            );
            assert!((a.first_moment - b.first_moment).norm() < 1e-16);
            assert!((a.rotational - b.rotational).norm() < 1e-16, "{axis}");
        }
    }
}
