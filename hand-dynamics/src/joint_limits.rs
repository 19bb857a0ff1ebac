//! Joint limits as unilateral stops for the integrators.

use hand_kinematics::{cholesky_in_place, cholesky_solve_in_place, Model};
use nalgebra::DMatrix;

use crate::crba::crba;
use crate::data::DynamicsData;
use crate::error::{DynamicsError, Result};
use crate::forward_dynamics::{accumulate_passive_torques, forward_dynamics};
use crate::forward_dynamics_derivatives::{forward_dynamics_derivatives, subtract_damping};
use crate::gravity::nonlinear_effects;
use crate::rnea_derivatives::rnea_derivatives;

/// Limits of one model and the buffers of the held-set solve (no
/// allocation after [`JointLimitStop::new`]).
///
/// A coordinate i sits on a stop when qᵢ ≥ upperᵢ (side sᵢ = +1) or
/// qᵢ ≤ lowerᵢ (sᵢ = −1). In an acceleration evaluation (RK4) it is *held* (q̈ᵢ = 0) when its
/// velocity does not point back into the range (sᵢ q̇ᵢ ≥ 0) and the stop has
/// to push to hold it: the stop torque λ in M q̈ + C q̇ + G = τ + τ_p + λ
/// must point inward, sᵢ λᵢ ≤ 0. The held set is found by an active-set
/// iteration (hold every coordinate pushing outward, release the one whose
/// stop would have to pull most, hold the free one accelerating outward
/// most, repeat); the free coordinates F then move with
/// q̈_F = M_FF⁻¹ (τ + τ_p − C q̇ − G)_F. Without this, a distal joint
/// clamped on its stop would still drag its proximal joint by the reaction
/// of an acceleration that never happens.
///
/// M is block diagonal over the independent kinematic trees of a fixed-base
/// model (M(i, j) ≠ 0 only when a joint of i and a joint of j lie on one
/// root-to-leaf path): on a hand, one block per finger. The held set is
/// solved per block, and only in the blocks where a stop pushes, so a
/// 20-joint hand with every finger on its stops factors five 4 × 4 blocks
/// instead of one 20 × 20 matrix per pass.
///
/// The velocity-level schemes (semi-implicit Euler, the implicit step) hold
/// at the velocity instead (`JointLimitStop::constrain_velocity`): the
/// end-of-step velocity v⁺ = argmin ½ (v − v_free)ᵀ A (v − v_free) subject to
/// sᵢ vᵢ ≤ 0 on the stops, by the same active-set iteration on
/// A v = A v_free + λ (held vᵢ = 0, λ inward).
///
/// After every step the state is made admissible by an inelastic impact
/// ([`JointLimitStop::impact`]): q ← clamp(q, lower, upper), and where a
/// coordinate on a stop moves outward the stop impulses take the velocity to
/// the kinetic-energy projection onto the admissible cone,
/// q̇⁺ = argmin ½ (v − q̇)ᵀ M (v − q̇) subject to sᵢ vᵢ ≤ 0 on the stops, by
/// the same active-set iteration (held coordinates stop, vᵢ = 0; the others
/// of their block move with v_F = q̇_F + M_FF⁻¹ M_FH q̇_H). Zeroing the
/// outward velocity alone would drag the rest of a finger through the
/// coupling of M and can add kinetic energy; the projection onto a cone
/// through 0 never does: q̇⁺ᵀ M q̇⁺ ≤ q̇ᵀ M q̇.
#[derive(Debug, Clone)]
pub struct JointLimitStop {
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// Coordinates of block b: `members[starts[b]..starts[b + 1]]`.
    members: Vec<usize>,
    starts: Vec<usize>,
    held: Vec<bool>,
    free: Vec<usize>,
    rhs: Vec<f64>,
    free_rhs: Vec<f64>,
    solution: Vec<f64>,
    /// v_free of a velocity-level step.
    velocity: Vec<f64>,
    /// q̈ of [`Self::acceleration_derivatives`].
    held_acceleration: Vec<f64>,
    factor: DMatrix<f64>,
}

impl JointLimitStop {
    /// The stops of `model`'s coordinates (±∞ limits never engage).
    pub fn new(model: &Model) -> Self {
        let n = model.nq();
        let (members, starts) = coordinate_blocks(model);
        Self {
            lower: model.lower_limits().as_slice().to_vec(),
            upper: model.upper_limits().as_slice().to_vec(),
            members,
            starts,
            held: vec![false; n],
            free: Vec::with_capacity(n),
            rhs: vec![0.0; n],
            free_rhs: Vec::with_capacity(n),
            solution: vec![0.0; n],
            velocity: vec![0.0; n],
            held_acceleration: vec![0.0; n],
            factor: DMatrix::zeros(n, n),
        }
    }

    /// Number of coordinates.
    pub fn len(&self) -> usize {
        self.lower.len()
    }

    /// True for a model without coordinates.
    pub fn is_empty(&self) -> bool {
        self.lower.is_empty()
    }

    /// sᵢ = +1 on the upper stop, −1 on the lower one, 0 inside the range.
    fn side(&self, i: usize, q: f64) -> f64 {
        if q >= self.upper[i] {
            1.0
        } else if q <= self.lower[i] {
            -1.0
        } else {
            0.0
        }
    }

    /// q̈ with the stops (see [`JointLimitStop`]) into `out`. Equal
    /// to [`forward_dynamics()`] when no coordinate is pushed against a stop.
    /// Errors name a model other than the one the stops were built for, an
    /// `out` of the wrong length, or bad q, q̇, τ.
    pub fn acceleration(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        let n = self.len();
        hand_check::check_len("model coordinates of the joint stops", n, model.nq())?;
        hand_check::check_len("joint-stop accelerations out", n, out.len())?;
        out.copy_from_slice(forward_dynamics(model, data, q, qd, tau)?);
        let mut any = false;
        for i in 0..n {
            let s = self.side(i, q[i]);
            self.held[i] = s != 0.0 && s * qd[i] >= 0.0 && s * out[i] > 0.0;
            any |= self.held[i];
        }
        if !any {
            return Ok(());
        }
        // rhs = τ + τ_p − C q̇ − G and M, for the held-set solves.
        self.rhs.copy_from_slice(tau);
        accumulate_passive_torques(model, qd, &mut self.rhs);
        let bias = nonlinear_effects(model, data, q, qd)?;
        for (r, b) in self.rhs.iter_mut().zip(bias) {
            *r -= b;
        }
        crba(model, data, q)?;
        self.solve_held_blocks(model, &data.mass_matrix, q, qd, out)
    }

    /// ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂τ of [`Self::acceleration`] at (q, q̇, τ) with
    /// its held set H fixed. Differentiating M q̈ = τ + τ_p − C q̇ − G + λ
    /// with q̈_H = 0 (the stop torques λ on H only) gives, with P = M_FF⁻¹ on
    /// the free coordinates F and 0 in the rows and columns of H:
    /// ∂q̈/∂q = −P ∂τ/∂q, ∂q̈/∂q̇ = −P (∂τ/∂q̇ + Sᵀ B S), ∂q̈/∂τ = P, with
    /// ∂τ/∂q, ∂τ/∂q̇ those of [`crate::rnea_derivatives`] at the held q̈ and
    /// B = diag(b) the joint damping (the friction's derivative 0). With
    /// nothing held these are [`crate::forward_dynamics_derivatives`]. Where
    /// a change of q or q̇ would take a held coordinate off its stop the set
    /// changes: these are the derivatives on the side that keeps it. The
    /// results are `data.dqdd_dq`, `data.dqdd_dqd`, `data.dqdd_dtau`. Errors
    /// as [`Self::acceleration`], or a singular M_FF. Allocates nothing.
    pub fn acceleration_derivatives<'a>(
        &mut self,
        model: &Model,
        data: &'a mut DynamicsData,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<(&'a DMatrix<f64>, &'a DMatrix<f64>, &'a DMatrix<f64>)> {
        let n = self.len();
        hand_check::check_len("model coordinates of the joint stops", n, model.nq())?;
        // Off every stop nothing can be held: no acceleration solve needed.
        let on_a_stop = q.len() == n && (0..n).any(|i| self.side(i, q[i]) != 0.0);
        if !on_a_stop {
            return forward_dynamics_derivatives(model, data, q, qd, tau);
        }
        let mut qdd = std::mem::take(&mut self.held_acceleration);
        let outcome = self.acceleration(model, data, q, qd, tau, &mut qdd);
        self.held_acceleration = qdd;
        outcome?;
        if !self.held.contains(&true) {
            return forward_dynamics_derivatives(model, data, q, qd, tau);
        }
        // `data.mass_matrix` is M(q) from the held solve's CRBA; the RNEA
        // derivatives leave it as it is.
        rnea_derivatives(model, data, q, qd, &self.held_acceleration)?;
        self.free.clear();
        self.free.extend((0..n).filter(|&i| !self.held[i]));
        self.factor_free(model, &data.mass_matrix)?;
        // P column by column: P e_j = M_FF⁻¹ e_j on F.
        let f = self.free.len();
        let factor = &self.factor.as_slice()[..f * f];
        let p = &mut data.dqdd_dtau;
        p.fill(0.0);
        for (b, &j) in self.free.iter().enumerate() {
            self.free_rhs.clear();
            self.free_rhs
                .extend((0..f).map(|a| if a == b { 1.0 } else { 0.0 }));
            cholesky_solve_in_place(factor, f, &mut self.free_rhs);
            for (&i, &x) in self.free.iter().zip(&self.free_rhs) {
                p[(i, j)] = x;
            }
        }
        let (dtau_dq, dtau_dqd) = (&data.dtau_dq, &data.dtau_dqd);
        data.dqdd_dq.fill(0.0);
        data.dqdd_dqd.fill(0.0);
        for c in 0..n {
            for &i in &self.free {
                let (mut along_q, mut along_qd) = (0.0, 0.0);
                for &k in &self.free {
                    along_q += p[(i, k)] * dtau_dq[(k, c)];
                    along_qd += p[(i, k)] * dtau_dqd[(k, c)];
                }
                data.dqdd_dq[(i, c)] = -along_q;
                data.dqdd_dqd[(i, c)] = -along_qd;
            }
        }
        subtract_damping(model, p, &mut data.dqdd_dqd);
        Ok((&data.dqdd_dq, &data.dqdd_dqd, &data.dqdd_dtau))
    }

    /// True when a coordinate on a stop would end a velocity-level step
    /// moving outward: sᵢ (q̇ᵢ + Δq̇ᵢ) > 0 with Δq̇ = `dv`, the unconstrained
    /// velocity change of the step (then [`Self::constrain_velocity`] has
    /// work to do; marks those coordinates held).
    pub(crate) fn velocity_violated(&mut self, q: &[f64], qd: &[f64], dv: &[f64]) -> bool {
        let mut any = false;
        for i in 0..self.len() {
            let s = self.side(i, q[i]);
            self.held[i] = s != 0.0 && s * (qd[i] + dv[i]) > 0.0;
            any |= self.held[i];
        }
        any
    }

    /// The velocity-level stop of a step of the velocity-level schemes
    /// (semi-implicit Euler, the implicit step), after
    /// [`Self::velocity_violated`] returned true: `dv` holds the
    /// unconstrained Δq̇ of A Δq̇ = rhs (A = M for Euler, M + h D + h² K for
    /// the implicit step; both have the block structure of M), so
    /// v_free = q̇ + Δq̇. On return q̇ + Δq̇ = v⁺ = argmin ½ (v − v_free)ᵀ A
    /// (v − v_free) subject to sᵢ vᵢ ≤ 0 for the coordinates on a stop: the
    /// stop impulses λ = A (v⁺ − v_free) act in the same step as the
    /// torques, inward (sᵢ λᵢ ≤ 0) and only on coordinates that stop
    /// (vᵢ = 0), so a coordinate pressed on its stop rests there.
    pub(crate) fn constrain_velocity(
        &mut self,
        model: &Model,
        a: &DMatrix<f64>,
        q: &[f64],
        qd: &[f64],
        dv: &mut [f64],
    ) -> Result<()> {
        let mut v = std::mem::take(&mut self.velocity);
        for ((v, qd), dv) in v.iter_mut().zip(qd).zip(dv.iter()) {
            *v = qd + dv;
        }
        let result = self.project_velocity(model, a, q, &mut v);
        for ((dv, v), qd) in dv.iter_mut().zip(&v).zip(qd) {
            *dv = v - qd;
        }
        self.velocity = v;
        result
    }

    /// v ← argmin ½ (w − v)ᵀ A (w − v) over w with sᵢ wᵢ ≤ 0 on the stops, in
    /// every block with a held coordinate (the active-set iteration of
    /// [`Self::solve_block`] on A w = A v + λ, held wᵢ = 0).
    fn project_velocity(
        &mut self,
        model: &Model,
        a: &DMatrix<f64>,
        q: &[f64],
        v: &mut [f64],
    ) -> Result<()> {
        for block in 0..self.starts.len() - 1 {
            let (start, end) = (self.starts[block], self.starts[block + 1]);
            if !self.members[start..end].iter().any(|&i| self.held[i]) {
                continue;
            }
            for &i in &self.members[start..end] {
                self.rhs[i] = self.members[start..end]
                    .iter()
                    .map(|&j| a[(i, j)] * v[j])
                    .sum();
            }
            self.solve_block(model, a, q, None, start, end)?;
            for &i in &self.members[start..end] {
                v[i] = self.solution[i];
            }
        }
        Ok(())
    }

    /// Re-solves every block with a held coordinate ([`Self::solve_block`]
    /// on the matrix `m` and `self.rhs`) and writes its solution to `out`.
    fn solve_held_blocks(
        &mut self,
        model: &Model,
        m: &DMatrix<f64>,
        q: &[f64],
        qd: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        for block in 0..self.starts.len() - 1 {
            let (start, end) = (self.starts[block], self.starts[block + 1]);
            if self.members[start..end].iter().any(|&i| self.held[i]) {
                self.solve_block(model, m, q, Some(qd), start, end)?;
                for &i in &self.members[start..end] {
                    out[i] = self.solution[i];
                }
            }
        }
        Ok(())
    }

    /// The active-set iteration on the block `members[start..end]`: each
    /// pass solves for the current held set, then flips the most violated
    /// coordinate, until no condition is violated (the answer, in
    /// `solution`, is the last solve). After 2·size + 2 passes with a
    /// condition still violated it errors, naming the block's first
    /// coordinate ([`DynamicsError::NotConverged`]). A free
    /// coordinate on a stop may be held when its velocity in `qd` does not
    /// point back into the range (every one with `None`).
    fn solve_block(
        &mut self,
        model: &Model,
        m: &DMatrix<f64>,
        q: &[f64],
        qd: Option<&[f64]>,
        start: usize,
        end: usize,
    ) -> Result<()> {
        let size = end - start;
        for pass in 0..(2 * size + 2) {
            self.solve_free(model, m, start, end)?;
            // The most violated condition: a held stop that pulls, or a free
            // coordinate on a stop accelerating outward.
            let block = &self.members[start..end];
            let mut worst: Option<(usize, f64)> = None;
            for &i in block {
                let s = self.side(i, q[i]);
                if s == 0.0 {
                    continue;
                }
                let violation = if self.held[i] {
                    let lambda: f64 = block
                        .iter()
                        .map(|&j| m[(i, j)] * self.solution[j])
                        .sum::<f64>()
                        - self.rhs[i];
                    s * lambda
                } else if qd.is_none_or(|v| s * v[i] >= 0.0) {
                    s * self.solution[i]
                } else {
                    0.0
                };
                if violation > 0.0 && worst.is_none_or(|(_, w)| violation > w) {
                    worst = Some((i, violation));
                }
            }
            match worst {
                Some(_) if pass == 2 * size + 1 => break,
                Some((i, _)) => self.held[i] = !self.held[i],
                None => return Ok(()),
            }
        }
        Err(DynamicsError::NotConverged(format!(
            "the joint-stop active set of `{}` (the block of coordinate `{}`, {size} coordinates, {} passes)",
            model.name,
            model.coordinates()[self.members[start]].name,
            2 * size + 2
        )))
    }

    /// q̈_F = M_FF⁻¹ rhs_F by Cholesky on the free coordinates F of the
    /// block `members[start..end]`, q̈ = 0 on its held ones.
    fn solve_free(
        &mut self,
        model: &Model,
        m: &DMatrix<f64>,
        start: usize,
        end: usize,
    ) -> Result<()> {
        self.free.clear();
        let held = &self.held;
        self.free.extend(
            self.members[start..end]
                .iter()
                .copied()
                .filter(|&i| !held[i]),
        );
        self.factor_free(model, m)?;
        let f = self.free.len();
        self.free_rhs.clear();
        self.free_rhs.extend(self.free.iter().map(|&i| self.rhs[i]));
        cholesky_solve_in_place(&self.factor.as_slice()[..f * f], f, &mut self.free_rhs);
        for &i in &self.members[start..end] {
            self.solution[i] = 0.0;
        }
        for (&i, &x) in self.free.iter().zip(&self.free_rhs) {
            self.solution[i] = x;
        }
        Ok(())
    }

    /// The Cholesky factor of M_FF, F = `self.free`, in the leading f²
    /// entries of `self.factor` (column by column). Errors name the first
    /// coordinate whose pivot is not positive.
    fn factor_free(&mut self, model: &Model, m: &DMatrix<f64>) -> Result<()> {
        let f = self.free.len();
        let factor = &mut self.factor.as_mut_slice()[..f * f];
        for (b, &j) in self.free.iter().enumerate() {
            for (a, &i) in self.free.iter().enumerate() {
                factor[a + b * f] = m[(i, j)];
            }
        }
        cholesky_in_place(factor, f, 0.0).map_err(|pivot| {
            DynamicsError::Singular(format!(
                "mass matrix of the coordinates of `{}` free of their stops (coordinate `{}`)",
                model.name,
                model.coordinates()[self.free[pivot.index]].name
            ))
        })
    }

    /// The inelastic impact (see [`JointLimitStop`]): q ← clamp(q,
    /// lower, upper); where a coordinate on a stop moves outward, q̇ ← the
    /// projection argmin ½ (v − q̇)ᵀ M(q) (v − q̇) subject to sᵢ vᵢ ≤ 0 on the
    /// stops, block by block (one CRBA at the clamped q when a block needs
    /// it). Errors name a model other than the one the stops were built for,
    /// or a singular mass matrix.
    pub fn impact(
        &mut self,
        model: &Model,
        data: &mut DynamicsData,
        q: &mut [f64],
        qd: &mut [f64],
    ) -> Result<()> {
        let n = self.len();
        hand_check::check_len("model coordinates of the joint stops", n, model.nq())?;
        hand_check::check_len("q of the joint-stop impact", n, q.len())?;
        hand_check::check_len("qd of the joint-stop impact", n, qd.len())?;
        let mut any = false;
        for i in 0..n {
            q[i] = q[i].clamp(self.lower[i], self.upper[i]);
            let s = self.side(i, q[i]);
            self.held[i] = s != 0.0 && s * qd[i] > 0.0;
            any |= self.held[i];
        }
        if !any {
            return Ok(());
        }
        crba(model, data, q)?;
        self.project_velocity(model, &data.mass_matrix, q, qd)
    }
}

/// The coordinates grouped into the diagonal blocks of M: coordinates are
/// joined when a joint of one is the parent of a joint of the other (or one
/// coordinate drives both), so each block is one independent kinematic
/// tree of the fixed base. Returns the members block by block (ascending
/// within a block) and the start of each block (plus the end).
fn coordinate_blocks(model: &Model) -> (Vec<usize>, Vec<usize>) {
    let n = model.nq();
    let mut root: Vec<usize> = (0..n).collect();
    fn find(root: &mut [usize], mut i: usize) -> usize {
        while root[i] != i {
            root[i] = root[root[i]];
            i = root[i];
        }
        i
    }
    let joints = model.joints();
    for joint in joints {
        if let Some(p) = joint.parent {
            let (a, b) = (
                find(&mut root, joint.coupling.coordinate),
                find(&mut root, joints[p].coupling.coordinate),
            );
            root[a.max(b)] = a.min(b);
        }
    }
    let labels: Vec<usize> = (0..n).map(|i| find(&mut root, i)).collect();
    let mut members = Vec::with_capacity(n);
    let mut starts = Vec::new();
    for label in 0..n {
        if labels[label] == label {
            starts.push(members.len());
            members.extend((0..n).filter(|&i| labels[i] == label));
        }
    }
    starts.push(members.len());
    (members, starts)
}

#[cfg(test)]
mod tests {
    use super::coordinate_blocks;
    use hand_kinematics::builtin;

    #[test]
    fn a_hand_has_one_block_per_finger_and_a_finger_one_block() {
        let hand = builtin::seed_hand().unwrap();
        let (members, starts) = coordinate_blocks(&hand);
        assert_eq!(starts.len() - 1, hand.fingers().len());
        for finger in hand.fingers() {
            let mut coords = finger.coordinates.clone();
            coords.sort_unstable();
            let first = members.iter().position(|&i| i == coords[0]).unwrap();
            let block = starts.iter().rposition(|&s| s <= first).unwrap();
            assert_eq!(
                &members[starts[block]..starts[block + 1]],
                coords.as_slice()
            );
        }
        let finger = builtin::seed_finger_coupled().unwrap();
        assert_eq!(coordinate_blocks(&finger), (vec![0, 1, 2], vec![0, 3]));
    }
}
