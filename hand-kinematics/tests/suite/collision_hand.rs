//! Collision checks on the seed hand: closed-form distances at known
//! postures, the default pair rules, tolerance, objects, trajectories and bad
//! input.

use hand_kinematics::Pose;
use std::collections::HashSet;

use approx::assert_relative_eq;
use hand_kinematics::{
    builtin, forward_kinematics, Data, FrameKind, Geometry, JointSpec, Model, ModelBuilder, Shape,
};
use hand_kinematics::{
    default_pairs, ColliderId, CollisionModel, CollisionOptions, CollisionReport,
};
use nalgebra::{DVector, Point3, Rotation3, Translation3, Vector3};
use proptest::prelude::*;
use rand::SeedableRng;

const MM: f64 = 1e-3;

fn deg(d: f64) -> f64 {
    d.to_radians()
}

/// Neutral posture with the named coordinates set (degrees).
fn posture(model: &Model, set: &[(&str, f64)]) -> DVector<f64> {
    let mut q = model.neutral();
    for (name, d) in set {
        let k = model
            .coordinates()
            .iter()
            .position(|c| c.name == *name)
            .unwrap();
        q[k] = deg(*d);
    }
    q
}

fn query<'a>(
    collision: &'a mut CollisionModel,
    model: &Model,
    q: &DVector<f64>,
    options: &CollisionOptions,
) -> &'a CollisionReport {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q.as_slice()).unwrap();
    collision.self_collision(model, &data, options).unwrap()
}

/// Names (first, second) of the colliding pairs.
fn colliding_names(collision: &CollisionModel, report: &CollisionReport) -> Vec<(String, String)> {
    report
        .colliding()
        .map(|p| {
            (
                collision.label(p.first).unwrap().name.to_string(),
                collision.label(p.second).unwrap().name.to_string(),
            )
        })
        .collect()
}

fn pair_distance(collision: &CollisionModel, report: &CollisionReport, a: &str, b: &str) -> f64 {
    let (ia, ib) = (
        collision.geometry_index(a).unwrap(),
        collision.geometry_index(b).unwrap(),
    );
    report
        .self_pairs()
        .iter()
        .find(|p| {
            let ids = [p.first, p.second];
            ids.contains(&ColliderId::Geometry(ia)) && ids.contains(&ColliderId::Geometry(ib))
        })
        .unwrap_or_else(|| panic!("pair {a} – {b} is not checked"))
        .distance()
}

/// The seed hand's collision model and its default report at q = 0.
fn seed_hand_at_neutral() -> (CollisionModel, CollisionReport) {
    let model = builtin::seed_hand().unwrap();
    let mut collision = CollisionModel::new(&model).unwrap();
    let report = query(
        &mut collision,
        &model,
        &model.neutral(),
        &CollisionOptions::default(),
    )
    .clone();
    (collision, report)
}

#[test]
fn seed_hand_is_clear_at_neutral_with_closed_form_gaps() {
    // hand-kinematics/models/seed_hand.toml at q = 0: straight parallel fingers 18 mm apart
    // with 7 mm capsules. The tip row of papers/001 (d₄ = 5 mm along the last
    // joint axis, the palm's −y) points each 4 mm tip capsule 5 mm sideways
    // towards the next finger: 18 − 5 − 4 − 7 = 2 mm to the neighbour's distal
    // link. The thumb's second link runs 5 + 10·cos 60° = 10 mm above the
    // finger bases, 12 mm above the palm top (z = −2 mm): 12 − 7 = 5 mm.
    let (collision, report) = seed_hand_at_neutral();
    assert!(
        !report.has_collision(),
        "{:?}",
        colliding_names(&collision, &report)
    );
    for (a, b) in [("index", "middle"), ("middle", "ring"), ("ring", "little")] {
        assert_relative_eq!(
            pair_distance(
                &collision,
                &report,
                &format!("{a}_j4_link"),
                &format!("{b}_j3_link")
            ),
            2.0 * MM,
            epsilon = 1e-12
        );
    }
    assert_relative_eq!(
        pair_distance(&collision, &report, "palm", "thumb_j2_link"),
        5.0 * MM,
        epsilon = 1e-12
    );
    assert_relative_eq!(report.min_distance(), 2.0 * MM, epsilon = 1e-12);
}

#[test]
fn neighbouring_straight_links_are_4_mm_apart() {
    // 18 mm spacing − 2 × 7 mm radius.
    let (collision, report) = seed_hand_at_neutral();
    for (a, b) in [("index", "middle"), ("middle", "ring"), ("ring", "little")] {
        for (la, lb) in [
            ("j1", "j1"),
            ("j2", "j2"),
            ("j3", "j3"),
            ("j2", "j1"),
            ("j3", "j2"),
        ] {
            let d = pair_distance(
                &collision,
                &report,
                &format!("{a}_{la}_link"),
                &format!("{b}_{lb}_link"),
            );
            assert_relative_eq!(d, 4.0 * MM, epsilon = 1e-12);
        }
    }
}

/// Index straight, middle and little flexed 90° at j2 (so no tip points at a
/// parallel neighbour).
fn clear_setup() -> (Model, CollisionModel, DVector<f64>) {
    let model = builtin::seed_hand().unwrap();
    let collision = CollisionModel::new(&model).unwrap();
    let q = posture(&model, &[("middle_j2", 90.0), ("little_j2", 90.0)]);
    (model, collision, q)
}

#[test]
fn a_flexed_posture_has_no_self_collision_and_a_4_mm_minimum() {
    let (model, mut collision, q) = clear_setup();
    let report = query(&mut collision, &model, &q, &CollisionOptions::default()).clone();
    assert!(
        !report.has_collision(),
        "{:?}",
        colliding_names(&collision, &report)
    );
    // Index j2 link (horizontal from its base) vs the vertical middle j2 link,
    // both starting at z = 10 mm with bases 18 mm apart: 18 − 14 = 4 mm, the
    // same as the straight neighbours ring–little... and nothing closer.
    assert_relative_eq!(report.min_distance(), 4.0 * MM, epsilon = 1e-12);
    assert_relative_eq!(
        pair_distance(&collision, &report, "index_j2_link", "middle_j2_link"),
        4.0 * MM,
        epsilon = 1e-12
    );
}

#[test]
fn abducting_index_and_middle_towards_each_other_collides_and_names_the_pair() {
    // Index abducts by −α, middle by +α about the palm normal at their bases
    // 18 mm apart: the ends of their j2 links (30 mm out) come to
    // 18 − 2·30·sin α between axes, so d = 18 − 60 sin α − 14 (mm).
    let model = builtin::seed_hand().unwrap();
    let mut collision = CollisionModel::new(&model).unwrap();
    let neutral: HashSet<_> = colliding_names(
        &collision.clone(),
        query(
            &mut collision,
            &model,
            &model.neutral(),
            &CollisionOptions::default(),
        ),
    )
    .into_iter()
    .collect();
    let alpha = 5.0;
    let q = posture(&model, &[("index_j1", -alpha), ("middle_j1", alpha)]);
    let report = query(&mut collision, &model, &q, &CollisionOptions::default()).clone();
    let expected = (18.0 - 60.0 * deg(alpha).sin() - 14.0) * MM;
    assert!(expected < 0.0);
    assert_relative_eq!(
        pair_distance(&collision, &report, "index_j2_link", "middle_j2_link"),
        expected,
        epsilon = 1e-12
    );
    let names = colliding_names(&collision, &report);
    assert!(names.contains(&("index_j2_link".into(), "middle_j2_link".into())));
    // Every new collision is between index and middle, and the report says so.
    for p in report.colliding() {
        let (a, b) = (
            collision.label(p.first).unwrap(),
            collision.label(p.second).unwrap(),
        );
        if neutral.contains(&(a.name.to_string(), b.name.to_string())) {
            continue;
        }
        assert_eq!(
            (a.finger, b.finger),
            (Some("index"), Some("middle")),
            "{}",
            collision.describe(p)
        );
    }
    let text = collision.describe(report.closest().unwrap());
    assert!(text.contains("index") && text.contains("middle"), "{text}");
    assert!(text.contains("colliding"));
}

#[test]
fn tolerance_decides_at_0_4_mm() {
    // A 5 mm ball 0.4 mm above the straight index j2 link (axis at z = 10 mm, radius 7 mm).
    let (model, mut collision, q) = clear_setup();
    let z = (10.0 + 7.0 + 0.4 + 5.0) * MM;
    collision
        .add_object(
            "ball",
            Shape::Sphere { radius: 5.0 * MM },
            Pose::translation(60.0 * MM, 27.0 * MM, z),
        )
        .unwrap();
    let g = collision.geometry_index("index_j2_link").unwrap();
    for (eps, colliding) in [(0.5 * MM, true), (0.3 * MM, false)] {
        let report = query(
            &mut collision,
            &model,
            &q,
            &CollisionOptions::with_tolerance(eps),
        );
        let pair = report
            .object_pairs()
            .iter()
            .find(|p| p.first == ColliderId::Geometry(g))
            .unwrap();
        assert_eq!(pair.second, ColliderId::Object(0));
        assert_relative_eq!(pair.distance(), 0.4 * MM, epsilon = 1e-12);
        assert_eq!(pair.colliding, colliding, "ε = {eps}");
        assert_eq!(report.has_collision(), colliding);
        assert_relative_eq!(report.min_distance(), 0.4 * MM, epsilon = 1e-12);
        // Witnesses: the top of the link and the bottom of the ball.
        assert_relative_eq!(pair.separation.point_first.z, 17.0 * MM, epsilon = 1e-12);
        assert_relative_eq!(pair.separation.point_second.z, 17.4 * MM, epsilon = 1e-12);
    }
}

#[test]
fn objects_can_be_moved_and_removed() {
    let (model, mut collision, q) = clear_setup();
    let n_self = collision.pairs().len();
    let cube = Shape::ConvexHull {
        vertices: [-1.0, 1.0]
            .iter()
            .flat_map(|&x| {
                [-1.0, 1.0].iter().flat_map(move |&y| {
                    [-1.0, 1.0]
                        .iter()
                        .map(move |&z| Point3::new(x, y, z) * 5.0 * MM)
                })
            })
            .collect(),
    };
    collision
        .add_object("cube", cube, Pose::translation(0.3, 0.0, 0.0))
        .unwrap();
    assert_eq!(collision.object_count(), 1);
    let report = query(&mut collision, &model, &q, &CollisionOptions::default());
    assert_eq!(
        report.object_pairs().len(),
        model.geometries().len(),
        "every geometry against the object"
    );
    assert_eq!(report.self_pairs().len(), n_self);
    assert!(report.object_pairs().iter().all(|p| p.distance() > 0.1));
    // Move the cube onto the palm top (z = −2 mm): it now touches the palm.
    collision
        .set_object_pose("cube", Pose::translation(0.0, 0.0, 3.0 * MM))
        .unwrap();
    let palm = collision.geometry_index("palm").unwrap();
    let report = query(&mut collision, &model, &q, &CollisionOptions::default());
    let p = report
        .object_pairs()
        .iter()
        .find(|p| p.first == ColliderId::Geometry(palm))
        .unwrap();
    assert_relative_eq!(p.distance(), 0.0, epsilon = 1e-9);
    assert!(p.colliding);
    collision.remove_object("cube").unwrap();
    let report = query(&mut collision, &model, &q, &CollisionOptions::default());
    assert!(report.object_pairs().is_empty());
    assert!(collision.remove_object("cube").is_err());
}

#[test]
fn default_pairs_skip_same_body_and_adjacent_bodies() {
    let model = builtin::seed_hand().unwrap();
    let pairs = default_pairs(&model);
    let g = model.geometries();
    let parent_of = |b: Option<usize>| b.map(|j| model.joints()[j].parent);
    for &(a, b) in &pairs {
        let (ba, bb) = (g[a].parent, g[b].parent);
        assert_ne!(ba, bb, "same body: {} {}", g[a].name, g[b].name);
        assert_ne!(parent_of(ba), Some(bb), "{} {}", g[a].name, g[b].name);
        assert_ne!(parent_of(bb), Some(ba), "{} {}", g[a].name, g[b].name);
    }
    // 21 geometries, C(21,2) = 210, minus 4 adjacent pairs per finger
    // (palm–j1, j1–j2, j2–j3, j3–j4).
    assert_eq!(pairs.len(), 210 - 5 * 4);
    let collision = CollisionModel::new(&model).unwrap();
    let has = |a: &str, b: &str| collision.has_pair(a, b).unwrap();
    assert!(has("index_j1_link", "middle_j1_link"), "different fingers");
    assert!(
        has("index_j1_link", "index_j3_link"),
        "non-adjacent, same finger"
    );
    assert!(has("index_j2_link", "index_j4_link"));
    assert!(has("palm", "index_j2_link"), "palm vs a non-first body");
    assert!(!has("palm", "index_j1_link"), "palm vs a first body");
    assert!(!has("index_j1_link", "index_j2_link"), "adjacent");
    assert!(!has("index_j3_link", "index_j4_link"), "adjacent");
}

#[test]
fn two_shapes_on_one_body_are_not_paired() {
    let mut b = ModelBuilder::new("two_shapes");
    let j0 = b
        .add_joint(JointSpec::revolute(
            "j0",
            None,
            Pose::identity(),
            Vector3::z(),
            -1.0,
            1.0,
        ))
        .unwrap();
    let j1 = b
        .add_joint(JointSpec::revolute(
            "j1",
            Some(j0),
            Pose::translation(0.1, 0.0, 0.0),
            Vector3::z(),
            -1.0,
            1.0,
        ))
        .unwrap();
    let j2 = b
        .add_joint(JointSpec::revolute(
            "j2",
            Some(j1),
            Pose::translation(0.1, 0.0, 0.0),
            Vector3::z(),
            -1.0,
            1.0,
        ))
        .unwrap();
    let tip = b
        .add_frame("tip", Some(j2), Pose::identity(), FrameKind::Fingertip)
        .unwrap();
    b.add_finger("f", tip).unwrap();
    for (name, parent) in [("a0", Some(j0)), ("b0", Some(j0)), ("c2", Some(j2))] {
        b.add_geometry(Geometry {
            name: name.into(),
            parent,
            placement: Pose::identity(),
            shape: Shape::Sphere { radius: 0.01 },
        })
        .unwrap();
    }
    let model = b.build().unwrap();
    // a0, b0 share a body; c2 is two joints away from both.
    assert_eq!(default_pairs(&model), vec![(0, 2), (1, 2)]);
}

#[test]
fn pairs_are_configurable_by_index_or_name() {
    let model = builtin::seed_hand().unwrap();
    let collision = CollisionModel::new(&model).unwrap();
    let mut c = collision
        .clone()
        .with_pairs([
            ("index_j2_link", "middle_j2_link"),
            ("middle_j2_link", "index_j2_link"),
        ])
        .unwrap();
    let (i, m) = (
        c.geometry_index("index_j2_link").unwrap(),
        c.geometry_index("middle_j2_link").unwrap(),
    );
    assert_eq!(c.pairs(), &[(i.min(m), i.max(m))]);
    assert!(
        c.add_pair(0usize, 1usize).unwrap(),
        "palm – thumb_j1 by index"
    );
    assert!(
        !c.add_pair("thumb_j1_link", "palm").unwrap(),
        "already there"
    );
    assert!(c.remove_pair(m, i).unwrap());
    assert!(!c.remove_pair(m, i).unwrap());
    let report = query(
        &mut c,
        &model,
        &model.neutral(),
        &CollisionOptions::default(),
    );
    assert_eq!(report.self_pairs().len(), 1);
    // Bad names and indices are errors naming them.
    let err = c.add_pair("index_j2_link", "no_such_link").unwrap_err();
    assert!(err.to_string().contains("no_such_link"), "{err}");
    assert!(c.add_pair(0usize, 999usize).is_err());
    assert!(c.add_pair("palm", "palm").is_err());
    assert!(collision.clone().with_pairs([("palm", "nope")]).is_err());
}

/// The plate of the tunnelling test: 1 mm thick, in the plane through the
/// index j2 axis at 30° of flexion, from 20 mm to 60 mm out along the
/// finger, spanning y ∈ [17, 37] mm (the index finger only).
fn plate_pose() -> Pose {
    // Index j2 axis passes through (45, 27, 10) mm along −y; flexion by φ turns
    // the finger direction x towards +z: (cos φ, 0, sin φ).
    let phi = deg(30.0);
    let centre =
        Vector3::new(45.0, 27.0, 10.0) * MM + Vector3::new(phi.cos(), 0.0, phi.sin()) * 40.0 * MM;
    Pose::from_parts(
        Translation3::from(centre),
        Rotation3::from_axis_angle(&-Vector3::y_axis(), phi),
    )
}

fn plate() -> Shape {
    Shape::Cuboid {
        half_extents: Vector3::new(20.0 * MM, 10.0 * MM, 0.5 * MM),
    }
}

#[test]
fn a_fast_flexion_through_a_thin_plate_is_caught_though_both_ends_are_clear() {
    let (model, mut collision, q_start) = clear_setup();
    collision
        .add_object("plate", plate(), plate_pose())
        .unwrap();
    let q_end = posture(
        &model,
        &[("middle_j2", 90.0), ("little_j2", 90.0), ("index_j2", 60.0)],
    );
    let options = CollisionOptions::default();
    // The naive check: both waypoints are clear (2.57 mm from the plate).
    let mut data = Data::new(&model);
    for q in [&q_start, &q_end] {
        forward_kinematics(&model, &mut data, q.as_slice()).unwrap();
        let report = collision.self_collision(&model, &data, &options).unwrap();
        assert!(!report.has_collision(), "endpoint not clear");
        // Closed form: the plate edge at 20 mm, 0.5 mm off the 30° plane, seen
        // from the finger axis 30° away: 20 sin 30° − 0.5 cos 30° − 7 mm.
        let expected = (20.0 * deg(30.0).sin() - 0.5 * deg(30.0).cos() - 7.0) * MM;
        assert_relative_eq!(report.min_distance(), expected, epsilon = 1e-9);
    }
    // 60° in 10 ms.
    let times = [0.0, 0.01];
    let report = collision
        .check_trajectory(
            &model,
            &mut data,
            &[q_start.clone(), q_end.clone()],
            &times,
            &options,
        )
        .unwrap();
    let contact = report.contact.as_ref().expect("the plate must be caught");
    assert_eq!(contact.second_name, "plate");
    assert!(
        contact.first_name.starts_with("index_j"),
        "{}",
        contact.first_name
    );
    assert!(contact.pair.distance() < options.tolerance);
    assert!(report.certified_distance >= options.tolerance - options.trajectory_resolution - 1e-12);
    // When: the finger at angle φ is d(φ) = ρ sin(β − φ) − 7 mm from the plate
    // edge (ρ, β its polar coordinates about the j2 axis). The reported posture
    // has d < ε and all earlier ones d ≥ ε − δ, so φ(ε) < φ_reported ≤ φ(ε − δ).
    let rho = (20.0f64.powi(2) + 0.25).sqrt() * MM;
    let beta = deg(30.0) - (0.5f64 / 20.0).atan();
    let phi_at = |d: f64| beta - ((7.0 * MM + d) / rho).asin();
    let phi_reported = contact.posture[model
        .coordinates()
        .iter()
        .position(|c| c.name == "index_j2")
        .unwrap()];
    assert!(
        phi_reported > phi_at(options.tolerance) - 1e-9,
        "{phi_reported}"
    );
    assert!(phi_reported <= phi_at(options.tolerance - options.trajectory_resolution) + 1e-9);
    assert_relative_eq!(
        contact.time,
        0.01 * phi_reported / deg(60.0),
        epsilon = 1e-12
    );
    assert_eq!(contact.segment, 0);
    // Without the plate the same motion is clear.
    collision.remove_object("plate").unwrap();
    let clear = collision
        .check_trajectory(&model, &mut data, &[q_start, q_end], &times, &options)
        .unwrap();
    assert!(clear.is_clear());
}

#[test]
fn the_certified_bound_holds_at_densely_sampled_postures() {
    // A clear multi-segment motion; the certified lower bound must not exceed
    // the distance at any of 400 samples along the path.
    let (model, mut collision, q0) = clear_setup();
    let q1 = posture(
        &model,
        &[
            ("middle_j2", 90.0),
            ("little_j2", 90.0),
            ("index_j2", 40.0),
            ("ring_j1", 15.0),
        ],
    );
    let q2 = posture(
        &model,
        &[
            ("middle_j2", 60.0),
            ("little_j2", 90.0),
            ("index_j3", 60.0),
            ("thumb_j1", 20.0),
        ],
    );
    let waypoints = [q0, q1, q2];
    let times = [0.0, 0.5, 1.5];
    let options = CollisionOptions::default();
    let mut data = Data::new(&model);
    let report = collision
        .check_trajectory(&model, &mut data, &waypoints, &times, &options)
        .unwrap();
    assert!(report.is_clear(), "{:?}", report.contact);
    let mut sampled_min = f64::INFINITY;
    for seg in 0..2 {
        for k in 0..=200 {
            let s = k as f64 / 200.0;
            let q = &waypoints[seg] + (&waypoints[seg + 1] - &waypoints[seg]) * s;
            sampled_min =
                sampled_min.min(query(&mut collision, &model, &q, &options).min_distance());
        }
    }
    assert!(report.certified_distance <= sampled_min + 1e-12);
    assert!(report.min_distance >= sampled_min - 1e-12);
    assert!(report.certified_distance >= options.tolerance - options.trajectory_resolution - 1e-12);
    assert!(report.postures >= 3);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn motion_bound_covers_the_displacement_of_every_point(seed in 0u64..1_000_000) {
        let model = builtin::seed_hand().unwrap();
        let collision = CollisionModel::new(&model).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let q0 = model.random_configuration(&mut rng);
        let q1 = model.random_configuration(&mut rng);
        let mut d0 = Data::new(&model);
        let mut ds = Data::new(&model);
        forward_kinematics(&model, &mut d0, q0.as_slice()).unwrap();
        for (g, geometry) in model.geometries().iter().enumerate() {
            let bound = collision.motion_bound(&model, g, q0.as_slice(), q1.as_slice()).unwrap();
            // Extreme points of the shape: capsule ends ± radius along the axes.
            let Shape::Capsule { half_length, radius } = geometry.shape else { continue };
            let mut points = Vec::new();
            for z in [-half_length, half_length] {
                for u in [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y(), Vector3::z(), -Vector3::z()] {
                    points.push(geometry.placement * (Point3::new(0.0, 0.0, z) + u * radius));
                }
            }
            for k in 1..=10 {
                let s = k as f64 / 10.0;
                let q = &q0 + (&q1 - &q0) * s;
                forward_kinematics(&model, &mut ds, q.as_slice()).unwrap();
                for p in &points {
                    let a = d0.body_pose(geometry.parent) * p;
                    let b = ds.body_pose(geometry.parent) * p;
                    prop_assert!((b - a).norm() <= bound * s + 1e-12,
                        "{}: moved {} > bound {}", geometry.name, (b - a).norm(), bound * s);
                }
            }
        }
    }
}

#[test]
fn bad_input_is_an_error() {
    let (model, mut collision, q) = clear_setup();
    let options = CollisionOptions::default();
    let mut data = Data::new(&model);
    assert!(collision.geometry_index("no_such_geometry").is_err());
    // Waypoints of the wrong length, NaN, non-increasing times, mismatched times.
    let short = DVector::zeros(model.nq() - 1);
    let err = collision
        .check_trajectory(
            &model,
            &mut data,
            &[q.clone(), short],
            &[0.0, 1.0],
            &options,
        )
        .unwrap_err();
    assert!(err.to_string().contains("waypoint 1"), "{err}");
    let mut nan = q.clone();
    nan[3] = f64::NAN;
    let err = collision
        .check_trajectory(&model, &mut data, &[nan, q.clone()], &[0.0, 1.0], &options)
        .unwrap_err();
    assert!(err.to_string().contains("waypoint 0"), "{err}");
    let err = collision
        .check_trajectory(
            &model,
            &mut data,
            &[q.clone(), q.clone()],
            &[1.0, 1.0],
            &options,
        )
        .unwrap_err();
    assert!(err.to_string().contains("time"), "{err}");
    assert!(collision
        .check_trajectory(&model, &mut data, &[q.clone(), q.clone()], &[0.0], &options)
        .is_err());
    assert!(collision
        .check_trajectory(&model, &mut data, &[], &[], &options)
        .is_err());
    assert!(collision
        .motion_bound(&model, 0, q.as_slice(), &[0.0; 3])
        .is_err());
    // NaN object poses.
    let nan_pose = Pose::translation(f64::NAN, 0.0, 0.0);
    let err = collision
        .add_object("bad", Shape::Sphere { radius: 0.01 }, nan_pose)
        .unwrap_err();
    assert!(err.to_string().contains("bad"), "{err}");
    collision
        .add_object(
            "ok",
            Shape::Sphere { radius: 0.01 },
            Pose::translation(1.0, 0.0, 0.0),
        )
        .unwrap();
    assert!(collision.set_object_pose("ok", nan_pose).is_err());
    assert!(collision
        .set_object_pose("missing", Pose::identity())
        .is_err());
    assert!(
        collision
            .add_object("ok", Shape::Sphere { radius: 0.01 }, Pose::identity())
            .is_err(),
        "duplicate name"
    );
    // Bad tolerance; data or model of another hand.
    forward_kinematics(&model, &mut data, q.as_slice()).unwrap();
    assert!(collision
        .self_collision(&model, &data, &CollisionOptions::with_tolerance(-1.0))
        .is_err());
    let finger = builtin::seed_finger().unwrap();
    assert!(collision.self_collision(&finger, &data, &options).is_err());
    let other = Data::new(&finger);
    assert!(collision.self_collision(&model, &other, &options).is_err());
    let mut broken = data.clone();
    broken.body_poses[5].translation.vector.x = f64::NAN;
    let err = collision
        .self_collision(&model, &broken, &options)
        .unwrap_err();
    assert!(err.to_string().contains("index_j2_link"), "{err}");
    // A degenerate hull in a model is an error naming the geometry.
    let mut b = ModelBuilder::new("flat");
    let j = b
        .add_joint(JointSpec::revolute(
            "j",
            None,
            Pose::identity(),
            Vector3::z(),
            -1.0,
            1.0,
        ))
        .unwrap();
    let tip = b
        .add_frame("tip", Some(j), Pose::identity(), FrameKind::Fingertip)
        .unwrap();
    b.add_finger("f", tip).unwrap();
    b.add_geometry(Geometry {
        name: "flat_link".into(),
        parent: Some(j),
        placement: Pose::identity(),
        shape: Shape::ConvexHull {
            vertices: vec![
                Point3::origin(),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
            ],
        },
    })
    .unwrap();
    let err = CollisionModel::new(&b.build().unwrap()).unwrap_err();
    assert!(err.to_string().contains("flat_link"), "{err}");
}

#[test]
fn the_collision_model_can_be_shared_across_threads() {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<CollisionModel>();
    send_sync::<CollisionReport>();
}

#[test]
fn flexing_the_index_beside_a_flexed_middle_first_touches_at_the_closed_form_angle() {
    // Middle flexed 90° (vertical at x = 45 mm, y = 9 mm, from z = 10 up to
    // 65 mm). The index flexes at j2 from 0 to 90°: its tip capsule axis starts
    // 55 mm from the j2 axis and points 5 mm towards −y, so its end is at
    // x = 45 + 55 cos φ, y = 22, z = 10 + 55 sin φ, and the distance from the
    // 4 mm tip capsule to the 7 mm middle j3 link is
    // d(φ) = √((55 cos φ)² + 13²) − 11 mm: it never drops below 2 mm, so the
    // check runs with a 3 mm tolerance (contact near φ = 84.6°). Both
    // geometries of the pair are on moving bodies here, one of them still.
    let (model, mut collision, q0) = clear_setup();
    let q1 = posture(
        &model,
        &[("middle_j2", 90.0), ("little_j2", 90.0), ("index_j2", 90.0)],
    );
    let options = CollisionOptions::with_tolerance(3.0 * MM);
    let mut data = Data::new(&model);
    let report = collision
        .check_trajectory(&model, &mut data, &[q0, q1], &[0.0, 2.0], &options)
        .unwrap();
    let contact = report
        .contact
        .expect("the index tip reaches the middle finger");
    assert_eq!(
        (contact.first_name.as_str(), contact.second_name.as_str()),
        ("index_j4_link", "middle_j3_link")
    );
    let phi_at =
        |d: f64| (((11.0 * MM + d).powi(2) - (13.0 * MM).powi(2)).sqrt() / (55.0 * MM)).acos();
    let k = model
        .coordinates()
        .iter()
        .position(|c| c.name == "index_j2")
        .unwrap();
    let phi = contact.posture[k];
    assert!(phi > phi_at(options.tolerance) - 1e-9, "{phi}");
    assert!(phi <= phi_at(options.tolerance - options.trajectory_resolution) + 1e-9);
    assert_relative_eq!(contact.time, 2.0 * phi / deg(90.0), epsilon = 1e-12);
    // Witnesses: from the tip axis end towards the middle axis point at the same
    // height, 4 and 7 mm out from the two axes.
    let tip = Point3::new(45.0 + 55.0 * phi.cos(), 22.0, 10.0 + 55.0 * phi.sin()) * MM;
    let axis = Point3::new(45.0, 9.0, 10.0 + 55.0 * phi.sin()) * MM;
    let n = (axis - tip).normalize();
    let s = contact.pair.separation;
    assert_relative_eq!(s.point_first, tip + n * 4.0 * MM, epsilon = 1e-9);
    assert_relative_eq!(s.point_second, axis - n * 7.0 * MM, epsilon = 1e-9);
    assert_relative_eq!(s.distance, (axis - tip).norm() - 11.0 * MM, epsilon = 1e-12);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn no_sampled_posture_before_the_reported_contact_is_closer_than_eps_minus_delta(
        seed in 0u64..1_000_000,
        plate_at in [0.05..0.12f64, -0.04..0.05f64, 0.025..0.08f64],
    ) {
        // From the clear posture to a random one, with a thin plate somewhere:
        // every posture before the reported contact (or on the whole path when
        // clear) must keep every pair at ≥ ε − δ, checked on 50 samples.
        let (model, mut collision, q0) = clear_setup();
        collision
            .add_object("plate", plate(), Pose::new(Vector3::from(plate_at), Vector3::new(0.3, 0.5, 0.0)))
            .unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let q1 = model.random_configuration(&mut rng);
        let options = CollisionOptions::default();
        let mut data = Data::new(&model);
        let report = collision
            .check_trajectory(&model, &mut data, &[q0.clone(), q1.clone()], &[0.0, 1.0], &options)
            .unwrap();
        let until = report.contact.as_ref().map_or(1.0, |c| c.parameter);
        prop_assume!(until > 0.0, "the plate overlaps the start posture");
        if let Some(c) = &report.contact {
            prop_assert!(c.pair.distance() < options.tolerance);
        }
        for k in 0..50 {
            let s = until * k as f64 / 50.0;
            if report.contact.is_some() && s >= until {
                continue;
            }
            let q = &q0 + (&q1 - &q0) * s;
            let d = query(&mut collision, &model, &q, &options).min_distance();
            prop_assert!(d >= options.tolerance - options.trajectory_resolution - 1e-12,
                "at s = {s} (< {until}) d = {d}");
        }
    }
}
