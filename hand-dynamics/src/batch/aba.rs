//! ABA for a block of states: the passes of `crate::aba` in lanes.

use hand_kinematics::Model;

use super::buffers::Buffers;
use super::lane_spatial::{LaneForce, LaneInertia, LaneMotion};
use super::lanes::Lanes;
use super::position_terms::update_position_terms;

/// (ω, v) or (n, f) as six lanes in [angular; linear] order.
#[inline(always)]
fn six<const N: usize>(
    angular: &super::lane_spatial::V3<N>,
    linear: &super::lane_spatial::V3<N>,
) -> [Lanes<N>; 6] {
    [
        angular.x, angular.y, angular.z, linear.x, linear.y, linear.z,
    ]
}

#[inline(always)]
fn motion_six<const N: usize>(m: &LaneMotion<N>) -> [Lanes<N>; 6] {
    six(&m.angular, &m.linear)
}

#[inline(always)]
fn force_six<const N: usize>(f: &LaneForce<N>) -> [Lanes<N>; 6] {
    six(&f.angular, &f.linear)
}

#[inline(always)]
fn dot6<const N: usize>(a: &[Lanes<N>; 6], b: &[Lanes<N>; 6]) -> Lanes<N> {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5]
}

#[inline(always)]
fn apply6<const N: usize>(m: &[[Lanes<N>; 6]; 6], v: &[Lanes<N>; 6]) -> [Lanes<N>; 6] {
    let mut out = [Lanes::zero(); 6];
    for (o, row) in out.iter_mut().zip(m) {
        *o = dot6(row, v);
    }
    out
}

/// The 6 × 6 matrix [[I_O, h×], [−h×, m 1]] of a spatial inertia.
#[inline(always)]
fn inertia_matrix<const N: usize>(i: &LaneInertia<N>) -> [[Lanes<N>; 6]; 6] {
    let h = &i.first_moment;
    let zero = Lanes::zero();
    let mut m = [[zero; 6]; 6];
    for (r, row) in i.rotational.m.iter().enumerate() {
        m[r][..3].copy_from_slice(row);
        m[r + 3][r + 3] = i.mass;
    }
    // h× in the upper right block, −h× = (h×)ᵀ in the lower left.
    (m[0][4], m[0][5], m[1][3], m[1][5], m[2][3], m[2][4]) = (-h.z, h.y, h.z, -h.x, -h.y, h.x);
    (m[4][0], m[5][0], m[3][1], m[5][1], m[3][2], m[4][2]) = (-h.z, h.y, h.z, -h.x, -h.y, h.x);
    m
}

/// q̈ = ABA(q, q̇, τ) of the block (q, q̇, τ in `buffers.q`, `qd`, `x`) into
/// `buffers.out[..nq]`, for a model without couplings: pass 1,
/// v_j = v_λ + S_j q̇_j, c_j = v_j × S_j q̇_j, I^A_j = I_j,
/// p^A_j = v_j ×* I_j v_j; pass 2 (leaves to root), U = I^A S,
/// D = Sᵀ U + armature, u = τ − Sᵀ p^A, I^A_λ += I^A − U Uᵀ/D,
/// p^A_λ += p^A + I^a c + U u/D (with I^a c = I^A c − U (Uᵀ c)/D); pass 3, a' = a_λ + c,
/// q̈ = (u − Uᵀ a')/D, a = a' + S q̈ with a_0 = (0, −g). Returns the first
/// joint whose D is not finite and > 0 in some lane, and that lane.
#[inline(always)]
pub(crate) fn aba_block<const N: usize>(
    model: &Model,
    b: &mut Buffers<N>,
) -> Result<(), (usize, usize, f64)> {
    let (q, qd, tau) = (
        std::mem::take(&mut b.q),
        std::mem::take(&mut b.qd),
        std::mem::take(&mut b.x),
    );
    update_position_terms(model, b, &q, &qd);
    (b.q, b.qd) = (q, qd);
    let joints = model.joints();
    for (j, joint) in joints.iter().enumerate() {
        let s = b.subspaces[j];
        let sv = s.scale(b.joint_velocities[j]);
        let v = match joint.parent {
            Some(p) => b.velocities[p] + sv,
            None => sv,
        };
        b.velocities[j] = v;
        b.aba_c[j] = v.cross(&sv);
        let inertia = &b.inertias[j];
        b.articulated[j] = inertia_matrix(inertia);
        b.bias[j] = force_six(&v.cross_force(&inertia.apply(&v)));
    }
    let mut singular = None;
    for j in (0..joints.len()).rev() {
        let joint = &joints[j];
        let s = motion_six(&b.subspaces[j]);
        let u_vec = apply6(&b.articulated[j], &s);
        let d = dot6(&s, &u_vec) + Lanes::splat(joint.dynamics.armature);
        if singular.is_none() {
            if let Some(lane) = d.0.iter().position(|d| !(d.is_finite() && *d > 0.0)) {
                singular = Some((j, lane, d.0[lane]));
            }
        }
        let u = tau[joint.coupling.coordinate] - dot6(&s, &b.bias[j]);
        b.aba_u[j] = u_vec;
        b.aba_d[j] = d;
        b.aba_small_u[j] = u;
        if let Some(p) = joint.parent {
            let inverse_d = Lanes::splat(1.0) / d;
            let c = motion_six(&b.aba_c[j]);
            let iac = apply6(&b.articulated[j], &c);
            let uc = dot6(&u_vec, &c);
            let gain = (u - uc) * inverse_d;
            let (before, after) = b.articulated.split_at_mut(j);
            let (parent, own) = (&mut before[p], &after[0]);
            let bias = b.bias[j];
            for r in 0..6 {
                let scaled = u_vec[r] * inverse_d;
                b.bias[p][r] += bias[r] + iac[r] + u_vec[r] * gain;
                for col in 0..6 {
                    parent[r][col] += own[r][col] - scaled * u_vec[col];
                }
            }
        }
    }
    b.x = tau;
    if let Some(found) = singular {
        return Err(found);
    }
    let g = model.gravity();
    let base = [
        Lanes::zero(),
        Lanes::zero(),
        Lanes::zero(),
        Lanes::splat(-g.x),
        Lanes::splat(-g.y),
        Lanes::splat(-g.z),
    ];
    for (j, joint) in joints.iter().enumerate() {
        let ap = joint.parent.map_or(base, |p| b.aba_accelerations[p]);
        let c = motion_six(&b.aba_c[j]);
        let mut a_prime = ap;
        for (a, c) in a_prime.iter_mut().zip(&c) {
            *a += *c;
        }
        let qdd = (b.aba_small_u[j] - dot6(&b.aba_u[j], &a_prime)) / b.aba_d[j];
        b.out[joint.coupling.coordinate] = qdd;
        let s = motion_six(&b.subspaces[j]);
        for (a, s) in a_prime.iter_mut().zip(&s) {
            *a += *s * qdd;
        }
        b.aba_accelerations[j] = a_prime;
    }
    Ok(())
}
