//! Operational-space terms of a fingertip, checked against their definitions,
//! against an independent closed form, and against the forward dynamics.
//!
//! The finger: `modular_hand`'s thumb, the one built-in finger with exactly 3
//! coordinates (swing, proximal, composite), so its translational Jacobian is
//! 3 × 3. It hangs off the fixed palm on its own branch, so its blocks of M and
//! C are its whole dynamics (checked below). It is singular when straight
//! (composite joint at 0: proximal and composite phalanges aligned).

use hand_dynamics::{
    add_passive_torques, coriolis_matrix, crba, forward_dynamics, gravity, operational_space,
    DynamicsData, DynamicsError, OperationalSpace, OperationalTask, TaskSpace,
};
use hand_kinematics::{builtin, forward_kinematics, frame_jacobian, Model};
use nalgebra::{DMatrix, DVector, Matrix6xX};
use rand::{Rng, SeedableRng};

use crate::common::{block, pick, rel};

const FINGER: &str = "thumb";

fn hand() -> Model {
    builtin::by_name("modular_hand").unwrap()
}

fn thumb_coordinates(model: &Model) -> Vec<usize> {
    model
        .fingers()
        .iter()
        .find(|f| f.name == FINGER)
        .unwrap()
        .coordinates
        .clone()
}

struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    tau: Vec<f64>,
}

/// A random state whose thumb Jacobian has condition number < 100 (postures
/// near the straight thumb are left to the singular tests).
fn regular_state(model: &Model, seed: u64) -> State {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let coords = thumb_coordinates(model);
    loop {
        let q = model.random_configuration(&mut rng).as_slice().to_vec();
        let j = thumb_jacobian(model, &q, &coords);
        let sv = j.singular_values();
        if sv.max() / sv.min() < 100.0 {
            let mut r = |s: f64| {
                (0..model.nq())
                    .map(|_| rng.random_range(-s..s))
                    .collect::<Vec<f64>>()
            };
            let qd = r(2.0);
            let tau = r(0.5);
            return State { q, qd, tau };
        }
    }
}

/// The 3 × 3 translational tip Jacobian, computed here from hand-kinematics.
fn thumb_jacobian(model: &Model, q: &[f64], coords: &[usize]) -> DMatrix<f64> {
    let mut data = hand_kinematics::Data::new(model);
    forward_kinematics(model, &mut data, q).unwrap();
    let tip = model
        .fingers()
        .iter()
        .find(|f| f.name == FINGER)
        .unwrap()
        .tip_frame;
    let mut j = Matrix6xX::zeros(model.nq());
    frame_jacobian(model, &data, tip, &mut j).unwrap();
    DMatrix::from_fn(3, 3, |r, c| j[(r, coords[c])])
}

fn exact(model: &Model, data: &mut DynamicsData, s: &State) -> OperationalSpace {
    let task = OperationalTask::exact(FINGER, TaskSpace::Translation);
    operational_space(model, data, &task, &s.q, &s.qd, &s.tau).unwrap()
}

#[test]
fn thumb_is_square_and_dynamically_its_own_branch() {
    let model = hand();
    let coords = thumb_coordinates(&model);
    assert_eq!(coords.len(), 3);
    let mut data = DynamicsData::new(&model);
    let s = regular_state(&model, 1);
    let m = crba(&model, &mut data, &s.q).unwrap().clone();
    let c = coriolis_matrix(&model, &mut data, &s.q, &s.qd)
        .unwrap()
        .clone();
    for &i in &coords {
        for o in (0..model.nq()).filter(|o| !coords.contains(o)) {
            assert_eq!(m[(i, o)], 0.0, "M[{i}][{o}]");
            assert_eq!(c[(i, o)], 0.0, "C[{i}][{o}]");
        }
    }
    let os = exact(&model, &mut data, &s);
    assert_eq!(os.coordinates, coords);
    assert!(rel(&os.jacobian, &thumb_jacobian(&model, &s.q, &coords)) < 1e-14);
}

#[test]
fn mass_is_spd_and_equals_inverse_of_j_dinv_jt() {
    let model = hand();
    let coords = thumb_coordinates(&model);
    let mut data = DynamicsData::new(&model);
    for seed in 0..64 {
        let s = regular_state(&model, seed);
        let os = exact(&model, &mut data, &s);
        let dx = &os.mass;
        assert_eq!(dx, &dx.transpose(), "seed {seed}: D_x symmetric");
        let eig = dx.clone().symmetric_eigen().eigenvalues;
        assert!(eig.min() > 0.0, "seed {seed}: D_x eigenvalues {eig}");
        let d = block(crba(&model, &mut data, &s.q).unwrap(), &coords);
        let j = &os.jacobian;
        let lambda_inv = j * d.try_inverse().unwrap() * j.transpose();
        let reference = lambda_inv.try_inverse().unwrap();
        assert!(
            rel(dx, &reference) < 1e-9,
            "seed {seed}: {}",
            rel(dx, &reference)
        );
    }
}

#[test]
fn definitions_hold() {
    let model = hand();
    let coords = thumb_coordinates(&model);
    let mut data = DynamicsData::new(&model);
    for seed in 100..164 {
        let s = regular_state(&model, seed);
        let os = exact(&model, &mut data, &s);
        let d = block(crba(&model, &mut data, &s.q).unwrap(), &coords);
        let c = block(
            coriolis_matrix(&model, &mut data, &s.q, &s.qd).unwrap(),
            &coords,
        );
        let g = pick(gravity(&model, &mut data, &s.q).unwrap(), &coords);
        let (j, jd) = (&os.jacobian, &os.jacobian_dot);
        let jt = j.transpose();
        let as_mat = |v: &DVector<f64>| DMatrix::from_column_slice(v.len(), 1, v.as_slice());
        assert!(
            rel(&(&jt * &os.mass * j), &d) < 1e-10,
            "seed {seed}: JᵀD_xJ = D"
        );
        let c_ref = &c - &d * j.clone().try_inverse().unwrap() * jd;
        assert!(
            rel(&(&jt * &os.coriolis * j), &c_ref) < 1e-9,
            "seed {seed}: C_x"
        );
        assert!(rel(&as_mat(&(&jt * &os.gravity)), &as_mat(&g)) < 1e-10);
        let tau = pick(&s.tau, &coords);
        assert!(rel(&as_mat(&(&jt * &os.force)), &as_mat(&tau)) < 1e-10);
    }
}

/// J̇ against a central difference of J along q̇, so that the operational
/// equation below does not rest on hand-kinematics' J̇ alone.
#[test]
fn jacobian_dot_matches_finite_difference() {
    let model = hand();
    let coords = thumb_coordinates(&model);
    let mut data = DynamicsData::new(&model);
    let s = regular_state(&model, 7);
    let os = exact(&model, &mut data, &s);
    let h = 1e-6;
    let shifted = |sign: f64| {
        let q: Vec<f64> =
            s.q.iter()
                .zip(&s.qd)
                .map(|(q, v)| q + sign * h * v)
                .collect();
        thumb_jacobian(&model, &q, &coords)
    };
    let fd = (shifted(1.0) - shifted(-1.0)) / (2.0 * h);
    assert!(
        rel(&os.jacobian_dot, &fd) < 1e-6,
        "{}",
        rel(&os.jacobian_dot, &fd)
    );
}

#[test]
fn operational_equation_reproduces_task_acceleration() {
    let model = hand();
    let coords = thumb_coordinates(&model);
    let mut data = DynamicsData::new(&model);
    for seed in 200..264 {
        let s = regular_state(&model, seed);
        let qdd = forward_dynamics(&model, &mut data, &s.q, &s.qd, &s.tau)
            .unwrap()
            .to_vec();
        // forward_dynamics adds the passive joint torques: F_x sees them too.
        let mut total = s.tau.clone();
        add_passive_torques(&model, &s.qd, &mut total).unwrap();
        let state = State { tau: total, ..s };
        let os = exact(&model, &mut data, &state);
        let (qd_f, qdd_f) = (pick(&state.qd, &coords), pick(&qdd, &coords));
        let xd = &os.jacobian * &qd_f;
        let xdd = &os.jacobian * &qdd_f + &os.jacobian_dot * &qd_f;
        let terms = [
            &os.mass * &xdd,
            &os.coriolis * &xd,
            os.gravity.clone(),
            os.force.clone(),
        ];
        let residual = &terms[0] + &terms[1] + &terms[2] - &terms[3];
        let scale = terms.iter().map(|t| t.amax()).fold(0.0, f64::max);
        assert!(
            residual.amax() <= 1e-9 * scale,
            "seed {seed}: residual {} of scale {scale}",
            residual.amax()
        );
    }
}

fn straight_thumb(model: &Model) -> State {
    State {
        q: vec![0.0; model.nq()],
        qd: (0..model.nq()).map(|i| 0.3 - 0.1 * i as f64).collect(),
        tau: vec![0.05; model.nq()],
    }
}

#[test]
fn straight_thumb_is_singular_for_the_exact_form() {
    let model = hand();
    let mut data = DynamicsData::new(&model);
    let s = straight_thumb(&model);
    let task = OperationalTask::exact(FINGER, TaskSpace::Translation);
    match operational_space(&model, &mut data, &task, &s.q, &s.qd, &s.tau) {
        Err(DynamicsError::Singular(msg)) => assert!(msg.contains("`thumb`"), "{msg}"),
        other => panic!("expected Singular, got {other:?}"),
    }
}

#[test]
fn damped_form_is_finite_at_the_singularity_and_exact_in_the_limit() {
    let model = hand();
    let mut data = DynamicsData::new(&model);
    let s = straight_thumb(&model);
    let lambda = 1e-3;
    let task = OperationalTask::damped(FINGER, TaskSpace::Translation, lambda);
    let os = operational_space(&model, &mut data, &task, &s.q, &s.qd, &s.tau).unwrap();
    let all = os
        .mass
        .iter()
        .chain(os.coriolis.iter())
        .chain(os.gravity.iter())
        .chain(os.force.iter());
    assert!(all.clone().all(|v| v.is_finite()));
    // ‖J_λ⁺‖ ≤ 1/(2λ), so |F_x| ≤ |τ_f| / (2λ).
    let tau_norm = (3.0f64).sqrt() * 0.05;
    assert!(os.force.norm() <= tau_norm / (2.0 * lambda) * (1.0 + 1e-12));
    assert!(os.mass.norm() > 0.0);

    // Where J is regular, λ → 0 gives back the exact terms.
    let r = regular_state(&model, 3);
    let ex = exact(&model, &mut data, &r);
    let small = OperationalTask::damped(FINGER, TaskSpace::Translation, 1e-7);
    let dm = operational_space(&model, &mut data, &small, &r.q, &r.qd, &r.tau).unwrap();
    assert!(
        rel(&dm.mass, &ex.mass) < 1e-6,
        "{}",
        rel(&dm.mass, &ex.mass)
    );
    assert!(rel(&dm.coriolis, &ex.coriolis) < 1e-6);
    let col = |v: &DVector<f64>| DMatrix::from_column_slice(3, 1, v.as_slice());
    assert!(rel(&col(&dm.gravity), &col(&ex.gravity)) < 1e-6);
    assert!(rel(&col(&dm.force), &col(&ex.force)) < 1e-6);
    // …and a large λ really damps: D_x differs from the exact one.
    let big = OperationalTask::damped(FINGER, TaskSpace::Translation, 0.05);
    let db = operational_space(&model, &mut data, &big, &r.q, &r.qd, &r.tau).unwrap();
    assert!(rel(&db.mass, &ex.mass) > 1e-2);
}

#[test]
fn bad_input_is_an_error() {
    let model = hand();
    let mut data = DynamicsData::new(&model);
    let s = regular_state(&model, 5);
    let ok = OperationalTask::exact(FINGER, TaskSpace::Translation);
    let mut run = |task: &OperationalTask, q: &[f64], qd: &[f64], tau: &[f64]| {
        operational_space(&model, &mut data, task, q, qd, tau)
            .unwrap_err()
            .to_string()
    };
    let short = &s.q[..s.q.len() - 1];
    assert!(run(&ok, short, &s.qd, &s.tau).contains("q has length"));
    assert!(run(&ok, &s.q, short, &s.tau).contains("qd has length"));
    assert!(run(&ok, &s.q, &s.qd, short).contains("tau has length"));
    let mut nan = s.qd.clone();
    nan[1] = f64::NAN;
    assert!(run(&ok, &s.q, &nan, &s.tau).contains("qd is not finite"));
    let mut nan_q = s.q.clone();
    nan_q[0] = f64::NAN;
    assert!(run(&ok, &nan_q, &s.qd, &s.tau).contains("q is not finite"));

    let unknown = OperationalTask::exact("pinky", TaskSpace::Translation);
    let msg = run(&unknown, &s.q, &s.qd, &s.tau);
    assert!(msg.contains("`pinky`") && msg.contains("thumb"), "{msg}");
    let index = OperationalTask::exact("index", TaskSpace::Translation);
    let msg = run(&index, &s.q, &s.qd, &s.tau);
    assert!(msg.contains("`index`") && msg.contains("3 × 2"), "{msg}");
    let full = OperationalTask::exact(FINGER, TaskSpace::Full);
    let msg = run(&full, &s.q, &s.qd, &s.tau);
    assert!(msg.contains("`thumb`") && msg.contains("6 × 3"), "{msg}");
    for lambda in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let task = OperationalTask::damped(FINGER, TaskSpace::Translation, lambda);
        let msg = run(&task, &s.q, &s.qd, &s.tau);
        assert!(
            msg.contains("damping λ of finger `thumb`"),
            "{lambda}: {msg}"
        );
    }
}
