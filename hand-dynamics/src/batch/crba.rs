//! CRBA for a block of states: `crate::crba` in body frames, in lanes.

use hand_kinematics::Model;

use super::buffers::{Buffers, LaneTransform};
use super::lane_sin_cos::sin_cos;
use super::lane_spatial::{LaneForce, LaneInertia, M3, V3};
use super::lanes::Lanes;
use super::local_pose::{local_pose, placement_is_translation};
use crate::local_transform::LocalSubspace;
use crate::spatial::SpatialInertia;

/// M(q) of the block (q in `buffers.q`) into `buffers.out` (nq × nq, both
/// triangles), by the composite rigid-body algorithm of [`crate::crba()`]:
/// from the leaves, F = I^c_j S_j, M_θ(j, j) = S_jᵀ F + armature_j, for
/// every ancestor i, F ← ^λX*_child F and M_θ(i, j) = S_iᵀ F, then
/// I^c_λ += ^λX*_j I^c_j ^jX_λ; M(c_i, c_j) += r_i r_j M_θ(i, j).
#[inline(always)]
pub(crate) fn crba_block<const N: usize>(model: &Model, b: &mut Buffers<N>) {
    let joints = model.joints();
    for (j, joint) in joints.iter().enumerate() {
        if joint.parent.is_some() {
            let coupling = &joint.coupling;
            let theta = b.q[coupling.coordinate] * coupling.ratio + Lanes::splat(coupling.offset);
            b.local_transforms[j] = transform_of(joint, theta);
        }
        let body = &joint.inertia;
        let inertia = SpatialInertia::from_com(body.mass, &body.com, &body.inertia);
        let composite = &mut b.composites[j];
        composite.mass = Lanes::splat(inertia.mass);
        composite.first_moment = V3::splat(&inertia.first_moment);
        composite.rotational.m = M3::splat(&inertia.rotational).m;
    }
    let nq = model.nq();
    let m = &mut b.out;
    m.fill(Lanes::zero());
    for j in (0..joints.len()).rev() {
        let joint = &joints[j];
        let (ancestors, own) = b.composites.split_at_mut(j);
        let composite = &own[0];
        let subspace_j = LocalSubspace::of(joint);
        let (mut force, diagonal) = momentum(&subspace_j, composite);
        let (cj, rj) = (joint.coupling.coordinate, joint.coupling.ratio);
        m[cj * nq + cj] += (diagonal + Lanes::splat(joint.dynamics.armature)) * (rj * rj);
        let mut child = j;
        while let Some(i) = joints[child].parent {
            let transform = &b.local_transforms[child];
            let subspace = LocalSubspace::of(&joints[i]);
            let pairing = if joints[i].parent.is_none() {
                project_to_parent(transform, &subspace, &force)
            } else {
                force = force_to_parent(transform, &force);
                dot(&subspace, &force)
            };
            let (ci, ri) = (joints[i].coupling.coordinate, joints[i].coupling.ratio);
            let mij = pairing * (ri * rj);
            m[ci * nq + cj] += mij;
            m[cj * nq + ci] += mij;
            child = i;
        }
        if let Some(p) = joint.parent {
            let moved = inertia_to_parent(&b.local_transforms[j], composite);
            let parent = &mut ancestors[p];
            parent.mass += moved.mass;
            parent.first_moment += moved.first_moment;
            parent.rotational = parent.rotational + moved.rotational;
        }
    }
}

/// ^λT_j at θ: an axis turn when the joint turns about σ e_k and its
/// placement does not rotate, otherwise (R, t) = placement · motion(θ).
#[inline(always)]
fn transform_of<const N: usize>(
    joint: &hand_kinematics::Joint,
    theta: Lanes<N>,
) -> LaneTransform<N> {
    if let LocalSubspace::Coordinate { k, sign } = LocalSubspace::of(joint) {
        if placement_is_translation(joint) {
            let (s, c) = sin_cos(theta * sign);
            return LaneTransform::AxisTurn {
                k,
                c,
                s,
                t: V3::splat(&joint.placement.translation.vector),
            };
        }
    }
    let (r, t) = local_pose(joint, theta);
    LaneTransform::General { r, t }
}

/// S_jᵀ f.
#[inline(always)]
fn dot<const N: usize>(subspace: &LocalSubspace, f: &LaneForce<N>) -> Lanes<N> {
    match *subspace {
        LocalSubspace::Coordinate { k, sign } => f.angular.get(k) * sign,
        LocalSubspace::General(s) => {
            f.angular.x * s.angular.x
                + f.angular.y * s.angular.y
                + f.angular.z * s.angular.z
                + (f.linear.x * s.linear.x + f.linear.y * s.linear.y + f.linear.z * s.linear.z)
        }
    }
}

/// (F, S_jᵀ F) with F = I S_j: for S = σ e_k, F = σ (I_O e_k, e_k × h) and
/// S_jᵀ F = (I_O)_kk.
#[inline(always)]
fn momentum<const N: usize>(
    subspace: &LocalSubspace,
    inertia: &LaneInertia<N>,
) -> (LaneForce<N>, Lanes<N>) {
    match *subspace {
        LocalSubspace::Coordinate { k, sign } => {
            let h = &inertia.first_moment;
            let zero = Lanes::zero();
            let e_cross_h = match k {
                0 => V3 {
                    x: zero,
                    y: -h.z,
                    z: h.y,
                },
                1 => V3 {
                    x: h.z,
                    y: zero,
                    z: -h.x,
                },
                _ => V3 {
                    x: -h.y,
                    y: h.x,
                    z: zero,
                },
            };
            let sign = Lanes::splat(sign);
            let force = LaneForce {
                angular: inertia.rotational.column(k).scale(sign),
                linear: e_cross_h.scale(sign),
            };
            (force, inertia.rotational.m[k][k])
        }
        LocalSubspace::General(s) => {
            let motion = super::lane_spatial::LaneMotion {
                angular: V3::splat(&s.angular),
                linear: V3::splat(&s.linear),
            };
            let force = inertia.apply(&motion);
            let pairing = dot(subspace, &force);
            (force, pairing)
        }
    }
}

/// X* f = (R n + t × R f, R f).
#[inline(always)]
fn force_to_parent<const N: usize>(transform: &LaneTransform<N>, f: &LaneForce<N>) -> LaneForce<N> {
    match transform {
        LaneTransform::AxisTurn { k, c, s, t } => {
            let linear = f.linear.turned(*k, *c, *s);
            LaneForce {
                angular: f.angular.turned(*k, *c, *s) + t.cross(&linear),
                linear,
            }
        }
        LaneTransform::General { r, t } => {
            let linear = r.apply(&f.linear);
            LaneForce {
                angular: r.apply(&f.angular) + t.cross(&linear),
                linear,
            }
        }
    }
}

/// S_λᵀ (X* f), for S_λ = σ e_k only component k:
/// σ ((R n)_k + t_a (R f)_b − t_b (R f)_a), (a, b) the axes after k.
#[inline(always)]
fn project_to_parent<const N: usize>(
    transform: &LaneTransform<N>,
    subspace: &LocalSubspace,
    f: &LaneForce<N>,
) -> Lanes<N> {
    match *subspace {
        LocalSubspace::Coordinate { k, sign } => {
            let (a, b) = ((k + 1) % 3, (k + 2) % 3);
            let (n, g, t) = match transform {
                LaneTransform::AxisTurn { k: axis, c, s, t } => (
                    f.angular.turned(*axis, *c, *s),
                    f.linear.turned(*axis, *c, *s),
                    t,
                ),
                LaneTransform::General { r, t } => (r.apply(&f.angular), r.apply(&f.linear), t),
            };
            (n.get(k) + t.get(a) * g.get(b) - t.get(b) * g.get(a)) * sign
        }
        LocalSubspace::General(_) => dot(subspace, &force_to_parent(transform, f)),
    }
}

/// An inertia of frame j in the parent frame: rotated (h ← R h,
/// I_O ← R I_O Rᵀ), then translated by t.
#[inline(always)]
fn inertia_to_parent<const N: usize>(
    transform: &LaneTransform<N>,
    inertia: &LaneInertia<N>,
) -> LaneInertia<N> {
    let (rotated, t) = match transform {
        LaneTransform::AxisTurn { k, c, s, t } => (
            LaneInertia {
                mass: inertia.mass,
                first_moment: inertia.first_moment.turned(*k, *c, *s),
                rotational: turn_symmetric(*k, *c, *s, &inertia.rotational),
            },
            t,
        ),
        LaneTransform::General { r, t } => {
            let ri = r.mul(&inertia.rotational);
            let entry = |i: usize, j: usize| {
                ri.m[i][0] * r.m[j][0] + ri.m[i][1] * r.m[j][1] + ri.m[i][2] * r.m[j][2]
            };
            let (xy, xz, yz) = (entry(0, 1), entry(0, 2), entry(1, 2));
            (
                LaneInertia {
                    mass: inertia.mass,
                    first_moment: r.apply(&inertia.first_moment),
                    rotational: M3 {
                        m: [
                            [entry(0, 0), xy, xz],
                            [xy, entry(1, 1), yz],
                            [xz, yz, entry(2, 2)],
                        ],
                    },
                },
                t,
            )
        }
    };
    translated(&rotated, t)
}

/// The inertia about a new origin at −t: h' = h + m t and, with
/// u = h + (m/2) t, I'_O = I_O − (t uᵀ + u tᵀ) + 2 (t·u) 1
/// ([`SpatialInertia::translated`]).
#[inline(always)]
fn translated<const N: usize>(inertia: &LaneInertia<N>, t: &V3<N>) -> LaneInertia<N> {
    let m = inertia.mass;
    let u = inertia.first_moment + t.scale(m * 0.5);
    let d = t.dot(&u) * 2.0;
    let (xy, xz, yz) = (
        t.x * u.y + u.x * t.y,
        t.x * u.z + u.x * t.z,
        t.y * u.z + u.y * t.z,
    );
    let i = &inertia.rotational.m;
    LaneInertia {
        mass: m,
        first_moment: inertia.first_moment + t.scale(m),
        rotational: M3 {
            m: [
                [i[0][0] + (d - t.x * u.x * 2.0), i[0][1] - xy, i[0][2] - xz],
                [i[1][0] - xy, i[1][1] + (d - t.y * u.y * 2.0), i[1][2] - yz],
                [i[2][0] - xz, i[2][1] - yz, i[2][2] + (d - t.z * u.z * 2.0)],
            ],
        },
    }
}

/// R(e_k, φ) S R(e_k, φ)ᵀ for a symmetric S, (i, j) the axes after k:
/// S'_ii = c² S_ii − 2cs S_ij + s² S_jj, S'_jj = s² S_ii + 2cs S_ij + c² S_jj,
/// S'_ij = cs (S_ii − S_jj) + (c² − s²) S_ij, S'_ik = c S_ik − s S_jk,
/// S'_jk = s S_ik + c S_jk.
#[inline(always)]
fn turn_symmetric<const N: usize>(k: usize, c: Lanes<N>, s: Lanes<N>, m: &M3<N>) -> M3<N> {
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let (sii, sjj, sij) = (m.m[i][i], m.m[j][j], m.m[i][j]);
    let (sik, sjk) = (m.m[i][k], m.m[j][k]);
    let (cc, ss, cs) = (c * c, s * s, c * s);
    let cs2 = cs * sij * 2.0;
    let mut out = *m;
    out.m[i][i] = cc * sii - cs2 + ss * sjj;
    out.m[j][j] = ss * sii + cs2 + cc * sjj;
    let ij = cs * (sii - sjj) + (cc - ss) * sij;
    out.m[i][j] = ij;
    out.m[j][i] = ij;
    let ik = c * sik - s * sjk;
    let jk = s * sik + c * sjk;
    out.m[i][k] = ik;
    out.m[k][i] = ik;
    out.m[j][k] = jk;
    out.m[k][j] = jk;
    out
}
