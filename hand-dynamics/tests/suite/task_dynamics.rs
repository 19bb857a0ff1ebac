//! Khatib's dynamically consistent task dynamics (`TaskDynamics`) against
//! its definitions, computed here independently with nalgebra inverses:
//! Λ = (J D⁻¹ Jᵀ)⁻¹ symmetric positive definite, J̄ = D⁻¹ Jᵀ Λ with J J̄ = 1,
//! N = 1 − J̄ J with J N = 0, N J̄ = 0, N² = N, J D⁻¹ Nᵀ = 0; the operational
//! equation Λ ẍ + μ + p = F against the forward dynamics; torques in the
//! range of Nᵀ leave the task acceleration unchanged; C_x ẋ = μ for
//! null-space-free velocities; the square case equals `operational_space`.
//!
//! Fingers: the seed finger, the five seed_hand fingers and the four Allegro
//! fingers (4 coordinates each, 3-D position task: one redundant coordinate),
//! and modular_hand's 3-coordinate thumb (square); for the full 6-D task
//! (angular rows), a 7-joint spatial chain (redundant) and a 6-joint one
//! (square).

use hand_dynamics::{
    add_passive_torques, crba, forward_dynamics, operational_space, DynamicsData, DynamicsError,
    OperationalTask, TaskDynamics, TaskSpace,
};
use hand_kinematics::{builtin, forward_kinematics, frame_jacobian, Model};
use nalgebra::{DMatrix, DVector, Matrix6xX};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::{block, pick, rel};

/// max |Λ ẍ + μ + p − F| of the task-space equation of motion at the task
/// acceleration ẍ, and the largest of the four terms (the scale).
fn task_equation_residual(task: &TaskDynamics, xdd: &DVector<f64>) -> (f64, f64) {
    let terms = [
        task.mass() * xdd,
        task.bias().clone(),
        task.gravity().clone(),
        task.force().clone(),
    ];
    let residual = &terms[0] + &terms[1] + &terms[2] - &terms[3];
    let scale = terms.iter().map(|t| t.amax()).fold(0.0, f64::max);
    (residual.amax(), scale)
}

fn allegro() -> Model {
    let path = dexhand_tests::shared_path("models/allegro_hand/allegro_hand_right.urdf")
        .unwrap_or_else(|e| panic!("{e}"));
    Model::from_urdf_file(&path).unwrap()
}

/// Every (model, finger) of the redundant cases.
fn redundant_cases() -> Vec<(Model, String)> {
    let mut cases = Vec::new();
    for model in [
        builtin::seed_finger().unwrap(),
        builtin::seed_hand().unwrap(),
        allegro(),
    ] {
        for f in model.fingers() {
            assert_eq!(f.coordinates.len(), 4, "{} {}", model.name, f.name);
            cases.push((model.clone(), f.name.clone()));
        }
    }
    assert_eq!(cases.len(), 1 + 5 + 4);
    cases
}

fn coordinates(model: &Model, finger: &str) -> Vec<usize> {
    let f = model.fingers().iter().find(|f| f.name == finger).unwrap();
    f.coordinates.clone()
}

/// The translational tip Jacobian restricted to the finger's columns,
/// computed here from hand-kinematics.
fn tip_jacobian(model: &Model, finger: &str, q: &[f64]) -> DMatrix<f64> {
    let f = model.fingers().iter().find(|f| f.name == finger).unwrap();
    let mut data = hand_kinematics::Data::new(model);
    forward_kinematics(model, &mut data, q).unwrap();
    let mut j = Matrix6xX::zeros(model.nq());
    frame_jacobian(model, &data, f.tip_frame, &mut j).unwrap();
    DMatrix::from_fn(3, f.coordinates.len(), |r, c| j[(r, f.coordinates[c])])
}

struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    tau: Vec<f64>,
}

/// A random state whose 3 × 4 tip Jacobian has σ_max / σ_min < 100.
fn regular_state(model: &Model, finger: &str, rng: &mut ChaCha8Rng) -> State {
    loop {
        let q = model.random_configuration(rng).as_slice().to_vec();
        let sv = tip_jacobian(model, finger, &q).singular_values();
        if sv.max() / sv.min() < 100.0 {
            let mut r = |s: f64| {
                (0..model.nq())
                    .map(|_| rng.random_range(-s..s))
                    .collect::<Vec<f64>>()
            };
            let qd = r(2.0);
            let tau = r(0.3);
            return State { q, qd, tau };
        }
    }
}

fn col(v: &DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v.as_slice())
}

#[test]
fn definitions_hold_on_redundant_fingers() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for (model, finger) in redundant_cases() {
        let coords = coordinates(&model, &finger);
        let mut data = DynamicsData::new(&model);
        let mut task = TaskDynamics::new(&model, &finger, TaskSpace::Translation).unwrap();
        assert_eq!(task.coordinates(), coords.as_slice());
        for case in 0..8 {
            let s = regular_state(&model, &finger, &mut rng);
            task.compute(&model, &mut data, &s.q, &s.qd, &s.tau)
                .unwrap();
            let what = format!("{} {finger} #{case}", model.name);
            let j = task.jacobian();
            assert!(
                rel(j, &tip_jacobian(&model, &finger, &s.q)) < 1e-14,
                "{what}"
            );
            let d = block(crba(&model, &mut data, &s.q).unwrap(), &coords);
            let d_inv = d.clone().try_inverse().unwrap();
            let lambda_ref = (j * &d_inv * j.transpose()).try_inverse().unwrap();
            let lambda = task.mass();
            assert_eq!(lambda, &lambda.transpose(), "{what}: Λ symmetric");
            let eig = lambda.clone().symmetric_eigen().eigenvalues;
            assert!(eig.min() > 0.0, "{what}: Λ eigenvalues {eig}");
            assert!(rel(lambda, &lambda_ref) < 1e-9, "{what}: Λ");
            let jbar_ref = &d_inv * j.transpose() * &lambda_ref;
            let jbar = task.dynamically_consistent_inverse();
            assert!(rel(jbar, &jbar_ref) < 1e-9, "{what}: J̄");
            let eye3 = DMatrix::identity(3, 3);
            assert!((j * jbar - &eye3).amax() < 1e-9, "{what}: J J̄ = 1");
            let n = task.null_space_projector();
            let eye4 = DMatrix::identity(4, 4);
            assert!(rel(n, &(&eye4 - jbar * j)) < 1e-12, "{what}: N");
            let scale_j = j.amax();
            assert!((j * n).amax() < 1e-12 * scale_j, "{what}: J N = 0");
            assert!((n * jbar).amax() < 1e-9 * jbar.amax(), "{what}: N J̄ = 0");
            assert!((n * n - n).amax() < 1e-9, "{what}: N² = N");
            assert!((n.trace() - 1.0).abs() < 1e-9, "{what}: rank N = 4 − 3");
            let consistency = j * &d_inv * n.transpose();
            assert!(
                consistency.amax() < 1e-9 * (j * &d_inv).amax(),
                "{what}: J D⁻¹ Nᵀ = 0"
            );
            // p and F are J̄ᵀ of the joint vectors.
            let g = pick(
                hand_dynamics::gravity(&model, &mut data, &s.q).unwrap(),
                &coords,
            );
            let p_ref = jbar_ref.transpose() * g;
            assert!(rel(&col(task.gravity()), &col(&p_ref)) < 1e-9, "{what}: p");
            let f_ref = jbar_ref.transpose() * pick(&s.tau, &coords);
            assert!(rel(&col(task.force()), &col(&f_ref)) < 1e-9, "{what}: F");
        }
    }
}

/// Λ ẍ + μ + p = F with ẍ = J q̈ + J̇ q̇ from the forward dynamics, at
/// arbitrary velocities (null-space motion included).
#[test]
fn operational_equation_reproduces_tip_acceleration() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for (model, finger) in redundant_cases() {
        let coords = coordinates(&model, &finger);
        let mut data = DynamicsData::new(&model);
        let mut task = TaskDynamics::new(&model, &finger, TaskSpace::Translation).unwrap();
        for case in 0..8 {
            let s = regular_state(&model, &finger, &mut rng);
            let qdd = forward_dynamics(&model, &mut data, &s.q, &s.qd, &s.tau)
                .unwrap()
                .to_vec();
            // forward_dynamics adds the passive joint torques: F sees them too.
            let mut total = s.tau.clone();
            add_passive_torques(&model, &s.qd, &mut total).unwrap();
            task.compute(&model, &mut data, &s.q, &s.qd, &total)
                .unwrap();
            let (qd_f, qdd_f) = (pick(&s.qd, &coords), pick(&qdd, &coords));
            let xdd = task.jacobian() * &qdd_f + task.jacobian_dot() * &qd_f;
            let (residual, scale) = task_equation_residual(&task, &xdd);
            assert!(
                residual <= 1e-9 * scale,
                "{} {finger} #{case}: residual {residual} of scale {scale}",
                model.name,
            );
        }
    }
}

/// Adding Nᵀ τ₀ to the torques changes q̈ but not the tip acceleration.
#[test]
fn null_space_torques_do_not_move_the_tip() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for (model, finger) in redundant_cases() {
        let coords = coordinates(&model, &finger);
        let mut data = DynamicsData::new(&model);
        let mut task = TaskDynamics::new(&model, &finger, TaskSpace::Translation).unwrap();
        let s = regular_state(&model, &finger, &mut rng);
        task.compute(&model, &mut data, &s.q, &s.qd, &s.tau)
            .unwrap();
        let tau0 = DVector::from_fn(4, |_, _| rng.random_range(-0.05..0.05));
        let projected = task.null_space_projector().transpose() * tau0;
        let mut tau2 = s.tau.clone();
        for (r, &c) in coords.iter().enumerate() {
            tau2[c] += projected[r];
        }
        let tip_acceleration = |data: &mut DynamicsData, tau: &[f64]| {
            let qdd = forward_dynamics(&model, data, &s.q, &s.qd, tau)
                .unwrap()
                .to_vec();
            let qdd_f = pick(&qdd, &coords);
            (
                task.jacobian() * &qdd_f + task.jacobian_dot() * pick(&s.qd, &coords),
                qdd_f,
            )
        };
        let (a1, qdd1) = tip_acceleration(&mut data, &s.tau);
        let (a2, qdd2) = tip_acceleration(&mut data, &tau2);
        let what = format!("{} {finger}", model.name);
        assert!((&qdd2 - &qdd1).amax() > 1e-3, "{what}: q̈ changed");
        assert!(
            (&a2 - &a1).amax() < 1e-9 * a1.amax().max((&qdd2 - &qdd1).amax()),
            "{what}: tip acceleration changed by {}",
            (&a2 - &a1).amax()
        );
    }
}

/// C_x ẋ = μ when the finger moves without null-space velocity
/// (q̇_f = J̄ ẋ); with null-space velocity μ has a part C_x does not see.
/// On Allegro: the seed fingers' tip lies on their last joint axis (d₄ along
/// it, a₄ = 0), so their null space is the spin of the tip link, which the
/// tip Jacobian and J̇ never see.
#[test]
fn coriolis_matrix_reproduces_bias_for_task_consistent_velocities() {
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let model = allegro();
    let mut data = DynamicsData::new(&model);
    for f in model.fingers() {
        let mut task = TaskDynamics::new(&model, &f.name, TaskSpace::Translation).unwrap();
        let s = regular_state(&model, &f.name, &mut rng);
        task.compute(&model, &mut data, &s.q, &s.qd, &s.tau)
            .unwrap();
        let xd = DVector::from_fn(3, |_, _| rng.random_range(-0.2..0.2));
        let qd_f = task.dynamically_consistent_inverse() * &xd;
        let mut qd = vec![0.0; model.nq()];
        for (r, &c) in f.coordinates.iter().enumerate() {
            qd[c] = qd_f[r];
        }
        task.compute(&model, &mut data, &s.q, &qd, &s.tau).unwrap();
        assert!((task.jacobian() * &qd_f - &xd).amax() < 1e-12);
        let cx_xd = task.coriolis() * &xd;
        assert!(
            (&cx_xd - task.bias()).amax() < 1e-9 * task.bias().amax(),
            "{}: C_x ẋ = {cx_xd}, μ = {}",
            f.name,
            task.bias()
        );
        // The original velocities have a null-space part: C_x J q̇ ≠ μ.
        task.compute(&model, &mut data, &s.q, &s.qd, &s.tau)
            .unwrap();
        let xd = task.jacobian() * pick(&s.qd, &f.coordinates);
        let gap = (task.coriolis() * xd - task.bias()).amax();
        assert!(
            gap > 1e-6 * task.bias().amax(),
            "{}: {gap} vs {}",
            f.name,
            task.bias()
        );
    }
}

/// m = k: the general form is the square one (J̄ = J⁻¹, N = 0, same terms).
#[test]
fn square_task_reduces_to_operational_space() {
    let model = builtin::by_name("modular_hand").unwrap();
    let mut data = DynamicsData::new(&model);
    let mut task = TaskDynamics::new(&model, "thumb", TaskSpace::Translation).unwrap();
    let exact = OperationalTask::exact("thumb", TaskSpace::Translation);
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let mut checked = 0;
    while checked < 16 {
        let q = model.random_configuration(&mut rng).as_slice().to_vec();
        let qd: Vec<f64> = (0..model.nq())
            .map(|_| rng.random_range(-2.0..2.0))
            .collect();
        let tau: Vec<f64> = (0..model.nq())
            .map(|_| rng.random_range(-0.5..0.5))
            .collect();
        let Ok(os) = operational_space(&model, &mut data, &exact, &q, &qd, &tau) else {
            continue;
        };
        let sv = os.jacobian.singular_values();
        if sv.max() / sv.min() > 100.0 {
            continue;
        }
        task.compute(&model, &mut data, &q, &qd, &tau).unwrap();
        assert!(rel(task.mass(), &os.mass) < 1e-9);
        assert!(rel(task.coriolis(), &os.coriolis) < 1e-9);
        assert!(rel(&col(task.gravity()), &col(&os.gravity)) < 1e-9);
        assert!(rel(&col(task.force()), &col(&os.force)) < 1e-9);
        let j_inv = os.jacobian.clone().try_inverse().unwrap();
        assert!(rel(task.dynamically_consistent_inverse(), &j_inv) < 1e-9);
        assert!(task.null_space_projector().amax() < 1e-9);
        let xd = &os.jacobian * pick(&qd, task.coordinates());
        assert!((&os.coriolis * xd - task.bias()).amax() < 1e-9 * task.bias().amax());
        checked += 1;
    }
}

#[test]
fn straight_seed_finger_is_rank_deficient() {
    let model = builtin::seed_finger().unwrap();
    let mut data = DynamicsData::new(&model);
    let mut task = TaskDynamics::new(&model, "finger", TaskSpace::Translation).unwrap();
    // j2 = j3 = j4 = 0: the three flexion axes are parallel and the tip
    // moves only in a plane.
    let q = [0.1, 0.0, 0.0, 0.0];
    let j = tip_jacobian(&model, "finger", &q);
    assert_eq!(j.rank(1e-12), 2);
    // The tip sits on the j4 axis: its position never depends on j4.
    assert!(j.column(3).amax() < 1e-15);
    match task.compute(&model, &mut data, &q, &[0.1; 4], &[0.0; 4]) {
        Err(DynamicsError::Singular(msg)) => {
            assert!(
                msg.contains("`finger`") && msg.contains("rank-deficient"),
                "{msg}"
            )
        }
        other => panic!("expected Singular, got {other:?}"),
    }
}

#[test]
fn bad_input_is_an_error() {
    let model = builtin::seed_finger().unwrap();
    let mut data = DynamicsData::new(&model);
    let msg = TaskDynamics::new(&model, "finger", TaskSpace::Full)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("`finger`") && msg.contains("6 rows") && msg.contains("4 coordinates"),
        "{msg}"
    );
    let msg = TaskDynamics::new(&model, "pinky", TaskSpace::Translation)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("`pinky`") && msg.contains("finger"), "{msg}");
    let mut task = TaskDynamics::new(&model, "finger", TaskSpace::Translation).unwrap();
    let (q, qd, tau) = ([0.1, 0.5, 0.4, 0.3], [0.0; 4], [0.0; 4]);
    let mut run = |q: &[f64], qd: &[f64], tau: &[f64]| {
        task.compute(&model, &mut data, q, qd, tau)
            .unwrap_err()
            .to_string()
    };
    assert!(run(&q[..3], &qd, &tau).contains("q has length"));
    assert!(run(&q, &qd[..3], &tau).contains("qd has length"));
    assert!(run(&q, &qd, &tau[..3]).contains("tau has length"));
    assert!(run(&[f64::NAN, 0.5, 0.4, 0.3], &qd, &tau).contains("q is not finite"));
    // Buffers of the seed finger used with the seed hand.
    let hand = builtin::seed_hand().unwrap();
    let mut hand_data = DynamicsData::new(&hand);
    let n = hand.nq();
    let msg = task
        .compute(
            &hand,
            &mut hand_data,
            &vec![0.3; n],
            &vec![0.0; n],
            &vec![0.0; n],
        )
        .unwrap_err()
        .to_string();
    assert!(msg.contains("`finger`") && msg.contains("20"), "{msg}");
}

/// A spatial chain of `joints` revolute joints (axes z, y, x, z, y, x, …,
/// 30 mm links of 10 g along x) ending at a fingertip 20 mm beyond the last
/// joint: with 7 joints a full 6-D task is redundant by one, with 6 square.
fn spatial_chain(joints: usize) -> Model {
    use hand_kinematics::{FrameKind, JointSpec, LinkInertia, ModelBuilder, Pose};
    use nalgebra::Vector3;
    let mut b = ModelBuilder::new(format!("chain{joints}"));
    let axes = [Vector3::z(), Vector3::y(), Vector3::x()];
    let mut parent = None;
    for j in 0..joints {
        let placement = if j == 0 {
            Pose::identity()
        } else {
            Pose::translation(0.03, 0.0, 0.0)
        };
        let mut spec =
            JointSpec::revolute(format!("j{j}"), parent, placement, axes[j % 3], -3.0, 3.0);
        spec.inertia = LinkInertia::solid_cylinder(
            0.01,
            0.005,
            Vector3::zeros(),
            Vector3::new(0.03, 0.0, 0.0),
        );
        parent = Some(b.add_joint(spec).unwrap());
    }
    let tip = b
        .add_frame(
            "tip",
            parent,
            Pose::translation(0.02, 0.0, 0.0),
            FrameKind::Fingertip,
        )
        .unwrap();
    b.add_finger("chain", tip).unwrap();
    b.build().unwrap()
}

/// The full 6-D task (angular rows included) on a 7-joint chain: the
/// definitions and the operational equation; on a 6-joint chain it is
/// `operational_space`'s full square form.
#[test]
fn full_task_on_a_redundant_spatial_chain() {
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let model = spatial_chain(7);
    let mut data = DynamicsData::new(&model);
    let mut task = TaskDynamics::new(&model, "chain", TaskSpace::Full).unwrap();
    let coords: Vec<usize> = (0..7).collect();
    let mut checked = 0;
    while checked < 16 {
        let q: Vec<f64> = (0..7).map(|_| rng.random_range(-1.5..1.5)).collect();
        let qd: Vec<f64> = (0..7).map(|_| rng.random_range(-2.0..2.0)).collect();
        let tau: Vec<f64> = (0..7).map(|_| rng.random_range(-0.05..0.05)).collect();
        task.compute(&model, &mut data, &q, &qd, &tau).unwrap();
        let j = task.jacobian().clone();
        let sv = j.singular_values();
        if sv.max() / sv.min() > 100.0 {
            continue;
        }
        let d = block(crba(&model, &mut data, &q).unwrap(), &coords);
        let d_inv = d.try_inverse().unwrap();
        let lambda_ref = (&j * &d_inv * j.transpose()).try_inverse().unwrap();
        assert!(rel(task.mass(), &lambda_ref) < 1e-9);
        assert!(task.mass().clone().cholesky().is_some());
        let n = task.null_space_projector();
        assert!((&j * n).amax() < 1e-12 * j.amax());
        assert!((n * task.dynamically_consistent_inverse()).amax() < 1e-9);
        assert!((n.trace() - 1.0).abs() < 1e-9, "rank N = 7 − 6");
        let qdd = forward_dynamics(&model, &mut data, &q, &qd, &tau)
            .unwrap()
            .to_vec();
        let (qd_v, qdd_v) = (DVector::from_vec(qd.clone()), DVector::from_vec(qdd));
        let xdd = &j * qdd_v + task.jacobian_dot() * &qd_v;
        let (residual, scale) = task_equation_residual(&task, &xdd);
        assert!(residual <= 1e-9 * scale, "{residual}");
        checked += 1;
    }

    let square = spatial_chain(6);
    let mut data = DynamicsData::new(&square);
    let mut task = TaskDynamics::new(&square, "chain", TaskSpace::Full).unwrap();
    let q = [0.3, -0.7, 0.9, 0.4, -0.5, 0.6];
    let (qd, tau) = ([0.5, -0.2, 0.1, 0.3, -0.4, 0.2], [0.01; 6]);
    let exact = OperationalTask::exact("chain", TaskSpace::Full);
    let os = operational_space(&square, &mut data, &exact, &q, &qd, &tau).unwrap();
    task.compute(&square, &mut data, &q, &qd, &tau).unwrap();
    assert!(rel(task.mass(), &os.mass) < 1e-9);
    assert!(rel(task.coriolis(), &os.coriolis) < 1e-8);
    assert!(rel(&col(task.gravity()), &col(&os.gravity)) < 1e-9);
    assert!(rel(&col(task.force()), &col(&os.force)) < 1e-9);
    assert!(task.null_space_projector().amax() < 1e-9);
}

/// Λ̇ − 2 C_x is skew-symmetric in task space too. With
/// Λ̇ = J̄ᵀ Ḋ J̄ − Λ J̇ J̄ − (Λ J̇ J̄)ᵀ and 2 C_x = 2 J̄ᵀ C J̄ − 2 Λ J̇ J̄, the
/// difference is J̄ᵀ (Ḋ − 2C) J̄ plus Λ J̇ J̄ − (Λ J̇ J̄)ᵀ, a sum of skew
/// matrices. Λ̇ comes from central differences of Λ along (q̇, q̈) with
/// h = 10⁻⁶ s, on the redundant fingers (3 task rows, 4 coordinates) and
/// on the square modular-hand thumb (D_x of the paper).
#[test]
fn task_inertia_derivative_minus_twice_coriolis_is_skew() {
    let mut cases = redundant_cases();
    cases.push((builtin::by_name("modular_hand").unwrap(), "thumb".into()));
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    for (model, finger) in cases {
        let mut data = DynamicsData::new(&model);
        let mut task = TaskDynamics::new(&model, &finger, TaskSpace::Translation).unwrap();
        for _ in 0..4 {
            let s = regular_state(&model, &finger, &mut rng);
            let qdd: Vec<f64> = (0..model.nq())
                .map(|_| rng.random_range(-1.0..1.0))
                .collect();
            let h = 1e-6;
            let at = |task: &mut TaskDynamics, data: &mut DynamicsData, dt: f64| {
                let q: Vec<f64> = (0..model.nq())
                    .map(|i| s.q[i] + dt * s.qd[i] + 0.5 * dt * dt * qdd[i])
                    .collect();
                let qd: Vec<f64> = (0..model.nq()).map(|i| s.qd[i] + dt * qdd[i]).collect();
                task.compute(&model, data, &q, &qd, &s.tau).unwrap();
                (task.mass().clone(), task.coriolis().clone())
            };
            let (plus, _) = at(&mut task, &mut data, h);
            let (minus, _) = at(&mut task, &mut data, -h);
            let (_, coriolis) = at(&mut task, &mut data, 0.0);
            let lambda_dot = (plus - minus) / (2.0 * h);
            let n = &lambda_dot - 2.0 * &coriolis;
            let asymmetry = (&n + n.transpose()).amax();
            assert!(
                asymmetry < 1e-6 * n.amax().max(lambda_dot.amax()),
                "{} {finger}: Λ̇ − 2 C_x + (Λ̇ − 2 C_x)ᵀ has entries up to {asymmetry:e} \
                 (|Λ̇ − 2C_x| up to {:e})",
                model.name,
                n.amax()
            );
        }
    }
}
