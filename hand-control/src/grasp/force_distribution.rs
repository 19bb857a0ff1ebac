//! Contact forces that balance an external object wrench inside the exact
//! friction cones, by second-order cone programming (Clarabel).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SecondOrderConeT, SolverStatus,
    SupportedConeT, ZeroConeT,
};
use nalgebra::{DVector, Vector3, Vector6};

use crate::error::{check_non_negative, check_slice, ControlError, Result};
use crate::grasp::contact::{contact_rotation, Contact, ContactModel};
use crate::grasp::grasp_matrix::{contact_force_offsets, grasp_matrix};

/// What the force distribution minimises among the balancing forces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DistributionObjective {
    /// ½‖c‖² over all contact-force components (N², with soft-finger
    /// moments in N·m): the least squeezing overall.
    #[default]
    MinimumNorm,
    /// Σ_i f_n,i: the least total normal (grip) force.
    MinimumNormalForce,
}

/// Balancing contact forces and how well they balance.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceDistribution {
    /// Contact-frame components c, contact by contact: (f_n, f_t1, f_t2) or
    /// (f_n, f_t1, f_t2, m_n) as in [`crate::grasp::grasp_matrix()`].
    pub components: DVector<f64>,
    /// Each contact's force f_i = R_i (f_n, f_t1, f_t2) in the object frame (N).
    pub forces: Vec<Vector3<f64>>,
    /// Each contact's moment m_n about its normal (N·m; 0 for a point contact).
    pub moments: Vec<f64>,
    /// ‖G c + w_ext‖, the wrench left unbalanced.
    pub residual: f64,
}

/// The contact forces c that balance the external wrench w_ext = [force;
/// torque] (about the object origin), G c = −w_ext, with every contact in its
/// exact cone ‖(f_t1, f_t2)‖ ≤ μ f_n, f_n ≥ 0 (and |m_n| ≤ γ f_n for a soft
/// finger), minimising `objective`.
///
/// Solved as one second-order cone program by Clarabel's interior-point
/// method (a few dozen iterations on a (3k or 4k)-variable problem, each a
/// sparse factorisation; it allocates). Errors: bad contacts, μ, w_ext
/// (naming the item), and `ControlError::Infeasible` naming w_ext when no
/// balancing forces lie in the cones.
pub fn distribute_forces(
    contacts: &[Contact],
    mu: f64,
    external_wrench: &Vector6<f64>,
    objective: DistributionObjective,
) -> Result<ForceDistribution> {
    check_non_negative("friction coefficient μ", mu)?;
    check_slice("external wrench", 6, external_wrench.as_slice())?;
    let g = grasp_matrix(contacts)?;
    let offsets = contact_force_offsets(contacts);
    let variables = offsets[contacts.len()];

    // Constraints A c + s = b, s in the cones, stacked as triplets.
    let (mut rows, mut columns, mut values) = (Vec::new(), Vec::new(), Vec::new());
    let mut b = Vec::new();
    let mut cones: Vec<SupportedConeT<f64>> = Vec::new();
    // G c = −w_ext.
    for r in 0..6 {
        for c in 0..variables {
            if g[(r, c)] != 0.0 {
                rows.push(r);
                columns.push(c);
                values.push(g[(r, c)]);
            }
        }
        b.push(-external_wrench[r]);
    }
    cones.push(ZeroConeT(6));
    let mut row = 6;
    for (i, contact) in contacts.iter().enumerate() {
        let start = offsets[i];
        // f_n ≥ 0.
        rows.push(row);
        columns.push(start);
        values.push(-1.0);
        b.push(0.0);
        row += 1;
        cones.push(NonnegativeConeT(1));
        // (μ f_n, f_t1, f_t2) in the second-order cone.
        for (k, scale) in [(0, mu), (1, 1.0), (2, 1.0)] {
            rows.push(row);
            columns.push(start + k);
            values.push(-scale);
            b.push(0.0);
            row += 1;
        }
        cones.push(SecondOrderConeT(3));
        // γ f_n ∓ m_n ≥ 0.
        if let ContactModel::SoftFinger { torsional_friction } = contact.model {
            for sign in [-1.0, 1.0] {
                rows.extend([row, row]);
                columns.extend([start, start + 3]);
                values.extend([-torsional_friction, sign]);
                b.push(0.0);
                row += 1;
            }
            cones.push(NonnegativeConeT(2));
        }
    }
    let a = CscMatrix::new_from_triplets(row, variables, rows, columns, values);
    let (p, q) = match objective {
        DistributionObjective::MinimumNorm => {
            (CscMatrix::identity(variables), vec![0.0; variables])
        }
        DistributionObjective::MinimumNormalForce => {
            let mut q = vec![0.0; variables];
            for &start in &offsets[..contacts.len()] {
                q[start] = 1.0;
            }
            (CscMatrix::zeros((variables, variables)), q)
        }
    };
    let settings = DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    };
    let wrench_text = || {
        format!(
            "external wrench [{}]",
            external_wrench
                .iter()
                .map(|v| format!("{v}"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings)
        .map_err(|e| ControlError::Infeasible(format!("{}: solver setup: {e}", wrench_text())))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            return Err(ControlError::Infeasible(format!(
                "{}: no contact forces inside the friction cones balance it",
                wrench_text()
            )))
        }
        status => {
            return Err(ControlError::Infeasible(format!(
                "{}: the cone program stopped with status {status:?}",
                wrench_text()
            )))
        }
    }
    let components = DVector::from_column_slice(&solver.solution.x);
    let residual =
        (&g * &components + DVector::from_column_slice(external_wrench.as_slice())).norm();
    if residual.is_nan() || residual > 1e-6 * (1.0 + external_wrench.norm()) {
        return Err(ControlError::Infeasible(format!(
            "{}: the best contact forces leave {residual} unbalanced",
            wrench_text()
        )));
    }
    let mut forces = Vec::with_capacity(contacts.len());
    let mut moments = Vec::with_capacity(contacts.len());
    for (i, contact) in contacts.iter().enumerate() {
        let start = offsets[i];
        let normal = contact.checked_normal(&format!("contact {i}"))?;
        let local = Vector3::new(
            components[start],
            components[start + 1],
            components[start + 2],
        );
        forces.push(contact_rotation(&normal) * local);
        moments.push(match contact.model {
            ContactModel::PointWithFriction => 0.0,
            ContactModel::SoftFinger { .. } => components[start + 3],
        });
    }
    Ok(ForceDistribution {
        components,
        forces,
        moments,
        residual,
    })
}
