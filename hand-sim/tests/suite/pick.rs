//! The pick protocol: the frame that moves with the palm against closed
//! forms (an object resting on the table stays where it is in the world
//! and the table carries m g however the palm accelerates, the
//! equivalence of a translating frame with gravity g − d̈), plans that keep
//! the hand above the table (hand-kinematics' collision model as the
//! independent check), the seed and modular hands picking the ball off
//! the table and holding it through the lift and the pushes, and bad input
//! named.

use hand_kinematics::{forward_kinematics, CollisionModel, CollisionOptions, Data, Model, Shape};
use hand_sim::grasp::{GraspConfig, TrialPhase};
use hand_sim::palm_path::PalmPath;
use hand_sim::pick::{jittered, plan_pick, rest_pose, run_pick, PickProtocol};
use hand_sim::pick_scene::PickScene;
use hand_sim::plan::PlanOptions;
use hand_sim::{GraspTrial, SimObject};
use nalgebra::{Isometry3, IsometryMatrix3, Vector3};

const G: f64 = 9.81;

#[test]
fn an_object_on_the_table_stays_put_in_the_world_while_the_palm_moves() {
    // The palm 25 cm above a box on the table, far from it: it approaches
    // 4 cm sideways and down, closes on nothing and lifts 10 cm.
    let hand = hand_kinematics::builtin::seed_hand().unwrap();
    let object: SimObject = "box:x=40mm,y=40mm,z=30mm,m=200g,mu=0.6".parse().unwrap();
    let placement = hand_sim::grasp::GraspPlacement::new(&hand, &object).unwrap();
    let config = GraspConfig::default();
    let protocol = PickProtocol::default();
    let retreat = Vector3::new(0.03, 0.0, 0.027);
    let path = PalmPath::new(
        &retreat,
        protocol.settle_duration,
        protocol.approach_duration,
        &Vector3::new(0.0, 0.0, 0.1),
        protocol.close_start() + config.close_duration,
        protocol.lift_duration,
    )
    .unwrap();
    let scene = PickScene {
        palm: Isometry3::translation(0.0, 0.0, 0.25),
        object: rest_pose(&object),
        path,
    };
    let mut trial = GraspTrial::picking(
        &hand,
        &object,
        &placement,
        &scene,
        &config,
        protocol.close_start(),
    )
    .unwrap();
    let settled = (protocol.settle_duration / config.dt).round() as usize;
    let mut start = scene.object.translation.vector;
    let steps = ((protocol.close_start() + config.close_duration + protocol.lift_duration + 0.2)
        / config.dt)
        .round() as usize;
    let (mut drift, mut force_error) = (0.0_f64, 0.0_f64);
    let weight = object.mass() * G;
    for k in 0..steps {
        trial.step(&Vector3::zeros()).unwrap();
        // World position, from the pose it has settled into on the table
        // (rapier's contact allows a fraction of a millimetre of sinking).
        let world = trial.object_pose().translation.vector + trial.palm_offset();
        if k + 1 == settled {
            eprintln!("settled {:.2e} m below its start", start.z - world.z);
            start = world;
        }
        if k >= settled {
            drift = drift.max((world - start).norm());
        }
        if k > 100 {
            let table = trial.world().table_force(trial.object());
            force_error = force_error.max((table - Vector3::new(0.0, 0.0, weight)).norm());
        }
    }
    eprintln!(
        "world drift {:.2e} m; table force error {:.2e} N (m g = {weight:.3} N)",
        drift, force_error
    );
    assert!((trial.palm_offset() - Vector3::new(0.0, 0.0, 0.1)).norm() < 1e-12);
    // Within 0.3 mm while the palm travels 15 cm (measured: 0.15 mm).
    assert!(drift < 3e-4, "the resting box moved {drift} m in the world");
    assert!(
        force_error < 0.01 * weight,
        "the table carried m g within {force_error} N"
    );
}

/// The least distance from the hand's geometries at posture `q` (palm at
/// `palm`, world) to the table top z = 0 (hand-kinematics' collision model).
fn table_gap(model: &Model, palm: &Isometry3<f64>, q: &[f64]) -> f64 {
    let mut checker = CollisionModel::new(model).unwrap();
    // The table slab below z = 0, in the palm frame.
    let table = palm.inverse() * Isometry3::translation(0.0, 0.0, -0.05);
    let pose = IsometryMatrix3::from_parts(table.translation, table.rotation.to_rotation_matrix());
    let slab = Shape::Cuboid {
        half_extents: Vector3::new(1.0, 1.0, 0.05),
    };
    checker.add_object("table", slab, pose).unwrap();
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q).unwrap();
    let report = checker
        .self_collision(model, &data, &CollisionOptions::default())
        .unwrap();
    report
        .object_pairs()
        .iter()
        .map(|p| p.separation.distance)
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_seed_and_modular_hands_pick_the_ball_off_the_table() {
    let protocol = PickProtocol::default();
    let config = GraspConfig::default();
    let hands = [
        hand_kinematics::builtin::seed_hand().unwrap(),
        hand_kinematics::builtin::modular_hand().unwrap(),
    ];
    for hand in &hands {
        let name = format!("{} / rubber-ball", hand.name);
        let object = hand_sim::builtin_objects::by_name("rubber-ball").unwrap();
        let pick = plan_pick(hand, &object, &PlanOptions::default(), &protocol, &config).unwrap();
        let plan = &pick.plan;
        // Ranked by the weight it resists: s ≥ ε, s > 0.
        let s = plan.load_resistance.unwrap();
        assert!(plan.force_closure && s >= plan.epsilon && s > 0.0, "{name}");
        // The hand stays above the table, closed and open at the planned
        // pose (the collision model's own tolerance aside).
        let palm = pick.scene.palm;
        for (what, q) in [("closed", &plan.q), ("open", &plan.open)] {
            let gap = table_gap(hand, &palm, q);
            assert!(
                gap > protocol.clearance - 1e-4,
                "{name}: the {what} hand is {gap} m above the table"
            );
        }
        let outcome = run_pick(hand, &object, &pick, &config, &protocol).unwrap();
        eprintln!(
            "{name}: held {} displacement {:.2} mm rotation {:.1}° s = {s:.3}",
            outcome.held,
            outcome.displacement * 1e3,
            outcome.rotation_deg
        );
        assert!(outcome.held, "{name}: {:?}", outcome.failed_push);
        // It came up with the hand: at the end of the hold it is the lift
        // higher in the world, and the table no longer carries it.
        let start = &outcome.samples[0];
        let held = outcome
            .samples
            .iter()
            .rfind(|s| s.phase == TrialPhase::Hold)
            .unwrap();
        let rise = held.object_position[2] + held.palm_offset[2]
            - start.object_position[2]
            - start.palm_offset[2];
        assert!(
            (rise - protocol.lift_height).abs() < 0.02,
            "{name}: rose {rise} m"
        );
        assert!(outcome.max_penetration < hand_sim::grasp::MAX_PENETRATION);
    }
}

#[test]
fn bad_picks_are_named() {
    let hand = hand_kinematics::builtin::seed_hand().unwrap();
    let ball = hand_sim::builtin_objects::by_name("rubber-ball").unwrap();
    let config = GraspConfig::default();
    let bad = PickProtocol {
        lift_duration: -1.0,
        ..PickProtocol::default()
    };
    let err = plan_pick(&hand, &ball, &PlanOptions::default(), &bad, &config).unwrap_err();
    assert!(err.to_string().contains("lift duration"), "{err}");
    // The object moved into the palm: the start is refused, naming a link.
    let protocol = PickProtocol::default();
    let pick = plan_pick(&hand, &ball, &PlanOptions::default(), &protocol, &config).unwrap();
    let [retreat, _, _] = pick.scene.path.sample(0.0).unwrap();
    let into_palm = pick.scene.palm.translation.vector - pick.scene.object.translation.vector;
    let overlapping = jittered(&pick, &(into_palm + retreat), 0.0);
    let err = run_pick(&hand, &ball, &overlapping, &config, &protocol).unwrap_err();
    assert!(err.to_string().contains("interpenetrates link"), "{err}");
    // A table-top object too big to hold: no grasp, with the best ε.
    let crate_box: SimObject = "box:x=400mm,y=400mm,z=300mm,m=1kg".parse().unwrap();
    let err = plan_pick(
        &hand,
        &crate_box,
        &PlanOptions::default(),
        &protocol,
        &config,
    )
    .unwrap_err();
    assert!(err.to_string().contains("best ε"), "{err}");
}
