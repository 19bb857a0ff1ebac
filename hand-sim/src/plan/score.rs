//! A candidate's score: force closure and the Ferrari–Canny ε of its
//! contacts (hand-control's L1 grasp wrench space, point contacts with the
//! object's friction μ), positions taken from the object's centre of mass
//! and torques scaled by λ = 1 / ρ, ρ the half diagonal of the object's
//! box, so that ε compares across the candidates of one object; and the
//! cheaper balance used to pick which candidates get a wrench hull.

use hand_control::grasp::{
    grasp_quality, grasp_quality_under_loads, Contact, GraspQuality, GraspQualityOptions,
};
use hand_control::ControlError;
use nalgebra::{Vector3, Vector6};

use crate::error::{control_in, Result};
use crate::object::SimObject;

/// The wrench-space options of an object's grasps: μ of the object,
/// `edges` cone edges, λ = 1 / (half the box diagonal).
pub(crate) fn quality_options(object: &SimObject, edges: usize) -> GraspQualityOptions {
    {
        let mut config = GraspQualityOptions::default();
        config.mu = object.friction;
        config.edges = edges;
        config.torque_scale = Some(2.0 / object.local_extent().norm());
        config
    }
}

/// Force closure and ε of the point contacts (`points`, inward `normals`,
/// object frame) about `reference` (the object's centre of mass); `None`
/// when hand-control's 6-D quickhull cannot be built on their wrenches
/// (`ControlError::Infeasible`: highly symmetric contact sets, such as
/// rows of collinear contacts with one normal on a box's edges).
/// With `loads` (forces through `reference`, object frame), also the least
/// load the contacts resist along them (hand-control's
/// `grasp_quality_under_loads`).
pub(crate) fn contact_quality(
    points: impl Iterator<Item = (Vector3<f64>, Vector3<f64>)>,
    reference: &Vector3<f64>,
    options: &GraspQualityOptions,
    loads: Option<&[Vector3<f64>]>,
) -> Result<Option<(GraspQuality, Option<f64>)>> {
    let contacts: Vec<Contact> = points
        .map(|(p, n)| Contact::point(p - reference, n))
        .collect();
    let result = match loads {
        None => grasp_quality(&contacts, options).map(|q| (q, None)),
        Some(forces) => {
            let wrenches: Vec<Vector6<f64>> = forces
                .iter()
                .map(|f| Vector6::new(f.x, f.y, f.z, 0.0, 0.0, 0.0))
                .collect();
            grasp_quality_under_loads(&contacts, options, &wrenches)
                .map(|(q, s)| (q, Some(s.into_iter().fold(f64::INFINITY, f64::min))))
        }
    };
    match result {
        Ok(quality) => Ok(Some(quality)),
        Err(ControlError::Infeasible(_)) => Ok(None),
        Err(e) => Err(control_in("grasp quality")(e)),
    }
}

/// A cheap promise of force closure for contacts with inward unit
/// `normals`: how far their mean lies inside the unit ball, 1 − ‖Σ n / k‖
/// (1 when they balance, 0 when all push one way), plus 0.05 per contact
/// up to ten (more contacts, more wrenches to span).
pub(crate) fn balance(normals: impl Iterator<Item = Vector3<f64>>) -> f64 {
    let (sum, count) = normals.fold((Vector3::zeros(), 0usize), |(s, k), n| (s + n, k + 1));
    if count == 0 {
        return 0.0;
    }
    1.0 - sum.norm() / count as f64 + 0.05 * count.min(10) as f64
}
