//! The dynamics against Pinocchio 4.1 (fixtures written by
//! `scripts/reference/dynamics_references.py`): on the real Allegro and LEAP
//! URDFs and our `hand-kinematics/models/seed_hand.urdf` (also with the rotor armature of
//! `hand-kinematics/models/seed_hand.toml` set in Pinocchio's `model.armature`, against the
//! built-in seed_hand), at 8 seeded states each, the mass
//! matrix, RNEA, nonlinear effects, gravity, Coriolis matrix, ABA and the
//! kinetic and potential energies, each to 1e-9 relative
//! (‖ours − pin‖∞ / max(‖pin‖∞, 1e-12)). Pinocchio reads the URDF with its
//! own parser; its coordinates are mapped to ours by joint name.

use std::path::{Path, PathBuf};

use hand_dynamics::{
    aba, coriolis_matrix, crba, gravity, kinetic_energy, nonlinear_effects, potential_energy, rnea,
    DynamicsData,
};
use hand_kinematics::{builtin, Model};
use nalgebra::{DMatrix, DVector, Vector3};
use serde_json::Value;

/// Largest difference allowed from Pinocchio's values; the agreement
/// measured is printed by each test.
const TOL: f64 = 1e-9;

/// `shared/models` beside the repository: the first ancestor of this crate
/// that holds `shared/models`.
fn shared_models() -> PathBuf {
    dexhand_tests::shared_path("models").unwrap_or_else(|e| panic!("{e}"))
}

fn fixture(name: &str) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(format!("{name}_dynamics.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

/// Pinocchio coordinate i is our coordinate `perm[i]` (matched by joint name).
fn permutation(model: &Model, reference: &Value) -> Vec<usize> {
    let names = reference["coordinates"].as_array().unwrap();
    assert_eq!(names.len(), model.nq(), "{}", model.name);
    let perm: Vec<usize> = names
        .iter()
        .map(|n| {
            let j = model.joint_index(n.as_str().unwrap()).unwrap();
            model.joints()[j].coupling.coordinate
        })
        .collect();
    let mut seen = perm.clone();
    seen.sort_unstable();
    seen.dedup();
    assert_eq!(
        seen.len(),
        model.nq(),
        "{}: coordinates map one to one",
        model.name
    );
    perm
}

fn vector(v: &Value, perm: &[usize]) -> DVector<f64> {
    let mut out = DVector::zeros(perm.len());
    for (i, x) in v.as_array().unwrap().iter().enumerate() {
        out[perm[i]] = f(x);
    }
    out
}

fn matrix(v: &Value, perm: &[usize]) -> DMatrix<f64> {
    let n = perm.len();
    let mut out = DMatrix::zeros(n, n);
    for (i, row) in v.as_array().unwrap().iter().enumerate() {
        for (j, x) in row.as_array().unwrap().iter().enumerate() {
            out[(perm[i], perm[j])] = f(x);
        }
    }
    out
}

fn relative(ours: &[f64], pin: &[f64]) -> f64 {
    let diff = ours
        .iter()
        .zip(pin)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let scale = pin.iter().map(|b| b.abs()).fold(0.0, f64::max).max(1e-12);
    diff / scale
}

/// Worst relative error per quantity over every state of the fixture.
#[derive(Debug, Default)]
struct Worst {
    mass_matrix: f64,
    rnea: f64,
    nonlinear_effects: f64,
    gravity: f64,
    coriolis_matrix: f64,
    aba: f64,
    kinetic_energy: f64,
    potential_energy: f64,
}

impl Worst {
    fn max(&self) -> f64 {
        [
            self.mass_matrix,
            self.rnea,
            self.nonlinear_effects,
            self.gravity,
            self.coriolis_matrix,
            self.aba,
            self.kinetic_energy,
            self.potential_energy,
        ]
        .into_iter()
        .fold(0.0, f64::max)
    }
}

fn compare(model: &Model, name: &str) -> Worst {
    let reference = fixture(name);
    let g: Vec<f64> = reference["gravity"]
        .as_array()
        .unwrap()
        .iter()
        .map(f)
        .collect();
    assert_eq!(
        model.gravity(),
        Vector3::new(g[0], g[1], g[2]),
        "{name}: gravity"
    );
    let perm = permutation(model, &reference);
    // Both sides have the same rotor armature, joint by joint.
    let names = reference["coordinates"].as_array().unwrap();
    for (joint, armature) in names.iter().zip(reference["armature"].as_array().unwrap()) {
        let joint = joint.as_str().unwrap();
        let ours = model.joints()[model.joint_index(joint).unwrap()]
            .dynamics
            .armature;
        assert_eq!(ours, f(armature), "{name}: armature of `{joint}`");
    }
    let mut data = DynamicsData::new(model);
    let mut worst = Worst::default();
    let states = reference["states"].as_array().unwrap();
    assert_eq!(states.len(), 8);
    for s in states {
        let (q, v, a, tau) = (
            vector(&s["q"], &perm),
            vector(&s["v"], &perm),
            vector(&s["a"], &perm),
            vector(&s["tau"], &perm),
        );
        let (q, v, a, tau) = (q.as_slice(), v.as_slice(), a.as_slice(), tau.as_slice());
        let m = crba(model, &mut data, q).unwrap().clone();
        worst.mass_matrix = worst.mass_matrix.max(relative(
            m.as_slice(),
            matrix(&s["mass_matrix"], &perm).as_slice(),
        ));
        let r = rnea(model, &mut data, q, v, a).unwrap().to_vec();
        worst.rnea = worst
            .rnea
            .max(relative(&r, vector(&s["rnea"], &perm).as_slice()));
        let nle = nonlinear_effects(model, &mut data, q, v).unwrap().to_vec();
        worst.nonlinear_effects = worst.nonlinear_effects.max(relative(
            &nle,
            vector(&s["nonlinear_effects"], &perm).as_slice(),
        ));
        let gq = gravity(model, &mut data, q).unwrap().to_vec();
        worst.gravity = worst
            .gravity
            .max(relative(&gq, vector(&s["gravity"], &perm).as_slice()));
        let c = coriolis_matrix(model, &mut data, q, v).unwrap().clone();
        worst.coriolis_matrix = worst.coriolis_matrix.max(relative(
            c.as_slice(),
            matrix(&s["coriolis_matrix"], &perm).as_slice(),
        ));
        let qdd = aba(model, &mut data, q, v, tau).unwrap().to_vec();
        worst.aba = worst
            .aba
            .max(relative(&qdd, vector(&s["aba"], &perm).as_slice()));
        let t = kinetic_energy(model, &mut data, q, v).unwrap();
        worst.kinetic_energy = worst
            .kinetic_energy
            .max(relative(&[t], &[f(&s["kinetic_energy"])]));
        let p = potential_energy(model, &mut data, q).unwrap();
        worst.potential_energy = worst
            .potential_energy
            .max(relative(&[p], &[f(&s["potential_energy"])]));
    }
    println!("{name} ({}): {worst:?}", model.name);
    worst
}

fn check(model: &Model, name: &str) {
    let worst = compare(model, name);
    assert!(worst.max() < TOL, "{name}: {worst:?}");
}

#[test]
fn allegro_matches_pinocchio() {
    let model =
        Model::from_urdf_file(&shared_models().join("allegro_hand/allegro_hand_right.urdf"))
            .unwrap();
    check(&model, "allegro");
}

#[test]
fn leap_matches_pinocchio() {
    let model =
        Model::from_urdf_file(&shared_models().join("leap_hand/leap_hand_right.urdf")).unwrap();
    check(&model, "leap");
}

#[test]
fn seed_hand_urdf_and_dh_model_match_pinocchio() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../hand-kinematics/models/seed_hand.urdf");
    check(&Model::from_urdf_file(&path).unwrap(), "seed_hand");
    // The built-in D-H hand that the URDF describes has the same
    // rigid-body dynamics, and with its rotor armature matches Pinocchio
    // given the same armature.
    let hand = builtin::seed_hand().unwrap();
    assert!(hand.joints().iter().any(|j| j.dynamics.armature > 0.0));
    check(&hand, "seed_hand_armature");
    let mut bare = hand.clone();
    for j in 0..bare.nj() {
        let dynamics = hand_kinematics::JointDynamics {
            armature: 0.0,
            ..bare.joints()[j].dynamics
        };
        bare.set_joint_dynamics(j, dynamics).unwrap();
    }
    check(&bare, "seed_hand");
}

#[test]
fn a_wrong_mass_is_caught() {
    // The comparison is sharp: 1 % more mass on Allegro's first link (its
    // centre of mass on the joint axis, so only the potential energy sees
    // it) fails it by orders of magnitude.
    let text =
        std::fs::read_to_string(shared_models().join("allegro_hand/allegro_hand_right.urdf"))
            .unwrap();
    let changed = text.replacen("<mass value=\"0.0119\"/>", "<mass value=\"0.012019\"/>", 1);
    assert_ne!(
        text, changed,
        "the Allegro URDF has the expected first link mass"
    );
    let dir = shared_models().join("allegro_hand");
    let model = Model::from_urdf_str(&changed, Some(&dir), "allegro_heavier").unwrap();
    let worst = compare(&model, "allegro");
    assert!(worst.potential_energy > 1e-5, "{worst:?}");
}
