//! The contact wrenches the simulation reports are the ones its solver
//! applied, checked by Newton–Euler on the object, which the report does
//! not compute: in a static hold the links' forces (palm included) carry
//! the weight, Σ F + m g = 0; under a push, step by step,
//! Σ F + m g + F_push = m Δv / dt, and Σ τ = I Δω / dt + ω × I ω about the
//! centre of mass.

use hand_kinematics::Model;
use hand_sim::grasp::{GraspConfig, GraspController, GraspPlacement};
use hand_sim::{builtin_objects, GraspTrial, SimObject};
use nalgebra::{Matrix3, Vector3};

/// Steps of the close and the hold of one trial.
fn settle(trial: &mut GraspTrial, config: &GraspConfig) {
    let steps = ((config.close_duration + config.hold_duration) / config.dt).round() as usize;
    for _ in 0..steps {
        trial.step(&Vector3::zeros()).unwrap();
    }
}

/// The static balance ‖Σ F + m g‖ / (m g) averaged over the last `window`
/// steps of the hold (the contact forces of a resting object average to
/// its weight; single steps carry the solver's step-to-step ripple) and
/// the object's speed at the end.
fn static_balance(model: &Model, object: &SimObject, controller: GraspController) -> (f64, f64) {
    let config = {
        let mut c = GraspConfig::default();
        c.controller = controller;
        c.close_duration = controller.close_duration();
        c.hold_duration = 1.0;
        c
    };
    let placement = GraspPlacement::new(model, object).unwrap();
    let mut trial = GraspTrial::new(model, object, &placement, &config).unwrap();
    settle(&mut trial, &config);
    let weight = object.mass() * config.gravity;
    let window = 100;
    let mut sum = Vector3::zeros();
    for _ in 0..window {
        trial.step(&Vector3::zeros()).unwrap();
        sum += trial.contacts().total_force();
    }
    let mean = sum / window as f64;
    let speed = trial.world().velocity(trial.object()).norm();
    eprintln!(
        "{} / {} / {}: Σ F = {mean:.4?} N, m g = {weight:.4?} N, speed {speed:.2e} m/s",
        model.name,
        object.name(),
        controller.name()
    );
    ((mean + weight).norm() / weight.norm(), speed)
}

fn check_hold(model: &Model, objects: &[&str], controller: GraspController) {
    for name in objects {
        let object = match builtin_objects::by_name(name) {
            Some(object) => object,
            None => name.parse().unwrap(),
        };
        let (error, speed) = static_balance(model, &object, controller);
        assert!(
            speed < 5e-3,
            "{name}: the object still moves at {speed} m/s"
        );
        assert!(
            error < 0.05,
            "{} holding {name}: Σ F + m g is {:.1} % of m g",
            model.name,
            error * 100.0
        );
    }
}

#[test]
fn the_modular_hand_s_contact_forces_carry_the_weight_in_a_static_hold() {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    check_hold(
        &model,
        &[
            "plastic-cylinder",
            "rubber-ball",
            "box:x=40mm,y=40mm,z=30mm,m=100g",
            "cylinder:r=20mm,h=60mm,m=50g",
            &format!("mesh:{},m=80g", hexagonal_prism_obj().display()),
        ],
        GraspController::Pd,
    );
}

/// A closed OBJ mesh written here: a hexagonal prism, 22 mm across its
/// corners and 50 mm long, faces counter-clockwise seen from outside.
fn hexagonal_prism_obj() -> std::path::PathBuf {
    let (radius, half) = (0.022, 0.025);
    let mut text = String::from("# a hexagonal prism\n");
    for z in [-half, half] {
        for k in 0..6 {
            let a = std::f64::consts::PI / 3.0 * k as f64;
            text += &format!("v {} {} {z}\n", radius * a.cos(), radius * a.sin());
        }
    }
    // Vertices 1..=6 at −z, 7..=12 at +z.
    text += "f 6 5 4 3 2 1\nf 7 8 9 10 11 12\n";
    for k in 0..6 {
        let (a, b) = (k + 1, (k + 1) % 6 + 1);
        text += &format!("f {a} {b} {} {}\n", b + 6, a + 6);
    }
    let dir = std::env::temp_dir().join(format!("hand-sim-wrenches-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("prism.obj");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn the_seed_hand_s_contact_forces_carry_the_weight_in_a_static_hold() {
    let model = hand_kinematics::builtin::seed_hand().unwrap();
    check_hold(
        &model,
        &["rubber-ball", "box:x=30mm,y=30mm,z=30mm,m=50g"],
        GraspController::Pd,
    );
}

#[test]
fn current_feedback_contact_forces_carry_the_weight_in_a_static_hold() {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    check_hold(
        &model,
        &["plastic-cylinder"],
        GraspController::CurrentFeedback,
    );
}

#[test]
fn allegro_s_contact_forces_carry_the_weight_in_a_static_hold() {
    let source = dexhand_tests::model_source("allegro_hand/allegro_hand_right.urdf").unwrap();
    let model = hand_kinematics::builtin::load(&source).unwrap();
    check_hold(
        &model,
        &[
            "box:x=40mm,y=40mm,z=40mm,m=100g",
            "cylinder:r=20mm,h=60mm,m=50g",
        ],
        GraspController::Pd,
    );
}

/// The object's inertia about its centre of mass in world axes.
fn world_inertia(object: &SimObject, rotation: &nalgebra::UnitQuaternion<f64>) -> Matrix3<f64> {
    let r = rotation.to_rotation_matrix();
    r * object.mass_properties().inertia * r.transpose()
}

#[test]
fn under_the_pushes_the_contact_wrench_obeys_newton_and_euler() {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("plastic-cylinder").unwrap();
    let config = GraspConfig::default();
    let placement = GraspPlacement::new(&model, &object).unwrap();
    let mut trial = GraspTrial::new(&model, &object, &placement, &config).unwrap();
    settle(&mut trial, &config);
    let m = object.mass();
    let weight = m * config.gravity;
    let (mut worst_force, mut worst_torque) = (0.0_f64, 0.0_f64);
    let (mut peak_force, mut peak_torque) = (0.0_f64, 0.0_f64);
    for direction in [Vector3::x(), -Vector3::y(), Vector3::z()] {
        let push = direction * (config.push_factor * m);
        let handle = trial.object();
        for _ in 0..300 {
            let v0 = trial.world().velocity(handle);
            let w0 = trial.world().angular_velocity(handle);
            trial.step(&push).unwrap();
            let v1 = trial.world().velocity(handle);
            let w1 = trial.world().angular_velocity(handle);
            let contacts = trial.contacts();
            let f = contacts.total_force();
            let residual = f + weight + push - m * (v1 - v0) / config.dt;
            worst_force = worst_force.max(residual.norm());
            peak_force = peak_force.max(f.norm());
            // Euler about the centre of mass, world axes, at the step's
            // end pose (the step turns the body by ω dt ≈ 1e-3 rad).
            let inertia = world_inertia(&object, &trial.object_pose().rotation);
            let tau = contacts.total_torque();
            let euler = inertia * (w1 - w0) / config.dt + w1.cross(&(inertia * w1));
            worst_torque = worst_torque.max((tau - euler).norm());
            peak_torque = peak_torque.max(tau.norm());
        }
    }
    eprintln!(
        "Newton residual ≤ {worst_force:.3e} N (contact forces up to {peak_force:.3} N), \
         Euler residual ≤ {worst_torque:.3e} N·m (contact torques up to {peak_torque:.3e} N·m)"
    );
    assert!(
        worst_force < 1e-6 * peak_force.max(1.0),
        "Σ F + m g + F_push − m a reaches {worst_force} N"
    );
    // The torque scale m g L of the object (L its largest extent).
    let scale = weight.norm() * object.local_extent().max();
    assert!(
        worst_torque < 1e-6 * scale,
        "Σ τ − (I ω̇ + ω × I ω) reaches {worst_torque} N·m (m g L = {scale} N·m)"
    );
}
