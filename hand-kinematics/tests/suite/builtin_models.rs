//! The built-in models have the geometry their source papers state.

use approx::assert_relative_eq;
use hand_kinematics::dh_chain_transform;
use hand_kinematics::{builtin, forward_kinematics, Data, Model};
use nalgebra::Vector3;

fn tip_at(model: &Model, finger: usize, q: &[f64]) -> hand_kinematics::Pose {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q).unwrap();
    data.frame_poses[model.fingers()[finger].tip_frame]
}

#[test]
fn seed_finger_matches_the_dh_product_of_papers_001() {
    let model = builtin::seed_finger().unwrap();
    assert_eq!((model.nj(), model.nq()), (4, 4));
    let rows = builtin::hand_file("seed_finger")
        .unwrap()
        .dh_rows(0)
        .unwrap();
    // Table of papers/001 in SI units.
    let expected = [
        (0.010, 0.0, 90f64),
        (0.0, 0.030, 0.0),
        (0.0, 0.025, 0.0),
        (0.005, 0.0, -90.0),
    ];
    for (row, (d, a, alpha)) in rows.iter().zip(expected) {
        assert_relative_eq!(row.d, d, epsilon = 1e-15);
        assert_relative_eq!(row.a, a, epsilon = 1e-15);
        assert_relative_eq!(row.alpha, alpha.to_radians(), epsilon = 1e-15);
    }
    // Straight finger: tip at (a2 + a3, −d4, d1).
    let tip = tip_at(&model, 0, &[0.0; 4]);
    assert_relative_eq!(
        tip.translation.vector,
        Vector3::new(0.055, -0.005, 0.010),
        epsilon = 1e-15
    );
    for q in [
        [0.1, 0.2, 0.3, 0.4],
        [-0.3, 1.2, 0.7, 1.5],
        [0.2, 0.0, 1.5, 0.2],
    ] {
        let reference = dh_chain_transform(hand_kinematics::DhConvention::Standard, &rows, &q);
        let tip = tip_at(&model, 0, &q);
        assert_relative_eq!(
            tip.to_homogeneous(),
            reference.to_homogeneous(),
            epsilon = 1e-14
        );
    }
}

#[test]
fn coupled_seed_finger_follows_theta4_equals_k_theta3() {
    let model = builtin::seed_finger_coupled().unwrap();
    assert_eq!((model.nj(), model.nq()), (4, 3));
    let free = builtin::seed_finger().unwrap();
    let q = [0.1, 0.5, 0.9];
    let coupled = tip_at(&model, 0, &q);
    let reference = tip_at(&free, 0, &[0.1, 0.5, 0.9, 0.9 * 2.0 / 3.0]);
    assert_relative_eq!(
        coupled.to_homogeneous(),
        reference.to_homogeneous(),
        epsilon = 1e-14
    );
}

fn finger_index(model: &Model, name: &str) -> usize {
    model.fingers().iter().position(|f| f.name == name).unwrap()
}

/// World axis of joint `j` at posture `q`.
fn joint_axis(model: &Model, q: &[f64], j: usize) -> Vector3<f64> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q).unwrap();
    data.joint_axes[j]
}

/// Distances between consecutive joint origins of a finger, then to its tip.
fn link_lengths(model: &Model, finger: usize) -> Vec<f64> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, model.neutral().as_slice()).unwrap();
    let f = &model.fingers()[finger];
    let mut points: Vec<Vector3<f64>> = f
        .joints
        .iter()
        .map(|&j| data.body_poses[j].translation.vector)
        .collect();
    points.push(data.frame_poses[f.tip_frame].translation.vector);
    points.windows(2).map(|w| (w[1] - w[0]).norm()).collect()
}

#[test]
fn seed_hand_has_five_seed_fingers_and_an_opposable_thumb() {
    let model = builtin::seed_hand().unwrap();
    assert_eq!((model.nj(), model.nq(), model.fingers().len()), (20, 20, 5));
    let names: Vec<&str> = model.fingers().iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["thumb", "index", "middle", "ring", "little"]);
    for f in 0..5 {
        let lengths = link_lengths(&model, f);
        // Joint origins 10, 30, 25 mm apart; the tip 5 mm off joint 4 (along its axis).
        for (l, e) in lengths.iter().zip([0.010, 0.030, 0.025, 0.005]) {
            assert_relative_eq!(*l, e, epsilon = 1e-12);
        }
    }
    // The thumb's abduction axis (joint 1) is not parallel to the palm normal,
    // and its flexion (joint 2) moves the tip across the palm (towards −y) and
    // into it (+z): the composite opposition motion.
    let thumb = finger_index(&model, "thumb");
    let q0 = model.neutral();
    let j1 = model.fingers()[thumb].joints[0];
    let axis = joint_axis(&model, q0.as_slice(), j1);
    assert!(
        axis.dot(&Vector3::z()).abs() < 0.9,
        "thumb abduction axis {axis}"
    );
    let mut flexed = q0.clone();
    flexed[model.fingers()[thumb].coordinates[1]] = 1.2;
    let open = tip_at(&model, thumb, q0.as_slice()).translation.vector;
    let closed = tip_at(&model, thumb, flexed.as_slice()).translation.vector;
    assert!(
        closed.y < open.y - 0.01 && closed.z > open.z + 0.01,
        "open {open}, closed {closed}"
    );
}

#[test]
fn biomimetic_hand_follows_papers_002() {
    let model = builtin::biomimetic_hand().unwrap();
    assert_eq!((model.nj(), model.nq(), model.fingers().len()), (16, 6, 5));
    for finger in ["index", "middle", "ring", "little"] {
        let f = finger_index(&model, finger);
        // One actuator per finger: three joints, one coordinate.
        assert_eq!(model.fingers()[f].joints.len(), 3);
        assert_eq!(model.fingers()[f].coordinates.len(), 1);
        let l = link_lengths(&model, f);
        // distal : middle : proximal = 1 : 1.35 : 2
        assert_relative_eq!(l[1] / l[2], 1.35, epsilon = 1e-3);
        assert_relative_eq!(l[0] / l[2], 2.0, epsilon = 1e-3);
    }
    let thumb = finger_index(&model, "thumb");
    assert_eq!(
        model.fingers()[thumb].coordinates.len(),
        2,
        "thumb: flexion and abduction"
    );
    // Flexion planes: ring/little tilted 5° to index/middle.
    let q = model.neutral();
    let plane_normal = |finger: &str| {
        joint_axis(
            &model,
            q.as_slice(),
            model.fingers()[finger_index(&model, finger)].joints[0],
        )
    };
    let angle = |a: &str, b: &str| plane_normal(a).angle(&plane_normal(b)).to_degrees();
    assert_relative_eq!(angle("index", "middle"), 0.0, epsilon = 1e-9);
    assert_relative_eq!(angle("ring", "little"), 0.0, epsilon = 1e-9);
    assert_relative_eq!(angle("index", "ring"), 5.0, epsilon = 1e-9);
    // The linkage couples PIP = MCP and DIP = 0.8 PIP.
    let index = &model.fingers()[finger_index(&model, "index")];
    let ratios: Vec<f64> = index
        .joints
        .iter()
        .map(|&j| model.joints()[j].coupling.ratio)
        .collect();
    assert_eq!(ratios, [1.0, 1.0, 0.8]);
}

#[test]
fn modular_hand_follows_table_1_of_papers_003() {
    let model = builtin::modular_hand().unwrap();
    assert_eq!((model.nj(), model.nq(), model.fingers().len()), (11, 11, 5));
    assert!(!model.has_couplings(), "direct drive: one motor per joint");
    let palm = model
        .geometries()
        .iter()
        .find(|g| g.parent.is_none())
        .unwrap();
    match &palm.shape {
        hand_kinematics::Shape::Cuboid { half_extents } => {
            assert_relative_eq!(
                *half_extents * 2.0,
                Vector3::new(0.095, 0.086, 0.024),
                epsilon = 1e-15
            )
        }
        other => panic!("palm shape {other:?}"),
    }
    for finger in ["index", "middle", "ring", "little"] {
        let f = finger_index(&model, finger);
        let l = link_lengths(&model, f);
        assert_relative_eq!(l[0], 0.032, epsilon = 1e-12);
        assert_relative_eq!(l[1], 0.044, epsilon = 1e-12);
        for &j in &model.fingers()[f].joints {
            let lim = model.joints()[j].limits;
            assert_relative_eq!(lim.lower, -90f64.to_radians(), epsilon = 1e-12);
            assert_relative_eq!(lim.upper, 90f64.to_radians(), epsilon = 1e-12);
        }
        // The finger base (40 × 16 × 14 mm) is fixed to the palm's distal
        // edge (x = 47.5 mm): a box on the palm body up to the first joint.
        let base = model
            .geometries()
            .iter()
            .find(|g| g.name == format!("{finger}_base"))
            .unwrap();
        assert!(base.parent.is_none());
        match &base.shape {
            hand_kinematics::Shape::Cuboid { half_extents } => assert_relative_eq!(
                *half_extents * 2.0,
                Vector3::new(0.040, 0.016, 0.014),
                epsilon = 1e-15
            ),
            other => panic!("{finger} base shape {other:?}"),
        }
        assert_relative_eq!(
            base.placement.translation.vector.x,
            0.0475 + 0.020,
            epsilon = 1e-12
        );
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &[0.0; 11]).unwrap();
        let first = model.fingers()[f].joints[0];
        assert_relative_eq!(
            data.body_poses[first].translation.x,
            0.0475 + 0.040,
            epsilon = 1e-12
        );
    }
    let thumb = &model.fingers()[finger_index(&model, "thumb")];
    assert_eq!(thumb.coordinates.len(), 3);
    let swing = model.joints()[thumb.joints[0]].limits;
    assert_relative_eq!(swing.upper, 125f64.to_radians(), epsilon = 1e-12);
    assert_relative_eq!(swing.lower, -125f64.to_radians(), epsilon = 1e-12);
    let l = link_lengths(&model, finger_index(&model, "thumb"));
    assert_relative_eq!(l[0], 0.033, epsilon = 1e-12);
    // Swinging by 180° would mirror the thumb to the other face of the palm:
    // at ±90° it stands on either side (bilateral grasping).
    let mut q = [0.0; 11];
    q[thumb.coordinates[0]] = 90f64.to_radians();
    let up = tip_at(&model, finger_index(&model, "thumb"), &q)
        .translation
        .vector;
    q[thumb.coordinates[0]] = -90f64.to_radians();
    let down = tip_at(&model, finger_index(&model, "thumb"), &q)
        .translation
        .vector;
    assert!(
        up.z * down.z < 0.0 && up.z.abs() > 0.05,
        "up {up}, down {down}"
    );
}

#[test]
fn models_survive_a_json_round_trip_with_infinite_bounds() {
    // JSON has no infinity: unbounded limits are written as null and read back.
    for (name, _) in builtin::BUILTIN_MODELS {
        let model = builtin::by_name(name).unwrap();
        assert!(model.joints()[0].limits.effort.is_infinite());
        let text = serde_json::to_string(&model).unwrap();
        assert!(text.contains("\"effort\":null"), "{name}");
        let back: Model = serde_json::from_str(&text).unwrap();
        assert_eq!(back, model, "{name}");
    }
    let mut limits = hand_kinematics::JointLimits::unbounded();
    limits.velocity = 2.0;
    let text = serde_json::to_string(&limits).unwrap();
    assert_eq!(
        text,
        r#"{"lower":null,"upper":null,"velocity":2.0,"effort":null}"#
    );
    let back: hand_kinematics::JointLimits = serde_json::from_str(&text).unwrap();
    assert_eq!(
        (back.lower, back.upper, back.velocity),
        (f64::NEG_INFINITY, f64::INFINITY, 2.0)
    );
}

#[test]
fn a_finger_base_without_a_positive_size_is_an_error_naming_it() {
    let text = include_str!("../../models/modular_hand.toml").replacen(
        "base = { size = [40, 16, 14]",
        "base = { size = [40, 0, 14]",
        1,
    );
    let err = hand_kinematics::HandFile::from_toml_str(&text, "test")
        .unwrap()
        .to_model()
        .unwrap_err();
    assert!(
        err.to_string().contains("finger `index` base size[1]"),
        "{err}"
    );
}
