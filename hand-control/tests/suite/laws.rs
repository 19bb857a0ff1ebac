//! Each control law against an independent evaluation of its formula:
//! M, C, G from CRBA, the Coriolis matrix and gravity instead of RNEA,
//! fingertip forces through RNEA with external wrenches instead of the
//! Jacobian transpose, task accelerations from forward dynamics.

use crate::common;

use crate::common::{load, posture_inside, without_passive_torques};
use hand_control::{
    CartesianImpedance, CartesianImpedanceConfig, ComputedTorque, ControlError, Controller,
    HybridPostureForce, InputError, OperationalSpaceConfig, OperationalSpaceControl, Reference,
    State,
};
use hand_dynamics::{
    coriolis_matrix, crba, forward_dynamics, gravity, rnea_with_wrenches, DynamicsData,
    ExternalWrench,
};
use hand_kinematics::{
    forward_kinematics, forward_kinematics_velocity, frame_jacobian, frame_jacobian_time_variation,
    Model,
};
use nalgebra::{DVector, Matrix6xX, Vector3};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_velocity(model: &Model, rng: &mut ChaCha8Rng) -> Vec<f64> {
    (0..model.nq())
        .map(|_| rng.random_range(-1.0..1.0))
        .collect()
}

fn random_reference(model: &Model, rng: &mut ChaCha8Rng) -> Reference {
    let q = posture_inside(model, rng, 0.1);
    let mut reference = Reference::hold(model, &q).unwrap();
    reference.qd = random_velocity(model, rng);
    reference.qdd = random_velocity(model, rng);
    for tip in &mut reference.tips {
        tip.position += Vector3::from_fn(|_, _| rng.random_range(-0.01..0.01));
        tip.velocity = Vector3::from_fn(|_, _| rng.random_range(-0.1..0.1));
        tip.acceleration = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
        tip.force = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
    }
    reference
}

/// Σ_f J_fᵀ F_f = G(q) − RNEA(q, 0, 0; F) (RNEA subtracts the external
/// wrenches), a path that never forms a Jacobian.
fn tip_force_torques(model: &Model, q: &[f64], forces: &[Vector3<f64>]) -> DVector<f64> {
    let mut data = DynamicsData::new(model);
    let zero = vec![0.0; model.nq()];
    let wrenches: Vec<ExternalWrench> = model
        .fingers()
        .iter()
        .zip(forces)
        .map(|(f, force)| ExternalWrench {
            frame: f.tip_frame,
            force: *force,
            torque: Vector3::zeros(),
        })
        .collect();
    let g = DVector::from_column_slice(gravity(model, &mut data, q).unwrap());
    let with = DVector::from_column_slice(
        rnea_with_wrenches(model, &mut data, q, &zero, &zero, &wrenches).unwrap(),
    );
    g - with
}

fn torque_of(
    control: &mut dyn Controller,
    model: &Model,
    q: &[f64],
    qd: &[f64],
    reference: &Reference,
) -> DVector<f64> {
    let mut data = DynamicsData::new(model);
    let mut tau = vec![0.0; model.nq()];
    control
        .torque(
            model,
            &mut data,
            &State::new(0.0, q, qd),
            reference,
            &mut tau,
        )
        .unwrap();
    DVector::from_vec(tau)
}

/// Sᵀ (b θ̇ + τ_f sgn θ̇): the torque that holds the joints' viscous damping
/// and Coulomb friction at q̇, joint by joint (θ̇_j = r_j q̇_c).
fn joint_friction_and_damping(model: &Model, qd: &[f64]) -> DVector<f64> {
    let mut tau = DVector::zeros(model.nq());
    for joint in model.joints() {
        let (c, r) = (joint.coupling.coordinate, joint.coupling.ratio);
        let rate = r * qd[c];
        let d = joint.dynamics;
        tau[c] += r * (d.damping * rate + d.friction * rate.signum() * f64::from(rate != 0.0));
    }
    tau
}

fn close(a: &DVector<f64>, b: &DVector<f64>, tol: f64) -> bool {
    (a - b).amax() <= tol * (1.0 + b.amax())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn computed_torque_is_m_qdd_des_plus_c_qd_plus_g_plus_jt_f(
        index in 0..common::MODELS.len(),
        seed in any::<u64>(),
    ) {
        let model = load(common::MODELS[index]);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = model.nq();
        let kp: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..500.0)).collect();
        let kd: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..50.0)).collect();
        let q = posture_inside(&model, &mut rng, 0.0);
        let qd = random_velocity(&model, &mut rng);
        let reference = random_reference(&model, &mut rng);
        let mut control = ComputedTorque::new(&model, &kp, &kd).unwrap();
        let tau = torque_of(&mut control, &model, &q, &qd, &reference);

        let mut data = DynamicsData::new(&model);
        let m = crba(&model, &mut data, &q).unwrap().clone();
        let c = coriolis_matrix(&model, &mut data, &q, &qd).unwrap().clone();
        let g = DVector::from_column_slice(gravity(&model, &mut data, &q).unwrap());
        let qdd_des = DVector::from_fn(n, |i, _| {
            reference.qdd[i] + kd[i] * (reference.qd[i] - qd[i]) + kp[i] * (reference.q[i] - q[i])
        });
        let forces: Vec<Vector3<f64>> = reference.tips.iter().map(|t| t.force).collect();
        let expected = m * qdd_des + c * DVector::from_column_slice(&qd) + g
            + joint_friction_and_damping(&model, &qd)
            + tip_force_torques(&model, &q, &forces);
        prop_assert!(close(&tau, &expected, 1e-10), "{}: {tau} vs {expected}", model.name);
    }

    #[test]
    fn hybrid_is_jt_fd_plus_pd(index in 0..common::MODELS.len(), seed in any::<u64>()) {
        let model = load(common::MODELS[index]);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = model.nq();
        let kp: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..2.0)).collect();
        let kd: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..0.1)).collect();
        let q = posture_inside(&model, &mut rng, 0.0);
        let qd = random_velocity(&model, &mut rng);
        let reference = random_reference(&model, &mut rng);
        let gravity_compensation = rng.random_bool(0.5);
        let mut control = HybridPostureForce::new(&model, &kp, &kd, gravity_compensation).unwrap();
        let tau = torque_of(&mut control, &model, &q, &qd, &reference);
        let forces: Vec<Vector3<f64>> = reference.tips.iter().map(|t| t.force).collect();
        let mut expected = tip_force_torques(&model, &q, &forces);
        for i in 0..n {
            expected[i] += kp[i] * (reference.q[i] - q[i]) + kd[i] * (reference.qd[i] - qd[i]);
        }
        if gravity_compensation {
            let mut data = DynamicsData::new(&model);
            expected += DVector::from_column_slice(gravity(&model, &mut data, &q).unwrap());
        }
        prop_assert!(close(&tau, &expected, 1e-10), "{}: {tau} vs {expected}", model.name);
    }

    #[test]
    fn impedance_is_g_plus_jt_of_the_spring_damper_force(
        index in 0..common::MODELS.len(),
        seed in any::<u64>(),
    ) {
        let model = load(common::MODELS[index]);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let q = posture_inside(&model, &mut rng, 0.0);
        let qd = random_velocity(&model, &mut rng);
        let reference = random_reference(&model, &mut rng);
        let mut config = CartesianImpedanceConfig::uniform(&model, 0.0, 0.0);
        for f in 0..model.fingers().len() {
            config.stiffness[f] = Vector3::from_fn(|_, _| rng.random_range(0.0..500.0));
            config.damping[f] = Vector3::from_fn(|_, _| rng.random_range(0.0..5.0));
        }
        let mut control = CartesianImpedance::new(&model, config.clone()).unwrap();
        let tau = torque_of(&mut control, &model, &q, &qd, &reference);
        // x by forward kinematics, ẋ by central differences of x along q̇.
        let mut kin = hand_kinematics::Data::new(&model);
        let tip = |kin: &mut hand_kinematics::Data, q: &[f64], f: usize| {
            forward_kinematics(&model, kin, q).unwrap();
            kin.frame_poses[model.fingers()[f].tip_frame].translation.vector
        };
        let h = 1e-6;
        let plus: Vec<f64> = q.iter().zip(&qd).map(|(q, v)| q + h * v).collect();
        let minus: Vec<f64> = q.iter().zip(&qd).map(|(q, v)| q - h * v).collect();
        let forces: Vec<Vector3<f64>> = (0..model.fingers().len())
            .map(|f| {
                let x = tip(&mut kin, &q, f);
                let xd = (tip(&mut kin, &plus, f) - tip(&mut kin, &minus, f)) / (2.0 * h);
                let r = &reference.tips[f];
                config.stiffness[f].component_mul(&(r.position - x))
                    + config.damping[f].component_mul(&(r.velocity - xd))
                    + r.force
            })
            .collect();
        let mut data = DynamicsData::new(&model);
        let expected = DVector::from_column_slice(gravity(&model, &mut data, &q).unwrap())
            + tip_force_torques(&model, &q, &forces);
        prop_assert!(close(&tau, &expected, 1e-7), "{}: {tau} vs {expected}", model.name);
    }

    #[test]
    fn impedance_posture_term_exerts_no_static_fingertip_force(seed in any::<u64>()) {
        // The seed hand's fingers have four coordinates for a 3-D task.
        let model = load("seed_hand");
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let q = posture_inside(&model, &mut rng, 0.05);
        let qd = random_velocity(&model, &mut rng);
        let reference = random_reference(&model, &mut rng);
        let plain = CartesianImpedanceConfig::uniform(&model, 200.0, 2.0);
        let mut with_posture = plain.clone();
        with_posture.null_stiffness = vec![rng.random_range(0.1..2.0); model.nq()];
        with_posture.null_damping = vec![rng.random_range(0.0..0.1); model.nq()];
        let tau_plain = torque_of(&mut CartesianImpedance::new(&model, plain).unwrap(),
            &model, &q, &qd, &reference);
        let tau_posture = torque_of(&mut CartesianImpedance::new(&model, with_posture).unwrap(),
            &model, &q, &qd, &reference);
        let difference = &tau_posture - &tau_plain;
        prop_assert!(difference.amax() > 1e-6, "the posture term vanished");
        let mut kin = hand_kinematics::Data::new(&model);
        forward_kinematics(&model, &mut kin, &q).unwrap();
        let mut j = Matrix6xX::zeros(model.nq());
        for finger in model.fingers() {
            frame_jacobian(&model, &kin, finger.tip_frame, &mut j).unwrap();
            let j_lin = j.rows(0, 3);
            let jjt = j_lin * j_lin.transpose();
            // (J Jᵀ)⁻¹ J τ_n: the static tip force of the posture torque,
            // λ² (J Jᵀ)⁻¹ (J Jᵀ + λ²)⁻¹ J τ₀ with the regularisation λ².
            let force = jjt.clone().try_inverse().unwrap() * (j_lin * &difference);
            let sigma2 = jjt.symmetric_eigenvalues().min();
            let bound = 1e-9 * difference.norm() / j_lin.norm()
                + 2.0 * hand_control::NULL_SPACE_REGULARISATION / (sigma2 * sigma2)
                    * j_lin.norm() * difference.norm();
            prop_assert!(force.norm() < bound,
                "finger {}: static force {force} (bound {bound:e}, σ² {sigma2:e})", finger.name);
        }
    }

    #[test]
    fn operational_space_gives_the_commanded_tip_acceleration(
        index in 0..common::MODELS.len(),
        seed in any::<u64>(),
    ) {
        let model = without_passive_torques(&load(common::MODELS[index]));
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let q = posture_inside(&model, &mut rng, 0.1);
        let qd = random_velocity(&model, &mut rng);
        let mut reference = random_reference(&model, &mut rng);
        // Free motion: no force set-point (it would add Λ⁻¹ F_d).
        reference.tips.iter_mut().for_each(|t| t.force = Vector3::zeros());
        let (omega, kn) = (rng.random_range(5.0..30.0), rng.random_range(0.0..1.0));
        let config = OperationalSpaceConfig::for_model(&model, omega, kn, 0.1 * kn);
        let fingers = config.fingers.clone();
        let mut control = match OperationalSpaceControl::new(&model, config) {
            Ok(c) => c,
            // A finger at a singular posture has no task inertia.
            Err(ControlError::Dynamics(hand_dynamics::DynamicsError::Singular(_))) => return Ok(()),
            Err(e) => panic!("{e}"),
        };
        let mut data = DynamicsData::new(&model);
        let mut tau = vec![0.0; model.nq()];
        match control.torque(&model, &mut data, &State::new(0.0, &q, &qd), &reference, &mut tau) {
            Ok(()) => {}
            Err(ControlError::Dynamics(hand_dynamics::DynamicsError::Singular(_))) => return Ok(()),
            Err(e) => panic!("{e}"),
        }
        let qdd = DVector::from_column_slice(forward_dynamics(&model, &mut data, &q, &qd, &tau).unwrap());
        let mut kin = hand_kinematics::Data::new(&model);
        forward_kinematics_velocity(&model, &mut kin, &q, &qd).unwrap();
        let (mut j, mut jd) = (Matrix6xX::zeros(model.nq()), Matrix6xX::zeros(model.nq()));
        let v = DVector::from_column_slice(&qd);
        for name in &fingers {
            let f = model.fingers().iter().position(|f| &f.name == name).unwrap();
            let frame = model.fingers()[f].tip_frame;
            frame_jacobian(&model, &kin, frame, &mut j).unwrap();
            frame_jacobian_time_variation(&model, &kin, frame, &mut jd).unwrap();
            let x = kin.frame_poses[frame].translation.vector;
            let xd: Vector3<f64> = (j.rows(0, 3) * &v).fixed_rows::<3>(0).into();
            let xdd: Vector3<f64> = (j.rows(0, 3) * &qdd + jd.rows(0, 3) * &v).fixed_rows::<3>(0).into();
            let r = &reference.tips[f];
            let command = r.acceleration
                + (r.velocity - xd) * 2.0 * omega
                + (r.position - x) * omega * omega;
            prop_assert!((xdd - command).norm() < 1e-7 * (1.0 + command.norm()),
                "{} finger {name}: ẍ {xdd} vs ẍ* {command}", model.name);
        }
    }
}

/// Computed torque on a plant with viscous joint damping, rotor armature
/// and Coulomb friction (b_j = 5 s⁻¹ · M_jj, the light distal joints of a
/// real hand): the law's model terms cancel them, so a set-point at 40 % of
/// every range is reached within 1e-4 rad in 1 s with gravity on; the same
/// law on the model without damping and friction misses it.
#[test]
fn computed_torque_cancels_the_plants_damping_and_friction() {
    let undamped = without_passive_torques(&load("seed_hand"));
    let n = undamped.nq();
    let mut data = DynamicsData::new(&undamped);
    let start = undamped.neutral().as_slice().to_vec();
    let m = crba(&undamped, &mut data, &start).unwrap().clone();
    let mut plant = undamped.clone();
    for j in 0..plant.nj() {
        let joint = &plant.joints()[j];
        let c = joint.coupling.coordinate;
        let mut dynamics = joint.dynamics;
        dynamics.damping = 5.0 * m[(c, c)];
        dynamics.friction = 1e-3;
        dynamics.armature = 0.2 * m[(c, c)];
        plant.set_joint_dynamics(j, dynamics).unwrap();
    }
    let target: Vec<f64> = plant
        .coordinates()
        .iter()
        .map(|c| {
            let (lo, hi) = (c.limits.lower.max(-1.5), c.limits.upper.min(1.5));
            lo + 0.4 * (hi - lo)
        })
        .collect();
    let run = |law_model: &Model| -> f64 {
        let mut law = ComputedTorque::critically_damped(&plant, 30.0).unwrap();
        let reference = Reference::hold(&plant, &target).unwrap();
        let mut data = DynamicsData::new(&plant);
        let mut sim =
            hand_dynamics::Simulator::new(plant.clone(), hand_dynamics::IntegratorKind::Rk4, 1e-4)
                .unwrap();
        sim.set_state(&start, &vec![0.0; n]).unwrap();
        let run = sim
            .try_run(1.0, |t, q, qd, tau| {
                law.torque(law_model, &mut data, &State::new(t, q, qd), &reference, tau)
            })
            .unwrap();
        let last = run.q.last().unwrap();
        last.iter()
            .zip(&target)
            .fold(0.0, |e, (q, t)| f64::max(e, (q - t).abs()))
    };
    let compensated = run(&plant);
    let blind = run(&without_passive_torques(&plant));
    eprintln!("error after 1 s: {compensated:.2e} rad compensated, {blind:.2e} rad blind");
    assert!(compensated < 1e-4, "{compensated}");
    assert!(blind > 10.0 * compensated.max(1e-6), "{blind}");
}

/// τ += J_linᵀ F equals G − RNEA(q, 0, 0; F) at the seed finger's tip, and
/// a τ of the wrong length is a dimension error instead of a truncated sum.
#[test]
fn the_jacobian_transpose_force_matches_rnea_and_refuses_a_short_tau() {
    let model = load("seed_finger");
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let q = posture_inside(&model, &mut rng, 0.1);
    let mut kinematics = hand_kinematics::Data::new(&model);
    forward_kinematics(&model, &mut kinematics, &q).unwrap();
    let mut jacobian = Matrix6xX::zeros(model.nq());
    let tip = model.fingers()[0].tip_frame;
    frame_jacobian(&model, &kinematics, tip, &mut jacobian).unwrap();
    let force = Vector3::new(0.3, -0.7, 1.1);
    let mut tau = vec![0.0; model.nq()];
    hand_control::add_transpose_force(&jacobian, &force, &mut tau).unwrap();
    let expected = tip_force_torques(&model, &q, &[force]);
    for (a, b) in tau.iter().zip(expected.iter()) {
        assert!((a - b).abs() < 1e-12, "{tau:?} against {expected}");
    }
    let mut short = vec![0.0; model.nq() - 1];
    let err = hand_control::add_transpose_force(&jacobian, &force, &mut short).unwrap_err();
    assert!(
        matches!(&err, ControlError::Input(InputError::LengthMismatch { what, .. }) if what == "tau"),
        "{err}"
    );
}
