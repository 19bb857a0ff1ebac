//! Contact physics one can write down, through the objects in rapier
//! (independent references: Newton's laws and Coulomb friction in closed
//! form): an object resting on the table carries m g; a block on an incline
//! sticks below atan μ and slides above it with a = g (sin θ − μ cos θ).

use hand_sim::builtin_objects;
use hand_sim::{SimObject, SimWorld};
use nalgebra::{Isometry3, Vector3};

const G: f64 = 9.81;
const DT: f64 = 1e-3;

/// An object resting on its lowest face: its frame at the height that puts
/// its bounding box on the table.
fn on_table(height: f64) -> Isometry3<f64> {
    Isometry3::translation(0.0, 0.0, 0.5 * height + 1e-4)
}

#[test]
fn an_object_resting_on_the_table_carries_its_weight() {
    for (name, height) in [
        ("fragile-box", 0.03),
        ("metal-tool", 0.02),
        ("plastic-cylinder", 0.06),
        ("cup", 0.095),
    ] {
        let object = builtin_objects::by_name(name).unwrap();
        let mut world = SimWorld::with_table(Vector3::new(0.0, 0.0, -G), DT).unwrap();
        let handle = world.add_object(&object, &on_table(height)).unwrap();
        let mut force = Vector3::zeros();
        for _ in 0..1000 {
            world.step().unwrap();
            force = world.table_force(handle);
        }
        let weight = object.mass() * G;
        eprintln!("{name}: table force {:.6} N, m g = {weight:.6} N", force.z);
        assert!(
            (force.z - weight).abs() < 0.01 * weight && force.xy().norm() < 1e-6 * weight,
            "{name}: table force {force:?} vs m g = {weight}"
        );
        assert!(world.velocity(handle).norm() < 1e-3, "{name} at rest");
    }
}

/// Velocity down the slope after 1 s on an incline of angle θ (gravity
/// tilted by θ about y), from rest 0.1 mm above the table.
fn slide_speed(object: &SimObject, theta: f64) -> f64 {
    let gravity = Vector3::new(G * theta.sin(), 0.0, -G * theta.cos());
    let mut world = SimWorld::with_table(gravity, DT).unwrap();
    let handle = world.add_object(object, &on_table(0.03)).unwrap();
    for _ in 0..1000 {
        world.step().unwrap();
    }
    world.velocity(handle).x
}

#[test]
fn a_block_sticks_below_the_friction_angle_and_slides_above_it() {
    for mu in [0.3, 0.5, 0.8] {
        let block: SimObject = format!("box:x=80mm,y=30mm,z=30mm,m=300g,mu={mu}")
            .parse()
            .unwrap();
        let critical = f64::atan(mu);
        // At rest at 0.95 atan μ, sliding at 1.05 atan μ: the threshold is
        // within 5 %. Sliding, v(1 s) = g (sin θ − μ cos θ) · 1 s (less the
        // 4.5 ms fall onto the table).
        let below = slide_speed(&block, 0.95 * critical);
        let above = slide_speed(&block, 1.05 * critical);
        let theta = 1.3 * critical;
        let coulomb = G * (theta.sin() - mu * theta.cos());
        let fast = slide_speed(&block, theta);
        eprintln!(
            "μ {mu}: v(1 s) at 0.95 / 1.05 / 1.3 atan μ = {below:.1e} / {above:.3} / {fast:.4} m/s (Coulomb at 1.3: {coulomb:.4} m/s)"
        );
        assert!(
            below.abs() < 1e-3,
            "μ {mu}: sliding at {below} m/s at 0.95 atan μ"
        );
        let coulomb_above = G * ((1.05 * critical).sin() - mu * (1.05 * critical).cos());
        assert!(
            above > 0.5 * coulomb_above,
            "μ {mu}: {above} m/s at 1.05 atan μ, Coulomb {coulomb_above}"
        );
        assert!(
            (fast - coulomb).abs() < 0.02 * coulomb,
            "μ {mu}: {fast} m/s, Coulomb {coulomb} m/s"
        );
    }
}

#[test]
fn bad_worlds_and_poses_are_errors() {
    assert!(SimWorld::with_table(Vector3::new(0.0, 0.0, -G), 0.0)
        .err()
        .unwrap()
        .to_string()
        .contains("time step"));
    assert!(SimWorld::with_table(Vector3::new(f64::NAN, 0.0, -G), DT)
        .err()
        .unwrap()
        .to_string()
        .contains("gravity"));
    let mut world = SimWorld::with_table(Vector3::new(0.0, 0.0, -G), DT).unwrap();
    let ball = builtin_objects::by_name("rubber-ball").unwrap();
    let err = world
        .add_object(&ball, &Isometry3::translation(f64::INFINITY, 0.0, 0.0))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("rubber-ball") && err.contains("position"),
        "{err}"
    );
}

/// A wrong length is `SimError::Input(InputError::LengthMismatch)` whether
/// the world found it or hand-kinematics did (a short start posture).
#[test]
fn a_wrong_length_is_the_same_input_error_from_any_check() {
    use hand_kinematics::InputError;
    use hand_sim::SimError;
    let model = hand_kinematics::builtin::seed_hand().unwrap();
    let nq = model.nq();
    let mut world = SimWorld::new(Vector3::new(0.0, 0.0, -G), DT).unwrap();
    let short = world
        .add_hand(&model, &Isometry3::identity(), &vec![0.0; nq - 1])
        .unwrap_err();
    assert!(
        matches!(&short, SimError::Input(InputError::LengthMismatch { expected, got, .. })
            if *expected == nq && *got == nq - 1),
        "{short}"
    );
    let hand = world
        .add_hand(&model, &Isometry3::identity(), &vec![0.0; nq])
        .unwrap();
    let torques = world
        .set_hand_torques(hand, &vec![0.0; nq + 2])
        .unwrap_err();
    assert!(
        matches!(&torques, SimError::Input(InputError::LengthMismatch { got, .. }) if *got == nq + 2),
        "{torques}"
    );
    let (mut q, mut qd) = (vec![0.0; nq], vec![0.0; 1]);
    let state = world.hand_state(hand, &mut q, &mut qd).unwrap_err();
    assert!(
        matches!(state, SimError::Input(InputError::LengthMismatch { .. })),
        "{state}"
    );
}
