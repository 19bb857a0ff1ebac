//! The planner's result as a report: the plans of [`plan_grasps`] (the
//! verified choice first when the plans are rolled out), each rollout, in
//! a serialisable form (palm pose as position and unit quaternion w, x, y,
//! z in the object frame) whose text form is its [`fmt::Display`].

use std::fmt;
use std::time::Instant;

use hand_kinematics::Model;
use nalgebra::{Quaternion, UnitQuaternion};
use serde::Serialize;

use super::verify::{verified_placement, PlanVerification, Rollout};
use super::{plan_grasps, GraspPlan, PlanOptions};
use crate::error::Result;
use crate::object::SimObject;

/// One contact of a [`PlanRecord`] (object frame, m).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlannedContactRecord {
    /// The link's parry distance to the object (m).
    pub distance: f64,
    /// The finger the link belongs to, if any.
    pub finger: Option<String>,
    /// The hand link's body name.
    pub link: String,
    /// The object's inward unit normal.
    pub normal: [f64; 3],
    /// The contact point on the object's surface.
    pub point: [f64; 3],
}

/// One plan of a [`PlanReport`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanRecord {
    /// The contacts at `q`.
    pub contacts: Vec<PlannedContactRecord>,
    /// The model's coordinate names, the order of `open` and `q`.
    pub coordinates: Vec<String>,
    /// Ferrari–Canny ε.
    pub epsilon: f64,
    /// The fingers of the pre-shape.
    pub fingers: Vec<String>,
    /// The fingers with a contact.
    pub fingers_in_contact: Vec<String>,
    /// Whether the contacts are force closure.
    pub force_closure: bool,
    /// `power` or `precision`.
    pub kind: &'static str,
    /// Friction coefficient μ of ε's wrench space.
    pub mu: f64,
    /// The open pre-shape posture.
    pub open: Vec<f64>,
    /// The palm's position in the object frame (m).
    pub palm_position: [f64; 3],
    /// The palm's orientation in the object frame (w, x, y, z).
    pub palm_quaternion_wxyz: [f64; 4],
    /// The closed posture.
    pub q: Vec<f64>,
    /// Torque scale λ (1/m) of ε's wrench space, if set.
    pub torque_scale: Option<f64>,
}

impl PlanRecord {
    /// The record of `plan` of a hand `model`.
    pub fn new(model: &Model, plan: &GraspPlan) -> Self {
        let r = plan.palm_pose.rotation;
        Self {
            contacts: plan
                .contacts
                .iter()
                .map(|c| PlannedContactRecord {
                    distance: c.distance,
                    finger: c.finger.clone(),
                    link: c.link.clone(),
                    normal: c.normal.into(),
                    point: c.point.into(),
                })
                .collect(),
            coordinates: model.coordinates().iter().map(|c| c.name.clone()).collect(),
            epsilon: plan.epsilon,
            fingers: plan.fingers.clone(),
            fingers_in_contact: plan.fingers_in_contact.clone(),
            force_closure: plan.force_closure,
            kind: plan.kind.name(),
            mu: plan.quality_options.mu,
            open: plan.open.clone(),
            palm_position: plan.palm_pose.translation.vector.into(),
            palm_quaternion_wxyz: [r.w, r.i, r.j, r.k],
            q: plan.q.clone(),
            torque_scale: plan.quality_options.torque_scale,
        }
    }
}

/// One plan's rollouts in a [`PlanReport`] ([`Rollout`]; a displacement
/// that is not finite, from a rollout that stopped with an error, is
/// `None`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RolloutRecord {
    /// Largest displacement of the nominal rollout (m).
    pub displacement: Option<f64>,
    /// Whether the nominal rollout held.
    pub held: bool,
    /// Mean largest displacement over the plan's rollouts (m).
    pub mean_displacement: Option<f64>,
    /// Perturbed rollouts held.
    pub perturbed_held: usize,
    /// The plan's rank among the planner's plans.
    pub rank: usize,
    /// The squeeze of the placement rolled out.
    pub squeeze: f64,
}

impl From<&Rollout> for RolloutRecord {
    fn from(r: &Rollout) -> Self {
        let finite = |v: f64| v.is_finite().then_some(v);
        Self {
            displacement: finite(r.displacement),
            held: r.held,
            mean_displacement: finite(r.mean_displacement),
            perturbed_held: r.perturbed_held,
            rank: r.rank,
            squeeze: r.squeeze,
        }
    }
}

/// The plans of an object by a hand ([`plan_report`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanReport {
    /// Candidates proposed.
    pub candidates: usize,
    /// Candidates closed onto three contacts or more.
    pub closed: usize,
    /// The hand model's name.
    pub model: String,
    /// The object's name.
    pub object: String,
    /// The plans, best first (the verified choice first).
    pub plans: Vec<PlanRecord>,
    /// The rollouts of the verification, by rank (none without one).
    pub rollouts: Vec<RolloutRecord>,
    /// Candidates scored.
    pub scored: usize,
    /// Candidates whose wrench hull could not be built.
    pub unscorable: usize,
    /// Time the planning (and verification) took (s); not serialised.
    #[serde(skip)]
    pub seconds: f64,
}

/// The plans of [`plan_grasps`]; with `verification`, rolled out by
/// [`verified_placement`] and the verified choice put first, the others in
/// their ranked order, `options.count` in all.
pub fn plan_report(
    model: &Model,
    object: &SimObject,
    options: &PlanOptions,
    verification: Option<&PlanVerification>,
) -> Result<PlanReport> {
    let start = Instant::now();
    let mut plans = plan_grasps(model, object, options)?;
    let mut rollouts = Vec::new();
    if let Some(verification) = verification {
        let verified = verified_placement(model, object, options, verification)?;
        rollouts = verified.rollouts.iter().map(RolloutRecord::from).collect();
        plans.plans.retain(|p| *p != verified.plan);
        plans.plans.insert(0, verified.plan);
        plans.plans.truncate(options.count);
    }
    Ok(PlanReport {
        candidates: plans.candidates,
        closed: plans.closed,
        model: model.name.clone(),
        object: object.name().to_string(),
        plans: plans
            .plans
            .iter()
            .map(|p| PlanRecord::new(model, p))
            .collect(),
        rollouts,
        scored: plans.scored,
        unscorable: plans.unscorable,
        seconds: start.elapsed().as_secs_f64(),
    })
}

impl fmt::Display for PlanReport {
    /// A line of counts, three lines per plan (kind, ε, contacts; palm
    /// position in mm and roll-pitch-yaw in degrees in the object frame;
    /// posture), and the rollouts, if any.
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            out,
            "{} grasping {}: {} plan(s) from {} candidates ({} closed onto 3+ contacts, {} scored) in {:.3} s",
            self.model,
            self.object,
            self.plans.len(),
            self.candidates,
            self.closed,
            self.scored,
            self.seconds
        )?;
        for (k, p) in self.plans.iter().enumerate() {
            let t = p.palm_position.map(|v| v * 1e3);
            let [w, i, j, k_] = p.palm_quaternion_wxyz;
            let (roll, pitch, yaw) =
                UnitQuaternion::new_unchecked(Quaternion::new(w, i, j, k_)).euler_angles();
            writeln!(
                out,
                "  #{k} {:<9} ε = {:.4}  {} contacts, fingers {}",
                p.kind,
                p.epsilon,
                p.contacts.len(),
                p.fingers_in_contact.join(" ")
            )?;
            writeln!(
                out,
                "     palm at ({:.1}, {:.1}, {:.1}) mm, rpy ({:.1}, {:.1}, {:.1})° in the object frame",
                t[0],
                t[1],
                t[2],
                roll.to_degrees(),
                pitch.to_degrees(),
                yaw.to_degrees()
            )?;
            let q: Vec<String> = p.q.iter().map(|v| format!("{v:.3}")).collect();
            writeln!(out, "     q = [{}]", q.join(", "))?;
        }
        if self.rollouts.is_empty() {
            return Ok(());
        }
        writeln!(
            out,
            "  rollouts (planner's rank, squeeze: nominal held, largest displacement; perturbed held, mean displacement):"
        )?;
        for r in &self.rollouts {
            let mm = |v: Option<f64>| 1e3 * v.unwrap_or(f64::INFINITY);
            writeln!(
                out,
                "     #{} {:.2}: {}, {:.1} mm; {} perturbed held, {:.1} mm",
                r.rank,
                r.squeeze,
                if r.held { "held" } else { "lost" },
                mm(r.displacement),
                r.perturbed_held,
                mm(r.mean_displacement)
            )?;
        }
        Ok(())
    }
}

impl fmt::Display for GraspPlan {
    /// `planned KIND grasp, ε = …[, resists … at s ≥ …], fingers …`.
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        let load = self
            .load_resistance
            .map(|s| format!(", resists its weight and the pushes at s ≥ {s:.4} N per N of grip"))
            .unwrap_or_default();
        write!(
            out,
            "planned {} grasp, ε = {:.4}{load}, fingers {}",
            self.kind.name(),
            self.epsilon,
            self.fingers_in_contact.join(" ")
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rollout_that_stopped_has_no_displacement_and_prints_it_infinite() {
        let stopped = Rollout {
            rank: 2,
            squeeze: 0.25,
            held: false,
            displacement: f64::INFINITY,
            perturbed_held: 1,
            mean_displacement: 0.004,
        };
        let record = RolloutRecord::from(&stopped);
        assert_eq!(record.displacement, None);
        assert_eq!(record.mean_displacement, Some(0.004));
        let report = PlanReport {
            candidates: 3,
            closed: 2,
            model: "hand".into(),
            object: "ball".into(),
            plans: Vec::new(),
            rollouts: vec![record],
            scored: 1,
            unscorable: 0,
            seconds: 0.5,
        };
        let text = report.to_string();
        assert!(text.starts_with("hand grasping ball: 0 plan(s) from 3 candidates (2 closed onto 3+ contacts, 1 scored) in 0.500 s"), "{text}");
        assert!(
            text.ends_with("#2 0.25: lost, inf mm; 1 perturbed held, 4.0 mm\n"),
            "{text}"
        );
    }

    #[test]
    fn a_plan_record_keeps_the_palm_pose_and_the_postures() {
        let hand = hand_kinematics::builtin::modular_hand().unwrap();
        let tool = crate::builtin_objects::by_name("metal-tool").unwrap();
        let options = PlanOptions {
            count: 1,
            ..PlanOptions::default()
        };
        let report = plan_report(&hand, &tool, &options, None).unwrap();
        let plans = plan_grasps(&hand, &tool, &options).unwrap();
        let (record, plan) = (&report.plans[0], &plans.plans[0]);
        let [w, i, j, k] = record.palm_quaternion_wxyz;
        let rotation = UnitQuaternion::new_unchecked(Quaternion::new(w, i, j, k));
        assert!(rotation.angle_to(&plan.palm_pose.rotation) < 1e-12);
        assert_eq!(
            record.palm_position,
            <[f64; 3]>::from(plan.palm_pose.translation.vector)
        );
        assert_eq!((&record.q, &record.open), (&plan.q, &plan.open));
        assert_eq!(record.coordinates.len(), hand.nq());
        assert_eq!(record.contacts.len(), plan.contacts.len());
        // Three lines per plan after the counts.
        assert_eq!(report.to_string().lines().count(), 1 + 3);
    }
}
