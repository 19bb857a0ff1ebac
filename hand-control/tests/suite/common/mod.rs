//! Models and helpers shared by the control tests.
#![allow(dead_code)]

use hand_kinematics::hand_file::{FingerSpec, JointRowSpec, PoseSpec, Quantity};
use hand_kinematics::{builtin, DhConvention, HandFile, JointKind, Model};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A built-in model, or a real hand from `shared/models` beside the checkout.
pub fn load(name: &str) -> Model {
    let source = dexhand_tests::model_source(name).unwrap_or_else(|e| panic!("{e}"));
    builtin::load(&source).unwrap()
}

/// The property-test models: every built-in hand, Allegro and LEAP.
pub const MODELS: &[&str] = dexhand_tests::TEST_MODELS;

/// A random one- to three-finger D-H hand with massive links (5–60 g),
/// rotor armature, revolute and prismatic rows and limits of ±1.5 rad
/// (±4 cm): every M(q) is positive definite.
pub fn random_hand(seed: u64) -> Model {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = Quantity::Number;
    let fingers = (0..rng.random_range(1..=3))
        .map(|f| {
            let joints = (0..rng.random_range(2..=4))
                .map(|k| {
                    let prismatic = rng.random_bool(0.15);
                    let (lower, upper) = if prismatic {
                        (-0.04, 0.04)
                    } else {
                        (-1.5, 1.5)
                    };
                    JointRowSpec {
                        name: Some(format!("f{f}_j{k}")),
                        kind: Some(if prismatic {
                            JointKind::Prismatic
                        } else {
                            JointKind::Revolute
                        }),
                        theta_offset: n(rng.random_range(-3.0..3.0)),
                        d: n(rng.random_range(-0.02..0.02)),
                        a: n(rng.random_range(0.01..0.05)),
                        alpha: n(rng.random_range(-3.0..3.0)),
                        lower: Some(n(lower)),
                        upper: Some(n(upper)),
                        mass: Some(n(rng.random_range(0.005..0.06))),
                        armature: Some(1e-5),
                        ..JointRowSpec::default()
                    }
                })
                .collect();
            {
                let mut finger = FingerSpec::default();
                finger.name = format!("finger{f}");
                finger.origin = PoseSpec {
                    xyz: [(); 3].map(|_| n(rng.random_range(-0.05..0.05))),
                    rpy: [(); 3].map(|_| n(rng.random_range(-3.0..3.0))),
                };
                finger.tip = PoseSpec::default();
                finger.link_radius = n(0.0);
                finger.base = None;
                finger.joints = joints;
                finger
            }
        })
        .collect();
    HandFile {
        name: format!("random_{seed}"),
        convention: if seed.is_multiple_of(2) {
            DhConvention::Standard
        } else {
            DhConvention::Modified
        },
        length_unit: "m".into(),
        angle_unit: "rad".into(),
        fingers,
        ..Default::default()
    }
    .to_model()
    .unwrap()
}

/// A posture inside the limits with a margin of `margin` of each range
/// (unbounded coordinates drawn from ±1).
pub fn posture_inside(model: &Model, rng: &mut ChaCha8Rng, margin: f64) -> Vec<f64> {
    model
        .coordinates()
        .iter()
        .map(|c| {
            let (lo, hi) = (c.limits.lower.max(-1.0), c.limits.upper.min(1.0));
            let pad = margin * (hi - lo);
            rng.random_range(lo + pad..=hi - pad)
        })
        .collect()
}

/// The model without passive joint damping and friction.
pub fn without_passive_torques(model: &Model) -> Model {
    let mut model = model.clone();
    for j in 0..model.nj() {
        let mut dynamics = model.joints()[j].dynamics;
        dynamics.damping = 0.0;
        dynamics.friction = 0.0;
        model.set_joint_dynamics(j, dynamics).unwrap();
    }
    model
}
