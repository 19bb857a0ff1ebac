//! `pinch_posture`: the thumb and index tips of `seed_hand` driven to
//! r_thumb + r_index + clearance apart (the radii read from the tip
//! links' geometry), the gap checked by forward kinematics of the returned
//! posture, the other fingers left where they were.

use hand_kinematics::{
    builtin, forward_kinematics, pinch_posture, Data, KinematicsError, Model, Shape,
};

/// Every flexion coordinate at 45° (the abductions at 0), within limits.
fn half_closed(model: &Model) -> Vec<f64> {
    let mut q = model.neutral().as_slice().to_vec();
    for finger in model.fingers() {
        for &c in &finger.coordinates[1..] {
            q[c] = model.coordinates()[c].limits.clamp(45f64.to_radians());
        }
    }
    q
}

fn radius_at(model: &Model, finger: &str) -> f64 {
    let frame = model
        .fingers()
        .iter()
        .find(|f| f.name == finger)
        .unwrap()
        .tip_frame;
    let body = model.frames()[frame].parent;
    let mut radius = 0.0;
    for g in model.geometries().iter().filter(|g| g.parent == body) {
        if let Shape::Capsule { radius: r, .. } | Shape::Sphere { radius: r } = g.shape {
            radius = f64::max(radius, r);
        }
    }
    radius
}

fn tip_gap(model: &Model, q: &[f64]) -> f64 {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q).unwrap();
    let tip = |name: &str| {
        let f = model.fingers().iter().find(|f| f.name == name).unwrap();
        data.frame_poses[f.tip_frame].translation.vector
    };
    (tip("thumb") - tip("index")).norm()
}

#[test]
fn thumb_and_index_tips_end_their_radii_and_the_clearance_apart() {
    let model = builtin::seed_hand().unwrap();
    let start = half_closed(&model);
    let clearance = 1e-3;
    let pinch = pinch_posture(&model, &start, ("thumb", "index"), clearance).unwrap();
    let wanted = radius_at(&model, "thumb") + radius_at(&model, "index") + clearance;
    assert!(wanted > clearance);
    assert!((pinch.wanted - wanted).abs() < 1e-15);
    let gap = tip_gap(&model, &pinch.q);
    assert!((pinch.gap - gap).abs() < 1e-12, "{} vs {gap}", pinch.gap);
    let start_gap = tip_gap(&model, &start);
    assert!((start_gap - wanted).abs() > 10e-3, "{start_gap}");
    assert!((gap - wanted).abs() < 0.1e-3, "gap {gap}, wanted {wanted}");
    assert!(pinch.rounds >= 1 && pinch.iterations >= pinch.rounds);
    // Fingers other than thumb and index keep their posture.
    for finger in model.fingers() {
        if finger.name != "thumb" && finger.name != "index" {
            for &c in &finger.coordinates {
                assert_eq!(pinch.q[c], start[c], "{}", finger.name);
            }
        }
    }
}

#[test]
fn an_unknown_finger_is_an_error_naming_it() {
    let model = builtin::seed_hand().unwrap();
    let start = half_closed(&model);
    let e = pinch_posture(&model, &start, ("thumb", "pinky"), 1e-3).unwrap_err();
    assert!(matches!(e, KinematicsError::Input(_)), "{e}");
    assert!(e.to_string().contains("pinky"), "{e}");
}
