//! The deepest penetration of the hand's links into an object, exact, with
//! the exact query run only where it can change the maximum.
//!
//! For convex A (a link) and B (a part of the object) the penetration depth
//! is δ = max(0, min over unit n of h_A(n) + h_B(−n)), h being the support
//! function; parry's `contact` query finds it by GJK, then EPA when the
//! shapes overlap. Any one direction n gives the bound
//! u(n) = h_A(n) + h_B(−n) ≥ δ, and u(n) ≤ 0 separates the pair (δ = 0).
//! The deepest penetration max δ over the pairs visits them by decreasing
//! bound (each along the pair's manifold normal, else the line between the
//! centres) and stops once a bound is at most the deepest exact depth
//! found: no later pair can exceed it. The exact depth is parry's query,
//! with EPA's buffers kept between calls so that it does not allocate and
//! a link hull's support points found by climbing its vertex graph
//! ([`crate::hull_support`]).

use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::epa::EPA;
use parry3d_f64::query::gjk::{self, CsoPoint, GJKResult, VoronoiSimplex};
use parry3d_f64::shape::{Ball, Cylinder, HalfSpace, Shape, SupportMap};
use rapier3d_f64::prelude::{ColliderHandle, ColliderSet, ContactPair};

use crate::hull_support::{ClimbingHull, HullGraph};

/// Link–part pairs the buffers hold before they grow.
const CANDIDATES: usize = 64;

/// One link–part pair and its bound on the depth.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    bound: f64,
    link: ColliderHandle,
    object: ColliderHandle,
    part: Option<usize>,
}

/// Reusable buffers of the deepest-penetration query (see the module).
pub(crate) struct DeepestPenetration {
    candidates: Vec<Candidate>,
    epa: EPA,
}

impl std::fmt::Debug for DeepestPenetration {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DeepestPenetration")
            .field("candidates", &self.candidates)
            .finish_non_exhaustive()
    }
}

impl Clone for DeepestPenetration {
    /// Fresh buffers (they are scratch space, not state).
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl Default for DeepestPenetration {
    /// Buffers already grown: room for [`CANDIDATES`] pairs, and EPA's
    /// after deep penetrations of curved shapes, which run it to its
    /// iteration limit, so that later queries do not allocate.
    fn default() -> Self {
        let mut epa = EPA::new();
        let (ball, cylinder) = (Ball::new(1.0), Cylinder::new(1.0, 1.0));
        for offset in [0.1, 0.5, 1.0] {
            let pos12 = Pose::from_translation(Vector::new(offset, 0.3 * offset, 0.1));
            support_map_depth(&pos12, &ball, &ball, &mut epa);
            support_map_depth(&pos12, &cylinder, &ball, &mut epa);
            support_map_depth(&pos12, &cylinder, &cylinder, &mut epa);
        }
        Self {
            candidates: Vec::with_capacity(CANDIDATES),
            epa,
        }
    }
}

impl DeepestPenetration {
    /// Forgets the pairs of the last query.
    pub(crate) fn clear(&mut self) {
        self.candidates.clear();
    }

    /// Adds the pair of the hand collider `link` and the object collider
    /// `object` whose narrow-phase pair is `pair`: one candidate per convex
    /// part of the object that the bound does not already separate.
    pub(crate) fn add(
        &mut self,
        colliders: &ColliderSet,
        link: ColliderHandle,
        link_graph: Option<&HullGraph>,
        object: ColliderHandle,
        pair: &ContactPair,
    ) {
        let (link_collider, object_collider) = (&colliders[link], &colliders[object]);
        let link_support = link_support(link_collider.shape(), link_graph);
        let link_pose = link_collider.position();
        let object_pose = object_collider.position();
        let link_first = pair.collider1 == link;
        let mut add_part = |part: Option<usize>, pose: &Pose, shape: &dyn Shape| {
            // The normal of the part's manifold (from the link towards the
            // object), else the line between the centres.
            let normal = pair
                .manifolds()
                .iter()
                .filter(|m| {
                    let subshape = if link_first { m.subshape2 } else { m.subshape1 };
                    part.is_none_or(|i| subshape as usize == i)
                })
                .map(|m| {
                    if link_first {
                        m.data.normal
                    } else {
                        -m.data.normal
                    }
                })
                .find(|n| n.length_squared() > 0.5)
                .unwrap_or(pose.translation - link_pose.translation);
            let bound = depth_bound(link_pose, link_support.as_ref(), pose, shape, normal);
            if bound > 0.0 {
                self.candidates.push(Candidate {
                    bound,
                    link,
                    object,
                    part,
                });
            }
        };
        match object_collider.shape().as_compound() {
            Some(compound) => {
                for (i, (local, shape)) in compound.shapes().iter().enumerate() {
                    add_part(Some(i), &(*object_pose * *local), shape.as_ref());
                }
            }
            None => add_part(None, object_pose, object_collider.shape()),
        }
    }

    /// The deepest exact penetration (m, ≥ 0) of the pairs added since the
    /// last [`DeepestPenetration::clear`]; `graph_of` gives a hand
    /// collider's hull graph, if it has one.
    pub(crate) fn deepest<'a>(
        &mut self,
        colliders: &ColliderSet,
        graph_of: impl Fn(ColliderHandle) -> Option<&'a HullGraph>,
    ) -> f64 {
        self.candidates
            .sort_unstable_by(|a, b| b.bound.total_cmp(&a.bound));
        let mut deepest = 0.0_f64;
        for candidate in &self.candidates {
            if candidate.bound <= deepest {
                break;
            }
            let link = &colliders[candidate.link];
            let object = &colliders[candidate.object];
            // The part's pose relative to the link, composed as parry's
            // composite query does.
            let link_to_object = link.position().inv_mul(object.position());
            let (pos12, shape) = match candidate.part {
                Some(i) => {
                    let (local, shape) = &object
                        .shape()
                        .as_compound()
                        .expect("a compound object")
                        .shapes()[i];
                    (link_to_object * *local, shape.as_ref())
                }
                None => (link_to_object, object.shape()),
            };
            let support = link_support(link.shape(), graph_of(candidate.link));
            let depth = exact_depth(&pos12, link.shape(), support.as_ref(), shape, &mut self.epa);
            deepest = deepest.max(depth);
        }
        deepest
    }
}

/// A link's support map: its hull climbing over its graph when it has one
/// ([`crate::hull_support`]), else its shape's.
enum LinkSupport<'a> {
    Climbing(ClimbingHull<'a>),
    Shape(&'a dyn SupportMap),
}

impl SupportMap for LinkSupport<'_> {
    fn local_support_point(&self, dir: Vector) -> Vector {
        match self {
            Self::Climbing(hull) => hull.local_support_point(dir),
            Self::Shape(shape) => shape.local_support_point(dir),
        }
    }
}

fn link_support<'a>(shape: &'a dyn Shape, graph: Option<&'a HullGraph>) -> Option<LinkSupport<'a>> {
    match (shape.as_convex_polyhedron(), graph) {
        (Some(hull), Some(graph)) => Some(LinkSupport::Climbing(ClimbingHull::new(hull, graph))),
        _ => shape.as_support_map().map(LinkSupport::Shape),
    }
}

/// The bound u(n) = h_1(n) + h_2(−n) ≥ δ along `direction` n (from shape
/// 1, of support map `s1`, towards shape 2, any length), +∞ when it is
/// zero or a shape has no support map.
fn depth_bound(
    pose1: &Pose,
    s1: Option<&LinkSupport>,
    pose2: &Pose,
    shape2: &dyn Shape,
    direction: Vector,
) -> f64 {
    match (s1, shape2.as_support_map(), direction.try_normalize()) {
        (Some(s1), Some(s2), Some(n)) => {
            (s1.support_point(pose1, n) - s2.support_point(pose2, -n)).dot(n)
        }
        _ => f64::INFINITY,
    }
}

/// The penetration depth (m, ≥ 0) of shape 1 (of support map `s1`, if it
/// has one) into shape 2 at `pos12` (shape 2's pose in shape 1's frame):
/// −d of parry's `contact` query at prediction 0 (0 without contact).
/// Pairs of support maps other than balls and half-spaces (the query's
/// GJK + EPA path) run that path here with `epa`'s buffers.
fn exact_depth(
    pos12: &Pose,
    shape1: &dyn Shape,
    s1: Option<&LinkSupport>,
    shape2: &dyn Shape,
    epa: &mut EPA,
) -> f64 {
    let special = |s: &dyn Shape| s.as_ball().is_some() || s.as_shape::<HalfSpace>().is_some();
    match (s1, shape2.as_support_map()) {
        (Some(g1), Some(g2)) if !special(shape1) && !special(shape2) => {
            support_map_depth(pos12, g1, g2, epa)
        }
        _ => parry3d_f64::query::contact(&Pose::IDENTITY, shape1, pos12, shape2, 0.0)
            .ok()
            .flatten()
            .map_or(0.0, |c| (-c.dist).max(0.0)),
    }
}

/// parry's `contact_support_map_support_map` at prediction 0 as a depth,
/// with a caller's EPA.
fn support_map_depth(pos12: &Pose, g1: &dyn SupportMap, g2: &dyn SupportMap, epa: &mut EPA) -> f64 {
    let dir = pos12.translation.try_normalize().unwrap_or(Vector::X);
    let mut simplex = VoronoiSimplex::new();
    simplex.reset(CsoPoint::from_shapes(pos12, g1, g2, dir));
    let closest = match gjk::closest_points(pos12, g1, g2, 0.0, true, &mut simplex) {
        GJKResult::ClosestPoints(p1, p2, n) => Some((p1, p2, n)),
        GJKResult::Intersection => epa.closest_points(pos12, g1, g2, &simplex),
        GJKResult::Proximity(_) | GJKResult::NoIntersection(_) => None,
    };
    closest.map_or(0.0, |(p1, p2, n)| (-(p2 - p1).dot(n)).max(0.0))
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use crate::grasp::{GraspConfig, GraspPlacement};
    use crate::{builtin_objects, GraspTrial};

    /// Steps a palm-up trial of `model` and `object` through the close and
    /// the hold and checks, at every step, the pruned deepest penetration
    /// against parry's query of every link against the whole object; returns
    /// the number of steps with a penetration and the deepest one (m). The
    /// two agree within 10 nm: the skipped pairs' bounds hold for the true
    /// depth, and EPA (the reference's too) stops short of it on curved
    /// shapes by picometres to nanometres.
    fn agrees_with_the_whole_query(model: &hand_kinematics::Model, object: &str) -> (usize, f64) {
        let object = builtin_objects::by_name(object).expect("a built-in object");
        let placement = GraspPlacement::new(model, &object).expect("a placement");
        let mut trial =
            GraspTrial::new(model, &object, &placement, &GraspConfig::default()).expect("a trial");
        let (mut penetrating, mut deepest) = (0, 0.0_f64);
        for step in 0..1500 {
            trial.step(&Vector3::zeros()).expect("a stable step");
            let pruned = trial.contacts().max_penetration();
            let whole = trial.world().reference_max_penetration(trial.object());
            assert!(
                (pruned - whole).abs() <= 1e-8,
                "{} + {}, step {step}: pruned {pruned:e} m, whole query {whole:e} m",
                model.name,
                object.name
            );
            penetrating += usize::from(whole > 0.0);
            deepest = deepest.max(whole);
        }
        (penetrating, deepest)
    }

    #[test]
    fn pruned_deepest_penetration_matches_the_whole_query() {
        let modular = hand_kinematics::builtin::modular_hand().expect("the modular hand");
        let seed = hand_kinematics::builtin::seed_hand().expect("the seed hand");
        let mut scenes = vec![
            (seed.clone(), "rubber-ball"),
            (modular.clone(), "plastic-cylinder"),
            (modular.clone(), "irregular-object"),
            (modular, "cup"),
            (seed, "card"),
        ];
        if let Ok(path) = dexhand_tests::shared_path("models/allegro_hand/allegro_hand_right.urdf")
        {
            let allegro = hand_kinematics::builtin::load(path.to_str().expect("a UTF-8 path"))
                .expect("Allegro");
            scenes.push((allegro, "plastic-cylinder"));
        }
        for (model, object) in &scenes {
            let (penetrating, deepest) = agrees_with_the_whole_query(model, object);
            eprintln!(
                "{} + {object}: {penetrating} of 1500 steps penetrating, deepest {:.3} mm",
                model.name,
                deepest * 1e3
            );
            assert!(
                penetrating > 100,
                "{} + {object}: the links touch",
                model.name
            );
        }
    }
}
