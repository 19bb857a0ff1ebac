//! Paper 003's current feedback on the simulated modular hand: a finger
//! motor's squeeze measured by the physics engine's contacts against the
//! commanded force, contact detection from the current against the sim's
//! first contact, the grasp protocol with the law, and bad input.

use hand_control::current_feedback::GraspPhase;
use hand_kinematics::{finger_jacobian, forward_kinematics, Data, JacobianPart, Model};
use hand_sim::finger_motors::FingerMotors;
use hand_sim::grasp::{run_grasp_trial, GraspConfig, GraspController, GraspPlacement};
use hand_sim::{
    builtin_objects, GraspTrial, ObjectContacts, Primitive, SimError, SimObject, SimWorld,
};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

const INDEX: usize = 1;
/// Cylinder radius and the index finger's link radius (m).
const RADIUS: f64 = 0.010;
const LINK_RADIUS: f64 = 0.008;

/// What one fingertip-on-cylinder run measured.
struct Press {
    /// Mean over the last 0.3 s: sum of the index links' normal forces on
    /// the cylinder (N), and the law's estimate F(C_f) (N).
    measured: f64,
    estimated: f64,
    /// Mean −Q_θ, the torque of the cylinder's contact forces on the
    /// finger's drive angle θ, and the motor's drive torque τ_d (N·m).
    generalised: f64,
    drive: f64,
    /// First step with the index touching the cylinder, and the law's
    /// detection (s).
    touched: f64,
    detected: f64,
    onset: f64,
    phase: GraspPhase,
}

/// The modular hand without gravity, its index finger closing (one motor
/// on both flexion joints, 1 : 1) onto a 1 t cylinder (it does not move)
/// placed so that the fingertip meets it at the calibration posture
/// θ = π/4, along the tip's direction of motion there: the fingertip is
/// then the only contact and the sensor the paper calibrated with.
fn press(target_force: f64) -> Press {
    let mut model = hand_kinematics::builtin::modular_hand().unwrap();
    model.set_gravity(Vector3::zeros()).unwrap();
    let probe = SimObject::primitive(
        "probe",
        Primitive::Cylinder {
            radius: RADIUS,
            height: 0.02,
        },
        1e3,
    )
    .unwrap();
    let placement = GraspPlacement::new(&model, &probe).unwrap();
    let dt = 1e-3;
    let mut motors = FingerMotors::new(&model, &placement, target_force, dt).unwrap();
    let (tip, axis, direction) = fingertip_at_calibration(&model, &placement, &motors);
    let centre = tip + direction * (RADIUS + LINK_RADIUS + 0.002);
    let pose = Isometry3::from_parts(
        Translation3::from(centre),
        UnitQuaternion::rotation_between(&Vector3::z(), &axis).unwrap(),
    );
    let driven = FingerMotors::with_rotor_armature(&model, &placement).unwrap();
    let mut world = SimWorld::new(Vector3::zeros(), dt).unwrap();
    let object = world.add_object(&probe, &pose).unwrap();
    let hand = world
        .add_hand(&driven, &Isometry3::identity(), &placement.open)
        .unwrap();
    let nq = model.nq();
    let (mut q, mut qd, mut tau) = (vec![0.0; nq], vec![0.0; nq], vec![0.0; nq]);
    let mut contacts = ObjectContacts::new();
    let mut touched = None;
    let (mut measured, mut estimated, mut n) = (0.0, 0.0, 0);
    let (mut generalised, mut drive) = (0.0, 0.0);
    let mut data = Data::new(&model);
    let steps = 2000;
    for k in 0..steps {
        world.hand_state(hand, &mut q, &mut qd).unwrap();
        motors.step(world.time(), &q, &qd, &mut tau).unwrap();
        world.set_hand_torques(hand, &tau).unwrap();
        world.step().unwrap();
        world.object_contacts(object, &mut contacts);
        let force: f64 = contacts
            .links()
            .iter()
            .filter(|l| l.part.finger == Some(INDEX))
            .map(|l| l.normal_force)
            .sum();
        if touched.is_none()
            && contacts
                .links()
                .iter()
                .any(|l| l.part.finger == Some(INDEX) && l.touching())
        {
            touched = Some(world.time());
        }
        if k >= steps - 300 {
            measured += force;
            estimated += motors.motors()[INDEX].law().estimated_force();
            world.hand_state(hand, &mut q, &mut qd).unwrap();
            generalised += contact_torque(
                &model,
                &mut data,
                &q,
                &contacts,
                motors.motors()[INDEX].coordinates(),
            );
            drive += motors.motors()[INDEX].drive_torque();
            n += 1;
        }
    }
    let law = motors.motors()[INDEX].law();
    let contact = law.contact().expect("the index detected contact");
    Press {
        measured: measured / n as f64,
        generalised: generalised / n as f64,
        drive: drive / n as f64,
        estimated: estimated / n as f64,
        touched: touched.expect("the index touched the cylinder"),
        detected: contact.detected_time,
        onset: contact.onset_time,
        phase: law.phase(),
    }
}

/// −Q_θ = −Σ f · ∂p/∂θ over the index links' contacts (f the cylinder's
/// force on the link at the contact centre p, ∂p/∂θ = Σ_j a_j × (p − o_j)
/// over the finger's flexion joints j up to the link) at posture `q`.
fn contact_torque(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    contacts: &ObjectContacts,
    coordinates: &[usize],
) -> f64 {
    forward_kinematics(model, data, q).unwrap();
    let mut total = 0.0;
    for link in contacts
        .links()
        .iter()
        .filter(|l| l.part.finger == Some(INDEX))
    {
        let Some(body) = link.part.joint else {
            continue;
        };
        let mut rate = Vector3::zeros();
        for &c in coordinates {
            let j = model.coordinates()[c].joint;
            // Joint j moves `body` when it is `body` or one of its ancestors.
            let mut k = Some(body);
            while let Some(b) = k {
                if b == j {
                    break;
                }
                k = model.joints()[b].parent;
            }
            if k.is_none() {
                continue;
            }
            let joint = &model.joints()[j];
            let origin = (data.body_pose(joint.parent) * joint.placement)
                .translation
                .vector;
            rate += data.joint_axes[j].cross(&(link.point - origin));
        }
        total += link.force.dot(&rate);
    }
    total
}

/// The index fingertip at θ = π/4, the joint axis, and the unit direction
/// of the tip's motion J_f 1 there (palm frame = world).
fn fingertip_at_calibration(
    model: &Model,
    placement: &GraspPlacement,
    motors: &FingerMotors,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let motor = &motors.motors()[INDEX];
    let mut q = placement.open.clone();
    for &c in motor.coordinates() {
        q[c] = 0.5 * (placement.open[c] + placement.closed[c]);
    }
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &q).unwrap();
    let finger = &model.fingers()[INDEX];
    let jacobian = finger_jacobian(model, &data, INDEX, JacobianPart::Translational).unwrap();
    let velocity = jacobian.column_sum();
    assert!((velocity.norm() - motor.lever_arm()).abs() < 1e-12);
    let tip = data.frame_poses[finger.tip_frame].translation.vector;
    let axis = data.joint_axes[finger.joints[0]];
    (
        tip,
        axis,
        Vector3::new(velocity[0], velocity[1], velocity[2]).normalize(),
    )
}

/// η N τ_f / ρ_c: the gear's static friction torque referred to the
/// fingertip (N), the band in which a stalled finger's force is not set by
/// its current; and η N τ_f itself (N·m).
fn friction_band(motors: &FingerMotors) -> (f64, f64) {
    let motor = &motors.motors()[INDEX];
    let p = motor.motor().parameters();
    let torque = p.gear_efficiency * p.gear_ratio * p.static_friction;
    (torque / motor.lever_arm(), torque)
}

fn index_motors() -> FingerMotors {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("plastic-cylinder").unwrap();
    let placement = GraspPlacement::new(&model, &object).unwrap();
    FingerMotors::new(&model, &placement, 1.0, 1e-3).unwrap()
}

#[test]
fn a_fingertip_on_a_cylinder_squeezes_with_the_commanded_force() {
    let (band, torque_band) = friction_band(&index_motors());
    let mut runs = Vec::new();
    for target in [1.0, 2.0, 3.0] {
        let p = press(target);
        eprintln!(
            "F_d = {target} N: contact force {:.4} N, estimate from current {:.4} N, \
             contact torque on θ {:.5} N·m vs drive torque {:.5} N·m (band {band:.3} N, {torque_band:.4} N·m)",
            p.measured, p.estimated, p.generalised, p.drive
        );
        assert_eq!(p.phase, GraspPhase::Holding);
        // The law holds its current within ΔC_hold = 10 mA: 0.06 N.
        assert!((p.estimated - target).abs() < 0.06, "{}", p.estimated);
        // The physics engine's force against the command and the estimate.
        assert!(
            (p.measured - target).abs() < band,
            "{} vs {target}",
            p.measured
        );
        assert!((p.measured - p.estimated).abs() < band);
        // Virtual work on θ: the contacts balance the motor's torque.
        assert!((p.generalised - p.drive).abs() < torque_band);
        runs.push((target, p.measured));
    }
    // Proportional: the measured force per newton commanded, from 1 to 3 N.
    let slope = (runs[2].1 - runs[0].1) / (runs[2].0 - runs[0].0);
    eprintln!("slope {slope:.3}");
    assert!((slope - 1.0).abs() < 0.1, "{slope}");
}

#[test]
fn contact_is_detected_from_the_current_after_the_fingertip_touches() {
    let p = press(1.0);
    eprintln!(
        "first sim contact {:.3} s, onset {:.3} s, detected {:.3} s",
        p.touched, p.onset, p.detected
    );
    assert!(
        p.onset >= p.touched,
        "onset {} before the touch {}",
        p.onset,
        p.touched
    );
    assert!(p.detected >= p.onset);
    // 3 confirming samples at 1 kHz after the jump, and the motor's
    // electrical time constant L/R = 0.33 ms.
    assert!(
        p.detected - p.touched <= 0.010,
        "{}",
        p.detected - p.touched
    );
}

#[test]
fn the_modular_hand_holds_its_cylinder_under_current_feedback() {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("plastic-cylinder").unwrap();
    let placement = GraspPlacement::new(&model, &object).unwrap();
    let config = {
        let mut c = GraspConfig::default();
        c.controller = GraspController::CurrentFeedback;
        c.close_duration = GraspController::CurrentFeedback.close_duration();
        c
    };
    // Close and hold step by step: each finger's law declares contact only
    // once that finger touches the cylinder in the sim, and squeezes it; the
    // thumb, which curls past the cylinder, only once a coordinate of it
    // stalls at its joint limit (the law cannot tell a limit from an object).
    let mut trial = GraspTrial::new(&model, &object, &placement, &config).unwrap();
    let fingers = model.fingers().len();
    let mut touched = vec![None; fingers];
    let steps = ((config.close_duration + config.hold_duration) / config.dt).round() as usize;
    for _ in 0..steps {
        trial.step(&Vector3::zeros()).unwrap();
        for link in trial.contacts().links().iter().filter(|l| l.touching()) {
            if let Some(f) = link.part.finger {
                touched[f].get_or_insert(trial.world().time());
            }
        }
        let mut declared_untouched = Vec::new();
        for m in trial.finger_motors() {
            if m.law().phase() != GraspPhase::Approaching && touched[m.finger()].is_none() {
                declared_untouched.push((m.finger(), m.coordinates().to_vec()));
            }
        }
        if declared_untouched.is_empty() {
            continue;
        }
        let q = trial.sample(hand_sim::grasp::TrialPhase::Close).q;
        for (finger, coordinates) in declared_untouched {
            let at_limit = coordinates.iter().any(|&c| {
                let limits = model.coordinates()[c].limits;
                (q[c] - limits.lower).min(limits.upper - q[c]) < 0.05
            });
            assert!(
                finger == 0 && at_limit,
                "finger {finger} declared contact at {} s before touching, q = {q:?}",
                trial.world().time()
            );
        }
    }
    let sample = trial.sample(hand_sim::grasp::TrialPhase::Hold);
    for m in trial.finger_motors() {
        let name = &model.fingers()[m.finger()].name;
        eprintln!(
            "{name}: touched {:?} s, contact detected {:?} s, {:?}, F(C_f) = {:.3} N, contact force {:.3} N",
            touched[m.finger()],
            m.law().contact().map(|c| c.detected_time),
            m.law().phase(),
            m.law().estimated_force(),
            sample.finger_forces[m.finger()]
        );
    }
    // The four fingers hold the cylinder at the target force by their
    // currents (the thumb swings past it).
    for m in &trial.finger_motors()[1..] {
        assert_eq!(m.law().phase(), GraspPhase::Holding);
        assert!((m.law().estimated_force() - config.target_force).abs() < 0.06);
        assert!(sample.finger_forces[m.finger()] > 0.1);
    }
    let outcome = run_grasp_trial(&model, &object, &placement, &config).unwrap();
    let last = outcome.samples.last().unwrap();
    eprintln!(
        "held {} displacement {:.2} mm rotation {:.2}° finger forces {:?} N palm {:.3} N",
        outcome.held,
        outcome.displacement * 1e3,
        outcome.rotation_deg,
        last.finger_forces,
        last.palm_force
    );
    assert!(outcome.held);
    assert_eq!(outcome.controller, "current-feedback");
}

#[test]
fn bad_current_feedback_input_is_an_error_naming_it() {
    let model = hand_kinematics::builtin::modular_hand().unwrap();
    let object = builtin_objects::by_name("plastic-cylinder").unwrap();
    let placement = GraspPlacement::new(&model, &object).unwrap();
    for target in [0.0, -1.0, f64::NAN] {
        let config = {
            let mut c = GraspConfig::default();
            c.controller = GraspController::CurrentFeedback;
            c.target_force = target;
            c
        };
        let e = run_grasp_trial(&model, &object, &placement, &config).unwrap_err();
        assert!(matches!(e, SimError::InvalidGrasp { .. }), "{e}");
        assert!(e.to_string().contains("target force"), "{e}");
    }
    // Beyond the stall force of the motor at 12 V.
    let config = {
        let mut c = GraspConfig::default();
        c.controller = GraspController::CurrentFeedback;
        c.target_force = 100.0;
        c
    };
    let e = run_grasp_trial(&model, &object, &placement, &config).unwrap_err();
    assert!(
        e.to_string().contains("current-feedback finger `thumb`"),
        "{e}"
    );
    // A finger that only abducts (its joint turns about the palm normal).
    let hand = hand_kinematics::HandFile::from_toml_str(
        r#"
name = "abducting"
convention = "standard"
length_unit = "mm"
angle_unit = "deg"
mass_unit = "g"
[palm]
size = [80, 80, 20]
center = [0, 0, 0]
mass = 200
[[fingers]]
name = "wagger"
origin = { xyz = [40, 0, 0], rpy = [0, 0, 0] }
link_radius = 6
  [[fingers.joints]]
  name = "wag"
  a = 40
  lower = -30
  upper = 30
  mass = 20
"#,
        "test hand",
    )
    .unwrap()
    .to_model()
    .unwrap();
    let placement = GraspPlacement::new(&hand, &object).unwrap();
    assert_eq!(placement.flexion, vec![false]);
    let e = FingerMotors::new(&hand, &placement, 1.0, 1e-3).unwrap_err();
    assert!(e.to_string().contains("finger `wagger`"), "{e}");
    assert!(e.to_string().contains("no flexion coordinate"), "{e}");
}
