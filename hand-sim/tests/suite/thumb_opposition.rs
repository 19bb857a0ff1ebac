//! An opposing thumb closes towards the fingers: the modular hand's thumb
//! (a swing about the palm's distal axis, then two phalanges whose axes
//! the swing turns) against its closed-form D-H geometry, its closing
//! limits in the protocol's placement, and planned grasps of the metal tool
//! that press it from both ends, the thumb against the fingers; the
//! distal direction of a hand whose palm frame sits at the finger bases.

use approx::assert_relative_eq;
use hand_kinematics::{builtin, forward_kinematics, Data, Model};
use hand_sim::builtin_objects;
use hand_sim::grasp::GraspPlacement;
use hand_sim::plan::{plan_grasps, PlanOptions};
use nalgebra::Vector3;

fn coordinate(model: &Model, name: &str) -> usize {
    model
        .coordinates()
        .iter()
        .position(|c| c.name == name)
        .unwrap()
}

fn finger(model: &Model, name: &str) -> usize {
    model.fingers().iter().position(|f| f.name == name).unwrap()
}

/// The modular thumb's tip (palm frame, m) by hand: base b = (−20, 43, 0)
/// mm, the swing θ about x turns the 33 mm swing link to u = (0, cos θ,
/// sin θ); the proximal (32 mm) and composite (44 mm) phalanges then turn
/// in the plane of x and u: p = b + 33 u + 32 (cos φ₁ u + sin φ₁ x)
/// + 44 (cos(φ₁+φ₂) u + sin(φ₁+φ₂) x).
fn thumb_tip(swing: f64, proximal: f64, composite: f64) -> Vector3<f64> {
    let u = Vector3::new(0.0, swing.cos(), swing.sin());
    let x = Vector3::x();
    let along = |length: f64, angle: f64| length * (angle.cos() * u + angle.sin() * x);
    Vector3::new(-0.020, 0.043, 0.0)
        + 0.033 * u
        + along(0.032, proximal)
        + along(0.044, proximal + composite)
}

#[test]
fn the_modular_hand_s_thumb_closes_its_phalanges_towards_the_fingers() {
    let model = builtin::modular_hand().unwrap();
    let ball = builtin_objects::by_name("rubber-ball").unwrap();
    let placement = GraspPlacement::new(&model, &ball).unwrap();
    assert_relative_eq!(placement.normal, Vector3::z(), epsilon = 1e-12);
    assert_relative_eq!(placement.distal, Vector3::x(), epsilon = 1e-12);
    let (swing, proximal, composite) = (
        coordinate(&model, "thumb_swing"),
        coordinate(&model, "thumb_proximal"),
        coordinate(&model, "thumb_composite"),
    );
    // The swing lifts the tip off the palm plane (+n), the phalanges move
    // it along +d at the open posture: all three close at their upper limits.
    for (c, limit) in [(swing, 125.0), (proximal, 90.0), (composite, 90.0)] {
        assert!(
            placement.flexion[c],
            "{} is flexion",
            model.coordinates()[c].name
        );
        assert_relative_eq!(placement.closed[c], f64::to_radians(limit), epsilon = 1e-12);
    }
    let thumb = finger(&model, "thumb");
    let index_hinge = Vector3::new(0.0875, 0.03225, 0.0);
    let mut data = Data::new(&model);
    let mut q = vec![0.0; model.nq()];
    let mut last_gap = f64::INFINITY;
    // With the swing closed, closing the phalanges (0 → 60°, beyond which
    // the tip curls back under its own proximal phalanx) brings the thumb's
    // tip towards the index finger's hinge, as the closed form has it.
    for step in 0..=4 {
        let phi = step as f64 * 15f64.to_radians();
        q[swing] = placement.closed[swing];
        q[proximal] = phi;
        q[composite] = phi;
        forward_kinematics(&model, &mut data, &q).unwrap();
        let tip = data.frame_poses[model.fingers()[thumb].tip_frame]
            .translation
            .vector;
        assert_relative_eq!(
            tip,
            thumb_tip(placement.closed[swing], phi, phi),
            epsilon = 1e-12
        );
        let gap = (tip - index_hinge).norm();
        assert!(gap < last_gap, "at φ = {phi}: {gap} m after {last_gap} m");
        last_gap = gap;
    }
}

#[test]
fn the_modular_hand_s_planned_metal_tool_grasp_presses_thumb_against_fingers() {
    let model = builtin::modular_hand().unwrap();
    let tool = builtin_objects::by_name("metal-tool").unwrap();
    let plans = plan_grasps(&model, &tool, &PlanOptions::default()).unwrap();
    let best = &plans.plans[0];
    assert!(best.fingers_in_contact.iter().any(|f| f == "thumb"));
    // Each contact's inward normal (the way the link pushes the object) in
    // the palm frame, along the distal direction x.
    let along_distal = |finger: &str| -> Vec<f64> {
        best.contacts
            .iter()
            .filter(|c| c.finger.as_deref() == Some(finger))
            .map(|c| (best.palm_pose.rotation.inverse() * c.normal).x)
            .collect()
    };
    let thumb = along_distal("thumb");
    let fingers: Vec<f64> = ["index", "middle", "ring", "little"]
        .iter()
        .flat_map(|f| along_distal(f))
        .collect();
    assert!(thumb.iter().any(|&d| d > 0.1), "thumb pushes {thumb:?}");
    assert!(
        fingers.iter().any(|&d| d < -0.1),
        "fingers push {fingers:?}"
    );
}

#[test]
fn allegro_s_distal_direction_is_the_way_its_fingers_point() {
    let source = dexhand_tests::model_source("allegro_hand/allegro_hand_right.urdf").unwrap();
    let model = builtin::load(&source).unwrap();
    let ball = builtin_objects::by_name("rubber-ball").unwrap();
    let placement = GraspPlacement::new(&model, &ball).unwrap();
    // Allegro's palm frame lies at its finger bases, the palm normal is
    // +x and the fingers stand along +z (the URDF's joint origins).
    assert_relative_eq!(placement.normal, Vector3::x(), epsilon = 1e-12);
    assert!(placement.distal.z > 0.99, "distal {:?}", placement.distal);
}
