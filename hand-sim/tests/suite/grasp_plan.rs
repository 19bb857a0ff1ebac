//! The grasp planner: force-closure plans of a sphere, a box and a cylinder
//! by two hands whose contacts lie on the object's surface (closed forms),
//! whose postures do not interpenetrate the object (hand-kinematics' own
//! collision model as the independent check) and whose ε is
//! hand-control's for those contacts; no grasp of an object larger than
//! the hand, with the best ε in the message; bad input named.

use hand_control::grasp::{grasp_quality, Contact};
use hand_kinematics::{forward_kinematics, CollisionModel, CollisionOptions, Data, Model, Shape};
use hand_sim::plan::{plan_grasps, GraspPlan, PlanOptions};
use hand_sim::{SimError, SimObject};
use nalgebra::{Isometry3, IsometryMatrix3, Vector3};

/// Penetration (m) the independent collision check tolerates (EPA's
/// estimate of touching shapes).
const OVERLAP: f64 = 5e-5;
/// How far (m) a contact point may lie off the closed-form surface.
const ON_SURFACE: f64 = 1e-6;

/// The object's closed-form signed distance at `p` (object frame) and its
/// shape for hand-kinematics' collision model.
enum Solid {
    Sphere(f64),
    Box(Vector3<f64>),
    Cylinder(f64, f64),
}

impl Solid {
    fn signed_distance(&self, p: &Vector3<f64>) -> f64 {
        match self {
            Self::Sphere(r) => p.norm() - r,
            Self::Box(half) => (p.abs() - half).max(),
            Self::Cylinder(r, half) => f64::max(p.xy().norm() - r, p.z.abs() - half),
        }
    }

    fn shape(&self) -> Shape {
        match *self {
            Self::Sphere(radius) => Shape::Sphere { radius },
            Self::Box(half_extents) => Shape::Cuboid { half_extents },
            Self::Cylinder(radius, half_length) => Shape::Cylinder {
                radius,
                half_length,
            },
        }
    }
}

fn objects() -> Vec<(&'static str, Solid)> {
    vec![
        ("sphere:r=30mm,m=100g,mu=0.9", Solid::Sphere(0.03)),
        (
            "box:x=80mm,y=30mm,z=20mm,m=300g,mu=0.5",
            Solid::Box(Vector3::new(0.04, 0.015, 0.01)),
        ),
        (
            "cylinder:r=20mm,h=60mm,m=50g,mu=0.4",
            Solid::Cylinder(0.02, 0.03),
        ),
    ]
}

/// The largest penetration of any hand geometry into `solid` at posture
/// `q` with the palm at `palm` in the object frame (hand-kinematics'
/// collision model, the object at the palm pose's inverse in the hand's
/// frame).
fn deepest_overlap(model: &Model, solid: &Solid, palm: &Isometry3<f64>, q: &[f64]) -> f64 {
    let mut checker = CollisionModel::new(model).unwrap();
    let object = palm.inverse();
    let pose =
        IsometryMatrix3::from_parts(object.translation, object.rotation.to_rotation_matrix());
    checker.add_object("object", solid.shape(), pose).unwrap();
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q).unwrap();
    let report = checker
        .self_collision(model, &data, &CollisionOptions::default())
        .unwrap();
    report
        .object_pairs()
        .iter()
        .map(|p| -p.separation.distance)
        .fold(f64::NEG_INFINITY, f64::max)
}

fn check_plan(model: &Model, spec: &str, solid: &Solid, plan: &GraspPlan) {
    let what = format!(
        "{} / {spec} / {:?} ε = {}",
        model.name, plan.kind, plan.epsilon
    );
    assert!(plan.force_closure && plan.epsilon > 0.0, "{what}");
    assert!(plan.contacts.len() >= 3, "{what}");
    for c in &plan.contacts {
        let off = solid.signed_distance(&c.point);
        assert!(
            off.abs() < ON_SURFACE,
            "{what}: {} off the surface by {off:e} m",
            c.link
        );
        assert!((c.normal.norm() - 1.0).abs() < 1e-9, "{what}");
        // The object is convex about its centre: an inward normal at a
        // surface point p has n · p ≤ 0.
        assert!(
            c.normal.dot(&c.point) <= 1e-9,
            "{what}: {} normal outward",
            c.link
        );
        assert!(
            c.distance >= -hand_sim::plan::PENETRATION_TOLERANCE,
            "{what}"
        );
    }
    if let Solid::Sphere(r) = solid {
        for c in &plan.contacts {
            assert!(
                (c.normal + c.point / *r).norm() < 1e-6,
                "{what}: sphere normal"
            );
        }
    }
    let overlap = deepest_overlap(model, solid, &plan.palm_pose, &plan.q);
    assert!(
        overlap < OVERLAP,
        "{what}: closed posture overlaps by {overlap:e} m"
    );
    let open = deepest_overlap(model, solid, &plan.palm_pose, &plan.open);
    assert!(open < OVERLAP, "{what}: pre-shape overlaps by {open:e} m");
    // ε is hand-control's for these contacts, about the centre of mass.
    let contacts: Vec<Contact> = plan
        .contacts
        .iter()
        .map(|c| Contact::point(c.point - plan.reference_point, c.normal))
        .collect();
    let quality = grasp_quality(&contacts, &plan.quality_options).unwrap();
    assert!(quality.force_closure, "{what}");
    assert!((quality.epsilon - plan.epsilon).abs() <= 1e-12, "{what}");
}

fn check_hand(model: &Model) {
    for (spec, solid) in objects() {
        let object: SimObject = spec.parse().unwrap();
        let plans = plan_grasps(model, &object, &PlanOptions::default()).unwrap();
        assert!(!plans.plans.is_empty() && plans.plans.len() <= 5);
        for pair in plans.plans.windows(2) {
            assert!(pair[0].epsilon >= pair[1].epsilon, "{spec}: not best first");
        }
        for plan in &plans.plans {
            check_plan(model, spec, &solid, plan);
        }
    }
}

#[test]
fn modular_hand_plans_force_closure_grasps_on_the_surface() {
    check_hand(&hand_kinematics::builtin::modular_hand().unwrap());
}

#[test]
fn seed_hand_plans_force_closure_grasps_on_the_surface() {
    check_hand(&hand_kinematics::builtin::seed_hand().unwrap());
}

#[test]
fn an_object_larger_than_the_hand_has_no_grasp_and_the_error_gives_the_best_epsilon() {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    let object: SimObject = "box:x=400mm,y=400mm,z=400mm,m=100g".parse().unwrap();
    let error = plan_grasps(&model, &object, &PlanOptions::default()).unwrap_err();
    let SimError::NoGrasp {
        best_epsilon,
        candidates,
        ..
    } = &error
    else {
        panic!("{error}");
    };
    assert_eq!(*best_epsilon, 0.0);
    assert!(*candidates > 0);
    let message = error.to_string();
    assert!(message.contains("no grasp found"), "{message}");
    assert!(message.contains("best ε = 0.000e0"), "{message}");
    assert!(message.contains("modular_hand"), "{message}");
}

#[test]
fn bad_plan_input_is_named() {
    let error = "box:x=40mm,y=-4mm,z=40mm,m=100g"
        .parse::<SimObject>()
        .unwrap_err()
        .to_string();
    assert!(error.contains("size y"), "{error}");
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    let object: SimObject = "rubber-ball".parse().unwrap();
    for (options, item) in [
        (
            {
                let mut c = PlanOptions::default();
                c.count = 0;
                c
            },
            "count",
        ),
        (
            {
                let mut c = PlanOptions::default();
                c.contact_distance = f64::NAN;
                c
            },
            "contact distance",
        ),
        (
            {
                let mut c = PlanOptions::default();
                c.edges = 2;
                c
            },
            "edges",
        ),
    ] {
        let error = plan_grasps(&model, &object, &options)
            .unwrap_err()
            .to_string();
        assert!(error.contains(item), "{error}");
    }
}
