//! Analytic derivatives of the forward dynamics.

use hand_kinematics::Model;
use nalgebra::DMatrix;

use crate::data::DynamicsData;
use crate::error::{check_vector, Result};
use crate::forward_dynamics::{accumulate_passive_torques, cholesky_factor, solve_factored};
use crate::rnea::{newton_euler_passes, rnea_core};
use crate::rnea_derivatives::{derivative_pass, mass_matrix_from_composites, subtree_composites};

/// ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂τ of [`crate::forward_dynamics()`], q̈ = M⁻¹ (τ + τ_p − C q̇ − G)
/// with the passive torques τ_p = −Sᵀ (b θ̇ + τ_f sgn θ̇) and armature in M (on a
/// model without couplings or passive torques, the derivatives of [`crate::aba()`]).
/// Differentiating M q̈ = τ + τ_p − C q̇ − G at q̈:
/// ∂q̈/∂q = −M⁻¹ ∂τ/∂q, ∂q̈/∂q̇ = −M⁻¹ (∂τ/∂q̇ + Sᵀ B S), ∂q̈/∂τ = M⁻¹, with
/// ∂τ/∂q, ∂τ/∂q̇ those of [`crate::rnea_derivatives`] at (q, q̇, q̈), B = diag(b)
/// the joint damping, and the friction's derivative 0 (it is constant for
/// θ̇ ≠ 0). One set of position terms serves everything: an RNEA at q̈ = 0
/// gives C q̇ + G, the subtree composites I^c_j give M (M_θ(i, j) = S_i·I^c_j S_j,
/// the CRBA in world coordinates) and its Cholesky factor L, q̈ solves
/// L Lᵀ q̈ = τ + τ_p − C q̇ − G (the q̈ of [`crate::forward_dynamics()`] up to rounding),
/// the RNEA's passes run again at q̈, then the derivative pass; M⁻¹ = L⁻ᵀ L⁻¹
/// follows the factor's block structure (one block per finger).
/// The results are `data.dqdd_dq`, `data.dqdd_dqd`, `data.dqdd_dtau`; `data.qdd`
/// holds q̈, `data.mass_matrix` M, `data.tau` RNEA(q, q̇, q̈) and
/// `data.dtau_dq`, `data.dtau_dqd` the RNEA derivatives. Errors name a q, q̇
/// or τ of the wrong length or not finite, or a singular M.
pub fn forward_dynamics_derivatives<'a>(
    model: &Model,
    data: &'a mut DynamicsData,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<(&'a DMatrix<f64>, &'a DMatrix<f64>, &'a DMatrix<f64>)> {
    data.check_model(model)?;
    check_vector(model, "tau", tau)?;
    rnea_core(model, data, q, qd, None, &[])?;
    subtree_composites(model, data);
    mass_matrix_from_composites(model, data);
    cholesky_factor(model, data)?;
    let qdd = data.qdd.as_mut_slice();
    qdd.copy_from_slice(tau);
    accumulate_passive_torques(model, qd, qdd);
    for (x, bias) in qdd.iter_mut().zip(data.tau.iter()) {
        *x -= bias;
    }
    solve_factored(&data.mass_matrix_factor, qdd);
    // q̈ taken out of `data` while the passes borrow it.
    let qdd = std::mem::take(&mut data.qdd);
    newton_euler_passes(model, data, Some(qdd.as_slice()), &[]);
    data.qdd = qdd;
    derivative_pass(model, data);
    // L⁻¹ goes through dqdd_dq, which the product below overwrites.
    inverse_from_factor(
        &data.mass_matrix_factor,
        &mut data.dqdd_dq,
        &mut data.dqdd_dtau,
        &mut data.factor_extents,
        &mut data.inverse_extents,
    );
    related_coordinates(model, &mut data.related_first, &mut data.related_last);
    negated_products(
        &data.dqdd_dtau,
        (&data.dtau_dq, &data.dtau_dqd),
        (&mut data.dqdd_dq, &mut data.dqdd_dqd),
        (&data.related_first, &data.related_last),
        (&data.factor_extents, &data.inverse_extents),
    );
    subtract_damping(model, &data.dqdd_dtau, &mut data.dqdd_dqd);
    Ok((&data.dqdd_dq, &data.dqdd_dqd, &data.dqdd_dtau))
}

/// dqdd_dqd −= P Sᵀ B S for ∂q̈/∂τ = P (M⁻¹, or M_FF⁻¹ with a joint stop's
/// held set): the joint damping τ_p = −Sᵀ B S q̇ adds column c of P times
/// r² b for each joint of coordinate c with ratio r and damping b.
pub(crate) fn subtract_damping(model: &Model, p: &DMatrix<f64>, dqdd_dqd: &mut DMatrix<f64>) {
    for joint in model.joints() {
        let (c, r, b) = (
            joint.coupling.coordinate,
            joint.coupling.ratio,
            joint.dynamics.damping,
        );
        if b != 0.0 {
            for i in 0..model.nq() {
                dqdd_dqd[(i, c)] -= r * r * b * p[(i, c)];
            }
        }
    }
}

/// M⁻¹ = L⁻ᵀ L⁻¹ (both triangles) into `inverse` from the Cholesky factor L
/// of M = L Lᵀ, with W = L⁻¹ in `w`. Column c of W solves L w = e_c forwards
/// from row c and stops at the last row the factor's columns reach
/// (`factor_extents`: one past each column's last non-zero); then
/// M⁻¹_ij = Σ_{k ≥ max(i, j)} W_ki W_kj over the rows both columns reach
/// (`inverse_extents`: one past the last non-zero row of column j of L⁻¹ and
/// of M⁻¹). Then `factor_extents` becomes the first non-zero row of each
/// column of M⁻¹. The fingers of a hand on a fixed base couple through
/// no joint, so L, W and M⁻¹ are block diagonal by finger and the cost is
/// that of the blocks, not O(nq³).
fn inverse_from_factor(
    l: &DMatrix<f64>,
    w: &mut DMatrix<f64>,
    inverse: &mut DMatrix<f64>,
    factor_extents: &mut [usize],
    inverse_extents: &mut [usize],
) {
    let n = l.nrows();
    let l = l.as_slice();
    for (j, extent) in factor_extents.iter_mut().enumerate() {
        let last = l[j * n..(j + 1) * n].iter().rposition(|&x| x != 0.0);
        *extent = last.map_or(j + 1, |i| (i + 1).max(j + 1));
    }
    let w = w.as_mut_slice();
    w.fill(0.0);
    for (c, (x, reach)) in w
        .chunks_exact_mut(n.max(1))
        .zip(inverse_extents.iter_mut())
        .enumerate()
    {
        x[c] = 1.0;
        let mut end = c + 1;
        let mut j = c;
        while j < end {
            let column = &l[j * n..(j + 1) * n];
            let y = x[j] / column[j];
            x[j] = y;
            if y != 0.0 {
                let e = factor_extents[j];
                for (x_i, l_ij) in x[j + 1..e].iter_mut().zip(&column[j + 1..e]) {
                    *x_i -= l_ij * y;
                }
                end = end.max(e);
            }
            j += 1;
        }
        *reach = end;
    }
    let out = inverse.as_mut_slice();
    out.fill(0.0);
    for j in 0..n {
        let w_j = &w[j * n..(j + 1) * n];
        for i in j..inverse_extents[j] {
            let stop = inverse_extents[i].min(inverse_extents[j]);
            let w_i = &w[i * n..(i + 1) * n];
            let entry: f64 = w_i[i..stop]
                .iter()
                .zip(&w_j[i..stop])
                .map(|(a, b)| a * b)
                .sum();
            out[j * n + i] = entry;
            out[i * n + j] = entry;
        }
    }
    // Column k of M⁻¹ is zero above the first column i ≤ k that reaches row k.
    for (k, start) in factor_extents.iter_mut().enumerate() {
        *start = (0..=k).find(|&i| inverse_extents[i] > k).unwrap_or(k);
    }
}

/// Per coordinate c, the first and last coordinate of a joint that is an
/// ancestor of, a descendant of or the same as a joint of c: the rows in
/// which column c of ∂τ/∂q and ∂τ/∂q̇ can be non-zero (the derivative pass
/// writes only such pairs).
fn related_coordinates(model: &Model, first: &mut [usize], last: &mut [usize]) {
    for (c, (f, l)) in first.iter_mut().zip(last.iter_mut()).enumerate() {
        (*f, *l) = (c, c);
    }
    let joints = model.joints();
    for joint in joints {
        let cj = joint.coupling.coordinate;
        let mut cursor = joint.parent;
        while let Some(i) = cursor {
            let ci = joints[i].coupling.coordinate;
            (first[cj], last[cj]) = (first[cj].min(ci), last[cj].max(ci));
            (first[ci], last[ci]) = (first[ci].min(cj), last[ci].max(cj));
            cursor = joints[i].parent;
        }
    }
}

/// out_q = −A B_q and out_v = −A B_v for the symmetric M⁻¹ = A of
/// [`inverse_from_factor`] and B_q, B_v = ∂τ/∂q, ∂τ/∂q̇, column by column
/// (out_c = −Σ_k A_k B_kc) over the rows k of B's column c from
/// `first[c]` to `last[c]` ([`related_coordinates`]; the derivatives of a
/// hand couple only the joints of one finger), and over the rows of A_k
/// from `column_starts[k]` to `column_ends[k]`, outside which it is zero.
fn negated_products(
    a: &DMatrix<f64>,
    (b_q, b_v): (&DMatrix<f64>, &DMatrix<f64>),
    (out_q, out_v): (&mut DMatrix<f64>, &mut DMatrix<f64>),
    (first, last): (&[usize], &[usize]),
    (column_starts, column_ends): (&[usize], &[usize]),
) {
    let n = a.nrows();
    let a = a.as_slice();
    let (b_q, b_v) = (b_q.as_slice(), b_v.as_slice());
    let (out_q, out_v) = (out_q.as_mut_slice(), out_v.as_mut_slice());
    out_q.fill(0.0);
    out_v.fill(0.0);
    for c in 0..n {
        let column = c * n..(c + 1) * n;
        let (o_q, o_v) = (&mut out_q[column.clone()], &mut out_v[column.clone()]);
        let (c_q, c_v) = (&b_q[column.clone()], &b_v[column]);
        for k in first[c]..=last[c] {
            let (b_kq, b_kv) = (c_q[k], c_v[k]);
            let (start, end) = (column_starts[k], column_ends[k]);
            let a_column = &a[k * n + start..k * n + end];
            for ((x, y), a_ik) in o_q[start..end]
                .iter_mut()
                .zip(&mut o_v[start..end])
                .zip(a_column)
            {
                *x -= a_ik * b_kq;
                *y -= a_ik * b_kv;
            }
        }
    }
}
