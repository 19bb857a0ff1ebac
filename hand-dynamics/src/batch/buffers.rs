//! The working memory of one block of N states, sized once from a model.

use hand_kinematics::Model;

use super::lane_spatial::{LaneForce, LaneInertia, LaneMotion, M3, V3};
use super::lanes::Lanes;

/// A body frame in its parent frame, per lane: a turn about σ e_k of a
/// placement that does not rotate (c, s of σθ, t the placement's origin),
/// or any (R, t).
#[derive(Debug, Clone, Copy)]
pub(crate) enum LaneTransform<const N: usize> {
    AxisTurn {
        k: usize,
        c: Lanes<N>,
        s: Lanes<N>,
        t: V3<N>,
    },
    General {
        r: M3<N>,
        t: V3<N>,
    },
}

/// Buffers of the batch algorithms for a block of N states: one entry per
/// joint (or coordinate) of lanes.
#[derive(Debug, Clone)]
pub(crate) struct Buffers<const N: usize> {
    /// q, q̇ and the third argument (q̈ or τ) of the block, per coordinate.
    pub(crate) q: Vec<Lanes<N>>,
    pub(crate) qd: Vec<Lanes<N>>,
    pub(crate) x: Vec<Lanes<N>>,
    /// The block's results: τ or q̈ (nq), or M (nq × nq).
    pub(crate) out: Vec<Lanes<N>>,
    pub(crate) joint_velocities: Vec<Lanes<N>>,
    pub(crate) joint_accelerations: Vec<Lanes<N>>,
    /// World pose of every body.
    pub(crate) rotations: Vec<M3<N>>,
    pub(crate) translations: Vec<V3<N>>,
    /// World motion subspaces and inertias.
    pub(crate) subspaces: Vec<LaneMotion<N>>,
    pub(crate) inertias: Vec<LaneInertia<N>>,
    pub(crate) velocities: Vec<LaneMotion<N>>,
    pub(crate) accelerations: Vec<LaneMotion<N>>,
    pub(crate) forces: Vec<LaneForce<N>>,
    /// CRBA: body frame in parent frame, composite inertias in body frames.
    pub(crate) local_transforms: Vec<LaneTransform<N>>,
    pub(crate) composites: Vec<LaneInertia<N>>,
    /// ABA: articulated inertias (rows of [angular; linear]) and bias
    /// forces, U = I^A S, D, u and c = v × S θ̇.
    pub(crate) articulated: Vec<[[Lanes<N>; 6]; 6]>,
    pub(crate) bias: Vec<[Lanes<N>; 6]>,
    pub(crate) aba_u: Vec<[Lanes<N>; 6]>,
    pub(crate) aba_d: Vec<Lanes<N>>,
    pub(crate) aba_small_u: Vec<Lanes<N>>,
    pub(crate) aba_c: Vec<LaneMotion<N>>,
    /// ABA: body accelerations of pass 3.
    pub(crate) aba_accelerations: Vec<[Lanes<N>; 6]>,
}

impl<const N: usize> Buffers<N> {
    pub(crate) fn new(model: &Model) -> Self {
        let (nj, nq) = (model.nj(), model.nq());
        let zero = Lanes::zero();
        let identity = M3::splat(&nalgebra::Matrix3::identity());
        let inertia = LaneInertia {
            mass: zero,
            first_moment: V3::zero(),
            rotational: identity,
        };
        Self {
            q: vec![zero; nq],
            qd: vec![zero; nq],
            x: vec![zero; nq],
            out: vec![zero; nq * nq],
            joint_velocities: vec![zero; nj],
            joint_accelerations: vec![zero; nj],
            rotations: vec![identity; nj],
            translations: vec![V3::zero(); nj],
            subspaces: vec![LaneMotion::zero(); nj],
            inertias: vec![inertia; nj],
            velocities: vec![LaneMotion::zero(); nj],
            accelerations: vec![LaneMotion::zero(); nj],
            forces: vec![LaneForce::zero(); nj],
            local_transforms: vec![
                LaneTransform::General {
                    r: identity,
                    t: V3::zero()
                };
                nj
            ],
            composites: vec![inertia; nj],
            articulated: vec![[[zero; 6]; 6]; nj],
            bias: vec![[zero; 6]; nj],
            aba_u: vec![[zero; 6]; nj],
            aba_d: vec![zero; nj],
            aba_small_u: vec![zero; nj],
            aba_c: vec![LaneMotion::zero(); nj],
            aba_accelerations: vec![[zero; 6]; nj],
        }
    }

    /// `true` when these buffers fit `model` (nj joints, nq coordinates).
    pub(crate) fn fits(&self, model: &Model) -> bool {
        self.q.len() == model.nq() && self.rotations.len() == model.nj()
    }
}
