//! The wrench rapier's solver applied to one collider of a contact pair
//! over the last step, read from the impulses it accumulated over all the
//! step's substeps.
//!
//! At each active solver contact of a manifold with normal n (collider 1
//! → 2), the accumulated normal impulse λ_n and friction impulses
//! (λ_1, λ_2) in the solver's tangent basis (t_1, t_2) of d = −n act on
//! collider 1 as J = λ_n d + λ_1 t_1 + λ_2 t_2 and on collider 2 as −J.
//! Over the step, F = Σ J / dt and τ = Σ r × J / dt about the body's
//! centre of mass, r being the solver's lever arm of that body (its
//! contact point is c + r). The friction totals are those of rapier's
//! Coulomb friction, the model of every contact with a multibody (a
//! hand link); its rigid-body pairs (an object on the table) use a
//! per-manifold model that keeps no such totals.

use nalgebra::Vector3;
use parry3d_f64::glamx::DVec3;
use rapier3d_f64::prelude::{ColliderHandle, ContactPair};
use rapier3d_f64::utils::OrthonormalBasis;

use crate::parry_conversion::vector_from_parry;

/// The solver's wrench on one collider of a pair over one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PairWrench {
    /// Total force (N, world axes).
    pub force: Vector3<f64>,
    /// Total torque about the body's centre of mass (N·m, world axes).
    pub torque: Vector3<f64>,
    /// Sum of the normal forces of the contact points (N).
    pub normal_force: f64,
    /// Sum of the friction force magnitudes of the contact points (N).
    pub friction_force: f64,
    /// The normal-force weighted centre of the contact points (world, m);
    /// the body's centre without contact.
    pub point: Vector3<f64>,
}

/// The wrench of `pair` on its collider `on` (one of the pair's two) over
/// a step of `dt`, `centre` being that body's centre of mass (world).
pub(crate) fn pair_wrench(
    pair: &ContactPair,
    on: ColliderHandle,
    centre: &Vector3<f64>,
    dt: f64,
) -> PairWrench {
    let second = pair.collider2 == on;
    // The impulses are those on collider 1; collider 2's are −J.
    let sign = if second { -1.0 } else { 1.0 };
    let mut wrench = PairWrench {
        force: Vector3::zeros(),
        torque: Vector3::zeros(),
        normal_force: 0.0,
        friction_force: 0.0,
        point: *centre,
    };
    let (mut weighted_point, mut weight) = (Vector3::zeros(), 0.0);
    for manifold in pair.solver_manifolds() {
        let (normal, [t1, t2]) = solver_basis(manifold.data.normal);
        for solver_contact in &manifold.data.solver_contacts {
            let [id] = solver_contact.contact_indices();
            let Some(point) = manifold.points.get(id as usize) else {
                continue;
            };
            let normal_impulse = point.data.impulse;
            let friction_impulse =
                t1 * point.data.tangent_impulse.x + t2 * point.data.tangent_impulse.y;
            let impulse = sign * (-normal * normal_impulse + friction_impulse);
            let lever = vector_from_parry(if second {
                point.data.solver_dp2
            } else {
                point.data.solver_dp1
            });
            wrench.force += impulse / dt;
            wrench.torque += lever.cross(&impulse) / dt;
            wrench.normal_force += normal_impulse / dt;
            wrench.friction_force += friction_impulse.norm() / dt;
            let w = normal_impulse.max(0.0) + 1e-12;
            weighted_point += (centre + lever) * w;
            weight += w;
        }
    }
    if weight > 0.0 {
        wrench.point = weighted_point / weight;
    }
    wrench
}

/// The manifold normal n (collider 1 → 2) and the solver's friction
/// directions for it: t_1 ⟂ d = −n from rapier's orthonormal basis and
/// t_2 = d × t_1, the basis its friction impulses are written in.
fn solver_basis(normal: DVec3) -> (Vector3<f64>, [Vector3<f64>; 2]) {
    let force_dir = -normal;
    let t1 = force_dir.orthonormal_vector();
    let t2 = force_dir.cross(t1);
    (
        vector_from_parry(normal),
        [vector_from_parry(t1), vector_from_parry(t2)],
    )
}
