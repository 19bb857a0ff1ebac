//! Model → URDF → Model keeps the kinematics: random D-H hand files
//! (standard and modified, revolute and prismatic rows, random base and tip
//! poses, optional couplings, unbounded joints) survive the writer and the
//! loader with the same coordinates, limits, couplings, inertias, geometry
//! and the pose of every frame to 1e-12.

use hand_kinematics::hand_file::{
    CouplingSpec, FingerSpec, JointRowSpec, PalmSpec, PoseSpec, Quantity,
};
use hand_kinematics::{forward_kinematics, Data, DhConvention, HandFile, JointKind, Model};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn n(v: f64) -> Quantity {
    Quantity::Number(v)
}

fn random_pose(rng: &mut ChaCha8Rng) -> PoseSpec {
    PoseSpec {
        xyz: [(); 3].map(|_| n(rng.random_range(-0.1..0.1))),
        rpy: [(); 3].map(|_| n(rng.random_range(-3.2..3.2))),
    }
}

/// A random hand file in SI units.
fn random_hand(rng: &mut ChaCha8Rng) -> HandFile {
    let convention = if rng.random_bool(0.5) {
        DhConvention::Standard
    } else {
        DhConvention::Modified
    };
    let fingers = (0..rng.random_range(1..=3))
        .map(|f| {
            let rows = rng.random_range(1..=4);
            let mut joints: Vec<JointRowSpec> = Vec::new();
            for k in 0..rows {
                let kind = if rng.random_bool(0.25) {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                };
                let (lower, upper) = match (kind, rng.random_range(0..4)) {
                    // Unbounded: continuous revolute, or ±f64::MAX in the URDF.
                    (_, 0) => (None, None),
                    (JointKind::Revolute, _) => (
                        Some(n(rng.random_range(-2.0..0.0))),
                        Some(n(rng.random_range(0.0..2.0))),
                    ),
                    (JointKind::Prismatic, _) => (
                        Some(n(rng.random_range(-0.05..0.0))),
                        Some(n(rng.random_range(0.0..0.05))),
                    ),
                };
                let coupling = match joints.last() {
                    Some(prev) if prev.kind == Some(kind) && rng.random_bool(0.4) => {
                        Some(CouplingSpec {
                            leader: format!("f{f}_j{k}"),
                            ratio: rng.random_range(-2.0..2.0),
                            offset: n(rng.random_range(-0.2..0.2)),
                        })
                    }
                    _ => None,
                };
                joints.push(JointRowSpec {
                    name: Some(format!("f{f}_j{}", k + 1)),
                    kind: Some(kind),
                    theta_offset: n(rng.random_range(-3.2..3.2)),
                    d: n(rng.random_range(-0.05..0.05)),
                    a: n(rng.random_range(-0.05..0.05)),
                    alpha: n(rng.random_range(-3.2..3.2)),
                    lower,
                    upper,
                    velocity: rng.random_bool(0.5).then(|| rng.random_range(0.1..10.0)),
                    effort: rng.random_bool(0.5).then(|| rng.random_range(0.1..10.0)),
                    mass: rng
                        .random_bool(0.7)
                        .then(|| n(rng.random_range(0.001..0.1))),
                    damping: rng.random_bool(0.5).then(|| rng.random_range(0.0..0.1)),
                    friction: rng.random_bool(0.5).then(|| rng.random_range(0.0..0.1)),
                    coupling,
                    ..JointRowSpec::default()
                });
            }
            {
                let mut finger = FingerSpec::default();
                finger.name = format!("finger{f}");
                finger.origin = random_pose(rng);
                finger.tip = random_pose(rng);
                finger.link_radius = n(if rng.random_bool(0.8) { 0.007 } else { 0.0 });
                finger.base = None;
                finger.joints = joints;
                finger
            }
        })
        .collect();
    HandFile {
        name: "random_hand".into(),
        description: None,
        convention,
        length_unit: "m".into(),
        angle_unit: "rad".into(),
        mass_unit: Some("kg".into()),
        palm: PalmSpec {
            name: None,
            size: rng.random_bool(0.5).then(|| [n(0.08), n(0.085), n(0.02)]),
            center: [n(0.0), n(0.0), n(-0.012)],
            mass: rng.random_bool(0.5).then(|| n(0.3)),
        },
        fingers,
    }
}

fn round_trip(seed: u64) -> Result<(), TestCaseError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let model = random_hand(&mut rng).to_model().unwrap();
    let urdf = model.to_urdf_string().unwrap();
    let back = Model::from_urdf_str(&urdf, None, "round trip").unwrap();
    prop_assert_eq!((back.nj(), back.nq()), (model.nj(), model.nq()));
    for (a, b) in model.coordinates().iter().zip(back.coordinates()) {
        prop_assert_eq!(&a.name, &b.name);
        prop_assert_eq!(a.limits, b.limits);
    }
    for (a, b) in model.joints().iter().zip(back.joints()) {
        prop_assert_eq!(&a.name, &b.name);
        prop_assert_eq!(a.parent, b.parent);
        prop_assert_eq!(a.kind, b.kind);
        prop_assert_eq!(a.limits, b.limits);
        prop_assert_eq!(a.dynamics, b.dynamics);
        prop_assert_eq!(a.coupling.coordinate, b.coupling.coordinate);
        prop_assert!((a.coupling.ratio - b.coupling.ratio).abs() <= 1e-15);
        prop_assert!((a.coupling.offset - b.coupling.offset).abs() <= 1e-15);
        prop_assert_eq!(a.inertia.mass, b.inertia.mass);
        prop_assert!((a.inertia.com - b.inertia.com).amax() <= 1e-15);
        prop_assert!((a.inertia.inertia - b.inertia.inertia).amax() <= 1e-18);
    }
    prop_assert_eq!(back.base_inertia().mass, model.base_inertia().mass);
    prop_assert_eq!(back.geometries().len(), model.geometries().len());
    for (a, b) in model.geometries().iter().zip(back.geometries()) {
        prop_assert_eq!(&a.name, &b.name);
        prop_assert_eq!(a.parent, b.parent);
        prop_assert!(a.placement.translation.vector == b.placement.translation.vector);
        prop_assert!(
            (a.placement.rotation.matrix() - b.placement.rotation.matrix()).amax() <= 1e-14
        );
    }
    let names: Vec<&str> = model.fingers().iter().map(|f| f.name.as_str()).collect();
    let back_names: Vec<&str> = back.fingers().iter().map(|f| f.name.as_str()).collect();
    prop_assert_eq!(names, back_names);
    let (mut da, mut db) = (Data::new(&model), Data::new(&back));
    for _ in 0..4 {
        let q = model.random_configuration(&mut rng);
        forward_kinematics(&model, &mut da, q.as_slice()).unwrap();
        forward_kinematics(&back, &mut db, q.as_slice()).unwrap();
        for (frame, pose) in model.frames().iter().zip(&da.frame_poses) {
            let other = db.frame_poses[back.frame_index(&frame.name).unwrap()];
            let err = (pose.to_homogeneous() - other.to_homogeneous()).amax();
            prop_assert!(err <= 1e-12, "frame {} differs by {}", frame.name, err);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn dh_hands_survive_urdf_round_trip(seed in any::<u64>()) {
        round_trip(seed)?;
    }
}

#[test]
fn every_builtin_model_survives_urdf_round_trip() {
    for (name, _) in hand_kinematics::builtin::BUILTIN_MODELS {
        let model = hand_kinematics::builtin::by_name(name).unwrap();
        let back = Model::from_urdf_str(&model.to_urdf_string().unwrap(), None, name).unwrap();
        assert_eq!((back.nj(), back.nq()), (model.nj(), model.nq()), "{name}");
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (mut da, mut db) = (Data::new(&model), Data::new(&back));
        let q = model.random_configuration(&mut rng);
        forward_kinematics(&model, &mut da, q.as_slice()).unwrap();
        forward_kinematics(&back, &mut db, q.as_slice()).unwrap();
        for (frame, pose) in model.frames().iter().zip(&da.frame_poses) {
            let other = db.frame_poses[back.frame_index(&frame.name).unwrap()];
            assert!((pose.to_homogeneous() - other.to_homogeneous()).amax() <= 1e-12);
        }
    }
}

/// The real hands, with their OBJ fingertip hulls and merged fixed links,
/// written by `write_urdf` (URDF + hull meshes) and read back.
#[test]
fn real_hands_survive_write_urdf_with_their_meshes() {
    let shared = dexhand_tests::shared_path("models").unwrap_or_else(|e| panic!("{e}"));
    for (k, file) in [
        "allegro_hand/allegro_hand_right.urdf",
        "leap_hand/leap_hand_right.urdf",
    ]
    .iter()
    .enumerate()
    {
        let model = Model::from_urdf_file(&shared.join(file)).unwrap();
        let dir =
            std::env::temp_dir().join(format!("dexhand_write_urdf_{}_{k}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("hand.urdf");
        model.write_urdf(&path).unwrap();
        let back = Model::from_urdf_file(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!((back.nj(), back.nq()), (16, 16), "{file}");
        assert_eq!(back.geometries().len(), model.geometries().len(), "{file}");
        for (a, b) in model.geometries().iter().zip(back.geometries()) {
            assert_eq!(a.shape, b.shape, "{file}: {}", a.name);
        }
        for (a, b) in model.joints().iter().zip(back.joints()) {
            assert_eq!((&a.name, a.limits), (&b.name, b.limits), "{file}");
            assert!(
                (a.inertia.inertia - b.inertia.inertia).amax() <= 1e-20,
                "{file}"
            );
        }
        let tips = |m: &Model| -> Vec<String> {
            m.fingers()
                .iter()
                .map(|f| m.frames()[f.tip_frame].name.clone())
                .collect()
        };
        assert_eq!(tips(&model), tips(&back), "{file}");
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (mut da, mut db) = (Data::new(&model), Data::new(&back));
        for _ in 0..4 {
            let q = model.random_configuration(&mut rng);
            forward_kinematics(&model, &mut da, q.as_slice()).unwrap();
            forward_kinematics(&back, &mut db, q.as_slice()).unwrap();
            for (frame, pose) in model.frames().iter().zip(&da.frame_poses) {
                let other = db.frame_poses[back.frame_index(&frame.name).unwrap()];
                assert!((pose.to_homogeneous() - other.to_homogeneous()).amax() <= 1e-12);
            }
        }
    }
}

/// A leaf link moved directly by its joint is both the body and the
/// fingertip frame; it is written once and read back as the same finger.
#[test]
fn a_tip_link_without_fixed_joint_round_trips() {
    let xml = r#"<robot name="r"><link name="palm"/><link name="tip"/>
        <joint name="j" type="prismatic"><parent link="palm"/><child link="tip"/>
        <origin xyz="0 0 0.05" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/>
        <limit lower="-0.01" upper="0.02" effort="2" velocity="3"/></joint></robot>"#;
    let model = Model::from_urdf_str(xml, None, "inline").unwrap();
    let back = Model::from_urdf_str(&model.to_urdf_string().unwrap(), None, "again").unwrap();
    assert_eq!(back.frames(), model.frames());
    assert_eq!(back.fingers(), model.fingers());
    assert_eq!(back.joints()[0].limits, model.joints()[0].limits);
    assert_eq!(back.joints()[0].kind, JointKind::Prismatic);
}
