//! Grasp planning for any hand and object: palm poses relative to the
//! object and hand postures, scored by force closure and the
//! Ferrari–Canny ε of their contacts.
//!
//! [`plan_grasps`] proposes candidates (`candidates`: power and
//! precision pre-shapes × approach directions × palm rolls × places along
//! the palm), puts the palm at its stand-off from the object with the hand
//! open (raised along the approach until no link overlaps the object; a
//! power pre-shape then advances until the hand touches it), closes the
//! pre-shape's fingers onto the object surface (`closing`:
//! GraspIt's auto-grasp with conservative advancement on parry distances,
//! so no link ever overlaps the object), collects the contacts (every hand
//! shape, palm included, within [`PlanOptions::contact_distance`] of an
//! object part: the witness point on the object's surface and the
//! object's inward normal there), and scores them (`score`:
//! `hand_control::grasp::grasp_quality` with the object's friction μ).
//! The K best force-closure grasps come back with their palm pose in the
//! object frame, postures, contacts and ε; a hand that closes on nothing
//! in force closure (an object larger than it can enclose, a card flat on
//! a palm) is [`SimError::NoGrasp`] with the best ε seen. Sampling is
//! deterministic for a given [`PlanOptions::seed`].
//!
//! With a table under the object ([`PlanOptions::support`]), the hand
//! keeps above it (open at the pre-grasp and at the planned pose, and
//! closed; closing fingers stop at it), approaches from below it are left
//! out, and fingertip pinches across the object from above join the
//! candidates (`pinch`); with [`PlanOptions::loads`] the plans are ranked
//! by the least of the protocol's loads they resist ([`ProtocolLoads`]).
//!
//! [`GraspPlan::placement`] turns a plan into the grasp protocol's
//! [`crate::grasp::GraspPlacement`]; [`verified_placement`] rolls the K
//! best plans out through the protocol from their nominal placements and
//! P times each from perturbed ones (the verifier's own seed), and picks
//! the one held most often, then with the least mean displacement
//! ([`PlanVerification`]: K (1 + P) protocol rollouts on top of the
//! planning).
//!
//! ```
//! use hand_sim::plan::{plan_grasps, PlanOptions};
//! let hand = hand_kinematics::builtin::modular_hand()?;
//! let tool = hand_sim::builtin_objects::by_name("metal-tool").unwrap();
//! let plans = plan_grasps(&hand, &tool, &PlanOptions::default())?;
//! let best = &plans.plans[0];
//! assert!(best.force_closure && best.epsilon > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod candidates;
mod closing;
mod hand_frame;
mod loads;
mod pinch;
mod placement;
mod report;
mod scene;
mod score;
mod verify;

pub use candidates::GraspKind;
pub use loads::{ProtocolLoads, WorldFrame};
pub use placement::{planned_placement, DEFAULT_SQUEEZE, START_OPENING};
pub use report::{plan_report, PlanRecord, PlanReport, PlannedContactRecord, RolloutRecord};
pub use verify::{
    verified_placement, PlanVerification, Rollout, VerifiedPlan, DEFAULT_VERIFICATION_SEED,
};

use hand_control::grasp::GraspQualityOptions;
use hand_kinematics::{forward_kinematics, Data, Model};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use crate::error::kinematics;
use crate::error::{Result, SimError};
use crate::object::SimObject;
use candidates::{approach_directions, distal_directions, distal_places, palm_pose, preshapes};
use closing::Closer;
use hand_frame::HandFrame;
use scene::PlanScene;
use score::{balance, contact_quality, quality_options};

/// Penetration (m) of a hand shape into the object that a plan tolerates
/// (parry's contact depth of shapes that touch).
pub const PENETRATION_TOLERANCE: f64 = 1e-5;
/// How far (m) within its clearance of the table a planned hand may
/// reach: the closing fingers stop within the touch distance of it.
const TABLE_TOLERANCE: f64 = 1e-5;
/// Step (m) by which the palm backs off along the approach while the open
/// hand overlaps the object.
const RAISE_STEP: f64 = 0.003;
/// Largest back-off (m).
const MAX_RAISE: f64 = 0.03;
/// Advances of a power pre-shape's palm towards the object.
const APPROACH_STEPS: usize = 4;

/// The planner's settings: start from [`PlanOptions::default`] and set
/// fields.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct PlanOptions {
    /// Plans returned, best first (K ≥ 1).
    pub count: usize,
    /// Approach directions drawn on the sphere besides the object's axes
    /// (with a [`PlanOptions::support`], twice as many drawn, those from
    /// below the table left out).
    pub sphere_directions: usize,
    /// Palm rolls about each approach direction (≥ 1).
    pub rolls: usize,
    /// Candidates whose wrench space is computed: those whose contact
    /// normals balance best (≥ 1).
    pub scored: usize,
    /// Friction-cone edges of the wrench space (≥ 3).
    pub edges: usize,
    /// Distance (m) within which a hand shape touches the object (> 0);
    /// closing fingers stop at half of it.
    pub contact_distance: f64,
    /// Seed of the sampled approach directions.
    pub seed: u64,
    /// The table the object rests on, if any: candidates whose hand
    /// reaches below it are left out.
    pub support: Option<SupportPlane>,
    /// The protocol's loads on the object (forces through its centre of
    /// mass), if any: force-closure plans are then ranked by the least
    /// load they resist ([`GraspPlan::load_resistance`]) instead of by ε.
    pub loads: Option<ProtocolLoads>,
}

/// A table under the object (object frame) that a planned hand keeps
/// above: every hand shape, open at the planned palm pose, open at the
/// pre-grasp `approach` back along the approach direction, and closed,
/// lies at least `clearance` above the plane {x : up · x = height}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportPlane {
    /// The plane's unit normal, out of the table (object frame).
    pub up: Vector3<f64>,
    /// The plane's offset along `up` (m, object frame).
    pub height: f64,
    /// Least height (m) of the hand above the plane (≥ 0).
    pub clearance: f64,
    /// Distance (m, ≥ 0) of the pre-grasp from the planned palm pose, back
    /// along the approach (the palm normal).
    pub approach: f64,
}

impl SupportPlane {
    /// Whether the hand shapes of `scene` (palm frame, at their last
    /// update) lie at least the clearance above the plane with the palm at
    /// `palm` (object frame), and also after backing off the approach
    /// distance along −`normal` (palm frame) when `with_pre_grasp`.
    fn clears(
        &self,
        scene: &PlanScene,
        palm: &Isometry3<f64>,
        normal: &Vector3<f64>,
        with_pre_grasp: bool,
    ) -> bool {
        let lowest = scene.hand_lowest(&(palm.rotation.inverse() * self.up))
            + self.up.dot(&palm.translation.vector);
        let backed_off = if with_pre_grasp {
            -self.approach * self.up.dot(&(palm.rotation * normal))
        } else {
            0.0
        };
        lowest + backed_off.min(0.0) >= self.height + self.clearance - TABLE_TOLERANCE
    }
}

impl Default for PlanOptions {
    /// K = 5; 14 sphere directions, 4 rolls; 40 scored; 8 edges; 1 mm
    /// contact distance; seed 0; no table, no load.
    fn default() -> Self {
        Self {
            count: 5,
            sphere_directions: 14,
            rolls: 4,
            scored: 40,
            edges: 8,
            contact_distance: 1e-3,
            seed: 0,
            support: None,
            loads: None,
        }
    }
}

impl PlanOptions {
    fn check(&self) -> Result<()> {
        let bad = |what: &str, reason: String| SimError::InvalidGrasp {
            what: format!("plan option {what}"),
            reason,
        };
        for (what, value, least) in [
            ("count", self.count, 1),
            ("rolls", self.rolls, 1),
            ("scored", self.scored, 1),
            ("edges", self.edges, 3),
        ] {
            if value < least {
                return Err(bad(what, format!("{value} is below {least}")));
            }
        }
        if !(self.contact_distance.is_finite() && self.contact_distance > 0.0) {
            return Err(bad(
                "contact distance",
                format!("{} m is not a finite distance > 0", self.contact_distance),
            ));
        }
        if let Some(plane) = &self.support {
            let unit =
                plane.up.iter().all(|v| v.is_finite()) && (plane.up.norm() - 1.0).abs() < 1e-9;
            if !unit {
                return Err(bad(
                    "support normal",
                    format!("{:?} is not a unit vector", plane.up),
                ));
            }
            for (what, value, least) in [
                ("support height", plane.height, f64::NEG_INFINITY),
                ("support clearance", plane.clearance, 0.0),
                ("approach distance", plane.approach, 0.0),
            ] {
                if !(value.is_finite() && value >= least) {
                    return Err(bad(
                        what,
                        format!("{value} m is not finite or below {least}"),
                    ));
                }
            }
        }
        if let Some(loads) = &self.loads {
            let weight = loads.weight;
            if !(weight.iter().all(|v| v.is_finite()) && weight.norm() > 0.0) {
                return Err(bad(
                    "load weight",
                    format!("{weight:?} is not a finite, non-zero force"),
                ));
            }
            if !(loads.push.is_finite() && loads.push >= 0.0) {
                return Err(bad(
                    "load push",
                    format!("{} N is not a finite force ≥ 0", loads.push),
                ));
            }
        }
        Ok(())
    }
}

/// One contact of a planned grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedContact {
    /// The hand link's body name (`palm` for the base).
    pub link: String,
    /// The finger the link belongs to, if any.
    pub finger: Option<String>,
    /// The contact point on the object's surface (object frame, m).
    pub point: Vector3<f64>,
    /// The object's inward unit normal there (object frame).
    pub normal: Vector3<f64>,
    /// The link's parry distance to the object (m, ≥ −[`PENETRATION_TOLERANCE`]).
    pub distance: f64,
}

/// A planned grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspPlan {
    /// Power or precision.
    pub kind: GraspKind,
    /// The fingers of the pre-shape (those that closed).
    pub fingers: Vec<String>,
    /// The palm frame in the object frame.
    pub palm_pose: Isometry3<f64>,
    /// The pre-shape: the open posture at the palm pose, clear of the object.
    pub open: Vec<f64>,
    /// The posture with the fingers closed onto the object.
    pub q: Vec<f64>,
    /// The contacts at `q`.
    pub contacts: Vec<PlannedContact>,
    /// The fingers with a contact, in the model's order.
    pub fingers_in_contact: Vec<String>,
    /// Whether the contacts are force closure.
    pub force_closure: bool,
    /// Their Ferrari–Canny ε (0 unless force closure).
    pub epsilon: f64,
    /// Under [`PlanOptions::loads`]: the least over the loads of the load
    /// s ≥ ε the contacts resist along it per unit of total normal force
    /// (hand-control's `grasp_quality_under_loads`).
    pub load_resistance: Option<f64>,
    /// The wrench-space options ε was computed with (μ of the object, the
    /// edges, the torque scale λ).
    pub quality_options: GraspQualityOptions,
    /// The point the contact torques are taken about: the object's centre
    /// of mass (object frame).
    pub reference_point: Vector3<f64>,
}

/// The planner's result: the best plans and what it tried.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspPlans {
    /// Up to [`PlanOptions::count`] force-closure plans, best ε first, no
    /// two with the same pre-shape and nearly the same palm pose.
    pub plans: Vec<GraspPlan>,
    /// Candidates proposed.
    pub candidates: usize,
    /// Candidates whose fingers closed onto three contacts or more.
    pub closed: usize,
    /// Candidates whose wrench space was computed.
    pub scored: usize,
    /// Candidates left out because hand-control's wrench hull could not be
    /// built on their contacts.
    pub unscorable: usize,
}

/// A closed candidate waiting for its score.
struct Closed {
    preshape: usize,
    palm: Isometry3<f64>,
    /// The posture it closed from, clear of the object.
    open: Vec<f64>,
    q: Vec<f64>,
    contacts: Vec<PlannedContact>,
    balance: f64,
}

/// Plans grasps of `object` by the hand `model` (see the module).
pub fn plan_grasps(model: &Model, object: &SimObject, options: &PlanOptions) -> Result<GraspPlans> {
    options.check()?;
    let hand = HandFrame::new(model, object)?;
    let mut scene = PlanScene::new(model, object)?;
    scene.set_support(options.support);
    let mut closer = Closer::new(model, &scene);
    let mut open_data = Data::new(model);
    forward_kinematics(model, &mut open_data, &hand.open).map_err(|e| kinematics(model, e))?;
    let centre = object.local_centre();
    let touch = 0.5 * options.contact_distance;
    let shapes = preshapes(&hand, touch);
    let mut q = hand.open.clone();
    let mut closed = Vec::new();
    let mut candidates = 0;
    let closing = Closing {
        model,
        hand: &hand,
        shapes: &shapes,
        options,
    };
    // With a table, the sphere is drawn twice as densely and the approaches
    // from below it (the palm under the object) are left out.
    let (sphere, up) = match &options.support {
        Some(plane) => (2 * options.sphere_directions, Some(plane.up)),
        None => (options.sphere_directions, None),
    };
    let directions = approach_directions(object, sphere, options.seed)
        .into_iter()
        .filter(|a| up.is_none_or(|up| a.dot(&up) <= 1e-9));
    for a in directions {
        let below = scene.object_support(&-a, &centre);
        for u in distal_directions(object, &a, options.rolls) {
            for (k, shape) in shapes.iter().enumerate() {
                for t in distal_places(&scene, &hand, shape, &u, &centre) {
                    candidates += 1;
                    let Some(palm) = approach(
                        &mut scene, &hand, &open_data, shape, &a, &u, &centre, t, below, touch,
                    ) else {
                        continue;
                    };
                    q.copy_from_slice(&hand.open);
                    let start = Start { preshape: k, palm };
                    closing.close(&mut scene, &mut closer, start, &mut q, &mut closed)?;
                }
            }
        }
    }
    // With a table, fingertip pinches across the object from above too.
    if let Some(up) = up {
        let mut pinch_data = Data::new(model);
        for axis in pinch_axes(object, &up) {
            let width =
                scene.object_support(&axis, &centre) + scene.object_support(&-axis, &centre);
            for (k, shape) in shapes.iter().enumerate() {
                if shape.kind != GraspKind::Precision {
                    continue;
                }
                for clearance in pinch::PINCH_CLEARANCES {
                    candidates += 1;
                    let found = pinch::pinch(
                        model,
                        &hand,
                        shape,
                        &mut pinch_data,
                        &axis,
                        width + 2.0 * clearance,
                        &centre,
                        &up,
                        &mut q,
                    )?;
                    let Some(palm) = found else { continue };
                    scene.place_object(&palm.inverse());
                    scene.update_all(&pinch_data);
                    let clear = (0..scene.links.len()).all(|l| scene.distance(l) > 0.0);
                    if !clear {
                        continue;
                    }
                    let start = Start { preshape: k, palm };
                    closing.close(&mut scene, &mut closer, start, &mut q, &mut closed)?;
                }
            }
        }
    }
    let closed_count = closed.len();
    closed.sort_by(|a, b| b.balance.total_cmp(&a.balance));
    closed.truncate(options.scored);
    let quality = quality_options(object, options.edges);
    // The palm's world rotation under the palm-up protocol.
    let palm_up = options.loads.map_or_else(UnitQuaternion::identity, |l| {
        hand.placement.palm_pose(&l.weight).rotation
    });
    let reference = object.mass_properties().center_of_mass;
    let mut scored = Vec::with_capacity(closed.len());
    let mut unscorable = 0;
    for candidate in closed {
        let result = contact_quality(
            candidate.contacts.iter().map(|c| (c.point, c.normal)),
            &reference,
            &quality,
            options
                .loads
                .map(|l| l.in_object_frame(&candidate.palm, &palm_up))
                .as_deref(),
        )?;
        match result {
            Some(result) => scored.push((candidate, result)),
            None => unscorable += 1,
        }
    }
    let scored_count = scored.len();
    let best_epsilon = scored
        .iter()
        .map(|(_, (r, _))| r.epsilon)
        .fold(0.0, f64::max);
    let rank = |(r, s): &(hand_control::grasp::GraspQuality, Option<f64>)| s.unwrap_or(r.epsilon);
    scored.sort_by(|(_, a), (_, b)| rank(b).total_cmp(&rank(a)));
    let mut plans: Vec<GraspPlan> = Vec::new();
    let mut chosen: Vec<(usize, Isometry3<f64>)> = Vec::new();
    for (candidate, (result, resistance)) in scored {
        if plans.len() == options.count || !result.force_closure {
            break;
        }
        let repeated = chosen
            .iter()
            .any(|(k, pose)| *k == candidate.preshape && same_pose(pose, &candidate.palm));
        if repeated {
            continue;
        }
        chosen.push((candidate.preshape, candidate.palm));
        let shape = &shapes[candidate.preshape];
        let mut touching: Vec<usize> = Vec::new();
        for c in &candidate.contacts {
            if let Some(f) = model
                .fingers()
                .iter()
                .position(|f| Some(&f.name) == c.finger.as_ref())
            {
                if !touching.contains(&f) {
                    touching.push(f);
                }
            }
        }
        touching.sort_unstable();
        plans.push(GraspPlan {
            kind: shape.kind,
            fingers: shape
                .fingers
                .iter()
                .map(|&f| model.fingers()[f].name.clone())
                .collect(),
            palm_pose: candidate.palm,
            open: candidate.open,
            q: candidate.q,
            contacts: candidate.contacts,
            fingers_in_contact: touching
                .iter()
                .map(|&f| model.fingers()[f].name.clone())
                .collect(),
            force_closure: result.force_closure,
            epsilon: result.epsilon,
            load_resistance: resistance,
            quality_options: quality,
            reference_point: reference,
        });
    }
    if plans.is_empty() {
        return Err(SimError::NoGrasp {
            object: object.name.clone(),
            hand: model.name.clone(),
            candidates,
            closed: closed_count,
            best_epsilon,
        });
    }
    Ok(GraspPlans {
        plans,
        candidates,
        closed: closed_count,
        scored: scored_count,
        unscorable,
    })
}

/// A candidate's pre-shape and palm pose (object frame), its hand at the
/// posture it closes from placed in the scene.
#[derive(Clone, Copy)]
struct Start {
    preshape: usize,
    palm: Isometry3<f64>,
}

/// What closing a candidate needs besides the scene: the hand, its
/// pre-shapes and the planner's options.
struct Closing<'a> {
    model: &'a Model,
    hand: &'a HandFrame,
    shapes: &'a [candidates::Preshape],
    options: &'a PlanOptions,
}

impl Closing<'_> {
    /// Closes the pre-shape's fingers of `start` from `q` (in: the posture
    /// the scene holds, clear of the object; out: closed) and pushes the
    /// candidate with its contacts onto `closed`, unless the hand reaches
    /// below the table, overlaps the object or touches it at fewer than
    /// three places.
    fn close(
        &self,
        scene: &mut PlanScene,
        closer: &mut Closer,
        start: Start,
        q: &mut [f64],
        closed: &mut Vec<Closed>,
    ) -> Result<()> {
        let (hand, options, palm) = (self.hand, self.options, start.palm);
        let clears = |scene: &PlanScene, pre_grasp: bool| {
            options
                .support
                .is_none_or(|s| s.clears(scene, &palm, &hand.normal, pre_grasp))
        };
        if !clears(scene, true) {
            return Ok(());
        }
        let open = q.to_vec();
        let touch = 0.5 * options.contact_distance;
        let fingers = &self.shapes[start.preshape].fingers;
        closer.close(self.model, scene, hand, fingers, touch, q)?;
        scene.update_all(closer.data());
        if !clears(scene, false) {
            return Ok(());
        }
        let Some(contacts) = collect_contacts(self.model, scene, &palm, options) else {
            return Ok(());
        };
        if contacts.len() >= 3 {
            closed.push(Closed {
                preshape: start.preshape,
                balance: balance(contacts.iter().map(|c| c.normal)),
                palm,
                open,
                q: q.to_vec(),
                contacts,
            });
        }
        Ok(())
    }
}

/// The object's box and principal axes across `up` (both ways, within
/// 6° of horizontal): the axes a pinch from above can span.
fn pinch_axes(object: &SimObject, up: &Vector3<f64>) -> Vec<Vector3<f64>> {
    approach_directions(object, 0, 0)
        .into_iter()
        .filter(|a| a.dot(up).abs() < 0.1)
        .collect()
}

/// The palm pose of a candidate (approach `a`, distal direction `u`, the
/// object's centre at `t` along the palm): the palm at the pre-shape's
/// gap from the object, backed off along the approach in
/// [`RAISE_STEP`]s while the open hand overlaps it (up to [`MAX_RAISE`]);
/// then, for a power pre-shape, advanced towards the object by the open
/// hand's smallest distance to it less the gap (a translation by d moves no
/// point by more than d, so it stays clear) until some shape is within
/// `touch`: the palm or the finger bases carry the object. `None` when no
/// clear pose is found.
#[allow(clippy::too_many_arguments)]
fn approach(
    scene: &mut PlanScene,
    hand: &HandFrame,
    open: &Data,
    shape: &candidates::Preshape,
    a: &Vector3<f64>,
    u: &Vector3<f64>,
    centre: &Vector3<f64>,
    t: f64,
    below: f64,
    touch: f64,
) -> Option<Isometry3<f64>> {
    let start = hand.palm_top + below + shape.gap;
    let place = |h: f64, scene: &mut PlanScene| {
        let p = hand.distal * t + hand.lateral * shape.across + hand.normal * h;
        let palm = palm_pose(hand, a, u, centre, &p);
        scene.place_object(&palm.inverse());
        scene.update_all(open);
        let nearest = (0..scene.links.len())
            .map(|s| scene.distance(s))
            .fold(f64::INFINITY, f64::min);
        (palm, nearest)
    };
    let mut h = start;
    let (mut palm, mut nearest) = place(h, scene);
    while nearest <= 0.0 {
        h += RAISE_STEP;
        if h > start + MAX_RAISE {
            return None;
        }
        (palm, nearest) = place(h, scene);
    }
    if shape.kind == GraspKind::Power {
        for _ in 0..APPROACH_STEPS {
            if nearest <= touch {
                break;
            }
            h -= nearest - shape.gap;
            (palm, nearest) = place(h, scene);
        }
    }
    (nearest > 0.0).then_some(palm)
}

/// The contacts of every hand shape within the contact distance of an
/// object part, in the object frame (`palm` the palm frame in it); `None`
/// when a shape overlaps the object deeper than [`PENETRATION_TOLERANCE`].
fn collect_contacts(
    model: &Model,
    scene: &PlanScene,
    palm: &Isometry3<f64>,
    options: &PlanOptions,
) -> Option<Vec<PlannedContact>> {
    let mut contacts = Vec::new();
    for (s, link) in scene.links.iter().enumerate() {
        for part in 0..scene.part_count() {
            let Some(contact) = scene.contact(s, part, options.contact_distance) else {
                continue;
            };
            if contact.distance < -PENETRATION_TOLERANCE {
                return None;
            }
            let finger = link.parent.and_then(|j| {
                model
                    .fingers()
                    .iter()
                    .find(|f| f.joints.contains(&j))
                    .map(|f| f.name.clone())
            });
            contacts.push(PlannedContact {
                link: link.parent.map_or_else(
                    || "palm".to_string(),
                    |j| model.joints()[j].body_name.clone(),
                ),
                finger,
                point: (palm * nalgebra::Point3::from(contact.point)).coords,
                normal: palm.rotation * contact.normal,
                distance: contact.distance,
            });
        }
    }
    Some(contacts)
}

/// Palm poses within 5 mm and 10° of each other.
fn same_pose(a: &Isometry3<f64>, b: &Isometry3<f64>) -> bool {
    (a.translation.vector - b.translation.vector).norm() < 0.005
        && (a.rotation.inverse() * b.rotation).angle() < 10f64.to_radians()
}
