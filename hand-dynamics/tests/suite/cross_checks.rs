//! The dynamics algorithms checked against each other, against finite
//! differences and against closed forms, on every built-in model.

use hand_dynamics::{
    aba, coriolis_matrix, crba, forward_dynamics, gravity, kinetic_energy, nonlinear_effects,
    potential_energy, rnea, rnea_with_wrenches, DynamicsData, ExternalWrench,
};
use hand_kinematics::Pose;
use hand_kinematics::{builtin, frame_jacobian, JointSpec, LinkInertia, Model, ModelBuilder};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix6xX, Vector3};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};

use dexhand_tests::TEST_MODELS as MODELS;

/// A built-in model, or a real hand from `shared/models` beside the checkout.
fn load(name: &str) -> Model {
    let source = dexhand_tests::model_source(name).unwrap_or_else(|e| panic!("{e}"));
    builtin::load(&source).unwrap()
}

struct State {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
}

fn random_state(model: &Model, seed: u64) -> State {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let q = model.random_configuration(&mut rng).as_slice().to_vec();
    let mut r = || {
        (0..model.nq())
            .map(|_| rng.random_range(-2.0..2.0))
            .collect::<Vec<f64>>()
    };
    let v = r();
    let a = r();
    State { q, v, a }
}

fn mass_matrix(model: &Model, data: &mut DynamicsData, q: &[f64]) -> DMatrix<f64> {
    crba(model, data, q).unwrap().clone()
}

fn scale(m: &DMatrix<f64>) -> f64 {
    m.abs().max().max(1e-12)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn rnea_equals_m_qdd_plus_c_qd_plus_g(model_index in 0..MODELS.len(), seed in any::<u64>()) {
        let model = load(MODELS[model_index]);
        let mut data = DynamicsData::new(&model);
        let s = random_state(&model, seed);
        let tau = DVector::from_column_slice(rnea(&model, &mut data, &s.q, &s.v, &s.a).unwrap());
        let m = mass_matrix(&model, &mut data, &s.q);
        let c = coriolis_matrix(&model, &mut data, &s.q, &s.v).unwrap().clone();
        let g = DVector::from_column_slice(gravity(&model, &mut data, &s.q).unwrap());
        let expected = &m * DVector::from_column_slice(&s.a) + &c * DVector::from_column_slice(&s.v) + &g;
        let err = (&tau - &expected).abs().max() / tau.abs().max().max(1e-9);
        prop_assert!(err < 1e-10, "{}: relative error {err:e}", model.name);
        let nle = DVector::from_column_slice(nonlinear_effects(&model, &mut data, &s.q, &s.v).unwrap());
        let err = (&nle - (&c * DVector::from_column_slice(&s.v) + &g)).abs().max() / nle.abs().max().max(1e-9);
        prop_assert!(err < 1e-10, "{}: nle relative error {err:e}", model.name);
    }

    #[test]
    fn mass_matrix_is_symmetric_positive_definite(model_index in 0..MODELS.len(), seed in any::<u64>()) {
        let model = load(MODELS[model_index]);
        let mut data = DynamicsData::new(&model);
        let s = random_state(&model, seed);
        let m = mass_matrix(&model, &mut data, &s.q);
        prop_assert!((&m - m.transpose()).abs().max() <= 1e-15 * scale(&m));
        let eigen = m.clone().symmetric_eigen();
        prop_assert!(eigen.eigenvalues.min() > 0.0, "{}: λ_min = {}", model.name, eigen.eigenvalues.min());
        // ½ q̇ᵀ M q̇ is the kinetic energy.
        let v = DVector::from_column_slice(&s.v);
        let t = kinetic_energy(&model, &mut data, &s.q, &s.v).unwrap();
        prop_assert!((t - 0.5 * v.dot(&(&m * &v))).abs() <= 1e-12 * t.abs().max(1e-12));
    }

    #[test]
    fn forward_dynamics_inverts_inverse_dynamics(model_index in 0..MODELS.len(), seed in any::<u64>()) {
        let model = load(MODELS[model_index]);
        let mut data = DynamicsData::new(&model);
        let s = random_state(&model, seed);
        let tau = rnea(&model, &mut data, &s.q, &s.v, &s.a).unwrap().to_vec();
        let qdd = forward_dynamics(&model, &mut data, &s.q, &s.v, &tau).unwrap().to_vec();
        let err = qdd.iter().zip(&s.a).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        prop_assert!(err < 1e-8, "{}: |q̈ − q̈_ref| = {err:e}", model.name);
        if !model.has_couplings() {
            // ABA against M⁻¹(τ − C q̇ − G) formed independently.
            let qdd_aba = DVector::from_column_slice(aba(&model, &mut data, &s.q, &s.v, &tau).unwrap());
            let m = mass_matrix(&model, &mut data, &s.q);
            let nle = DVector::from_column_slice(nonlinear_effects(&model, &mut data, &s.q, &s.v).unwrap());
            let reference = m.cholesky().unwrap().solve(&(DVector::from_column_slice(&tau) - nle));
            let err = (&qdd_aba - &reference).abs().max() / reference.abs().max().max(1e-9);
            prop_assert!(err < 1e-9, "{}: ABA relative error {err:e}", model.name);
        }
    }

    #[test]
    fn m_dot_minus_two_c_is_skew_symmetric(model_index in 0..MODELS.len(), seed in any::<u64>()) {
        let model = load(MODELS[model_index]);
        let mut data = DynamicsData::new(&model);
        let s = random_state(&model, seed);
        let h = 1e-6;
        let shifted = |sign: f64| -> Vec<f64> { s.q.iter().zip(&s.v).map(|(q, v)| q + sign * h * v).collect() };
        let m_dot = (mass_matrix(&model, &mut data, &shifted(1.0)) - mass_matrix(&model, &mut data, &shifted(-1.0))) / (2.0 * h);
        let c = coriolis_matrix(&model, &mut data, &s.q, &s.v).unwrap().clone();
        let n = &m_dot - &c * 2.0;
        let err = (&n + n.transpose()).abs().max() / scale(&c);
        prop_assert!(err < 1e-6, "{}: |N + Nᵀ| / |C| = {err:e}", model.name);
    }

    #[test]
    fn gravity_is_the_gradient_of_the_potential(model_index in 0..MODELS.len(), seed in any::<u64>()) {
        let model = load(MODELS[model_index]);
        let mut data = DynamicsData::new(&model);
        let s = random_state(&model, seed);
        let g = gravity(&model, &mut data, &s.q).unwrap().to_vec();
        for i in 0..model.nq() {
            let h = 1e-6;
            let mut qp = s.q.clone();
            let mut qm = s.q.clone();
            qp[i] += h;
            qm[i] -= h;
            let dv = (potential_energy(&model, &mut data, &qp).unwrap() - potential_energy(&model, &mut data, &qm).unwrap()) / (2.0 * h);
            prop_assert!((dv - g[i]).abs() < 1e-8, "{}: ∂V/∂q[{i}] = {dv}, G = {}", model.name, g[i]);
        }
    }

    #[test]
    fn external_wrenches_enter_as_minus_j_transpose_f(model_index in 0..MODELS.len(), seed in any::<u64>()) {
        let model = load(MODELS[model_index]);
        let mut data = DynamicsData::new(&model);
        let s = random_state(&model, seed);
        let tip = model.fingers()[0].tip_frame;
        let wrench = ExternalWrench { frame: tip, force: Vector3::new(0.3, -1.2, 2.0), torque: Vector3::new(0.01, 0.02, -0.03) };
        let free = DVector::from_column_slice(rnea(&model, &mut data, &s.q, &s.v, &s.a).unwrap());
        let loaded = DVector::from_column_slice(rnea_with_wrenches(&model, &mut data, &s.q, &s.v, &s.a, &[wrench]).unwrap());
        let mut jac = Matrix6xX::zeros(model.nq());
        hand_kinematics::forward_kinematics(&model, &mut data.kinematics, &s.q).unwrap();
        frame_jacobian(&model, &data.kinematics, tip, &mut jac).unwrap();
        let f = nalgebra::Vector6::new(0.3, -1.2, 2.0, 0.01, 0.02, -0.03);
        let expected = &free - jac.transpose() * f;
        prop_assert!((&loaded - &expected).abs().max() < 1e-12, "{}", model.name);
    }
}

#[test]
fn coupled_dynamics_are_the_reduced_dynamics_of_the_free_finger() {
    // M_r = Sᵀ M S and G_r = Sᵀ G with θ = S q.
    let coupled = builtin::seed_finger_coupled().unwrap();
    let free = builtin::seed_finger().unwrap();
    let (mut dc, mut df) = (DynamicsData::new(&coupled), DynamicsData::new(&free));
    let q = [0.1, 0.6, 0.5];
    let theta = [0.1, 0.6, 0.5, 0.5 * 2.0 / 3.0];
    let s = coupled.coupling_matrix();
    let m_r = mass_matrix(&coupled, &mut dc, &q);
    let m = mass_matrix(&free, &mut df, &theta);
    assert!((m_r - s.transpose() * &m * &s).abs().max() < 1e-15);
    let g_r = DVector::from_column_slice(gravity(&coupled, &mut dc, &q).unwrap());
    let g = DVector::from_column_slice(gravity(&free, &mut df, &theta).unwrap());
    assert!((g_r - s.transpose() * g).abs().max() < 1e-15);
    assert!(
        aba(&coupled, &mut dc, &q, &[0.0; 3], &[0.0; 3]).is_err(),
        "ABA refuses couplings"
    );
}

/// A pendulum: one revolute joint about world y, a point-like bob of mass m
/// at distance l along x (with a tiny inertia so that M > 0).
fn pendulum(m: f64, l: f64, armature: f64, damping: f64) -> Model {
    let mut b = ModelBuilder::new("pendulum");
    let mut spec = JointSpec::revolute("hinge", None, Pose::identity(), Vector3::y(), -10.0, 10.0);
    spec.inertia = LinkInertia {
        mass: m,
        com: Vector3::new(l, 0.0, 0.0),
        inertia: Matrix3::identity() * 1e-9,
    };
    spec.dynamics.armature = armature;
    spec.dynamics.damping = damping;
    b.add_joint(spec).unwrap();
    b.build().unwrap()
}

#[test]
fn pendulum_matches_its_closed_form() {
    // Rotation about +y by θ takes x to (cos θ, 0, −sin θ): the bob sinks, so
    // V = −m g l sin θ, G = −m g l cos θ, M = m l² + I_yy + armature.
    let (m, l, g) = (0.3, 0.2, 9.81);
    let model = pendulum(m, l, 0.01, 0.0);
    let mut data = DynamicsData::new(&model);
    for theta in [-1.0, 0.0, 0.4, 2.0] {
        let tau = rnea(&model, &mut data, &[theta], &[0.7], &[1.5]).unwrap()[0];
        let inertia = m * l * l + 1e-9 + 0.01;
        let expected = inertia * 1.5 - m * g * l * f64::cos(theta);
        assert!(
            (tau - expected).abs() < 1e-12,
            "θ = {theta}: {tau} vs {expected}"
        );
        let v = potential_energy(&model, &mut data, &[theta]).unwrap();
        assert!((v + m * g * l * f64::sin(theta)).abs() < 1e-12);
    }
    // Damping enters forward dynamics as −b θ̇.
    let damped = pendulum(m, l, 0.0, 0.05);
    let mut data = DynamicsData::new(&damped);
    let qdd = forward_dynamics(&damped, &mut data, &[0.0], &[2.0], &[0.0]).unwrap()[0];
    let expected = (m * g * l - 0.05 * 2.0) / (m * l * l + 1e-9);
    assert!((qdd - expected).abs() < 1e-9, "{qdd} vs {expected}");
}

/// One RK4 step of the free motion q̈ = FD(q, q̇, 0).
fn rk4_step(model: &Model, data: &mut DynamicsData, q: &mut [f64], v: &mut [f64], dt: f64) {
    let n = q.len();
    let zero = vec![0.0; n];
    let mut eval = |q: &[f64], v: &[f64]| -> Vec<f64> {
        forward_dynamics(model, data, q, v, &zero).unwrap().to_vec()
    };
    let add = |x: &[f64], k: &[f64], s: f64| -> Vec<f64> {
        x.iter().zip(k).map(|(a, b)| a + s * b).collect()
    };
    let a1 = eval(q, v);
    let (q2, v2) = (add(q, v, dt / 2.0), add(v, &a1, dt / 2.0));
    let a2 = eval(&q2, &v2);
    let (q3, v3) = (add(q, &v2, dt / 2.0), add(v, &a2, dt / 2.0));
    let a3 = eval(&q3, &v3);
    let (q4, v4) = (add(q, &v3, dt), add(v, &a3, dt));
    let a4 = eval(&q4, &v4);
    for i in 0..n {
        q[i] += dt / 6.0 * (v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
        v[i] += dt / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
    }
}

fn energy_drift(model: &Model, dt: f64, duration: f64) -> f64 {
    let mut data = DynamicsData::new(model);
    let mut q: Vec<f64> = (0..model.nq()).map(|i| 0.3 + 0.1 * i as f64).collect();
    let mut v: Vec<f64> = (0..model.nq())
        .map(|i| if i % 2 == 0 { 1.0 } else { -0.5 })
        .collect();
    let energy = |data: &mut DynamicsData, q: &[f64], v: &[f64]| {
        kinetic_energy(model, data, q, v).unwrap() + potential_energy(model, data, q).unwrap()
    };
    let e0 = energy(&mut data, &q, &v);
    let steps = (duration / dt).round() as usize;
    let mut worst: f64 = 0.0;
    for _ in 0..steps {
        rk4_step(model, &mut data, &mut q, &mut v, dt);
        worst = worst.max((energy(&mut data, &q, &v) - e0).abs());
    }
    worst / e0.abs().max(1e-12)
}

#[test]
fn free_motion_conserves_energy_and_rk4_drift_shrinks_with_the_step() {
    // Without limits, damping or torque, T + V is constant; RK4 drifts as dt⁴.
    for name in ["seed_finger", "seed_finger_coupled"] {
        let model = builtin::by_name(name).unwrap();
        let coarse = energy_drift(&model, 2e-4, 0.05);
        let fine = energy_drift(&model, 1e-4, 0.05);
        assert!(fine < 1e-6, "{name}: drift {fine:e}");
        assert!(
            fine < coarse / 8.0,
            "{name}: drift {coarse:e} → {fine:e} is not 4th order"
        );
    }
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let model = builtin::seed_finger().unwrap();
    let mut data = DynamicsData::new(&model);
    assert!(rnea(&model, &mut data, &[0.0; 3], &[0.0; 4], &[0.0; 4]).is_err());
    assert!(rnea(
        &model,
        &mut data,
        &[0.0; 4],
        &[f64::NAN, 0.0, 0.0, 0.0],
        &[0.0; 4]
    )
    .is_err());
    assert!(rnea(&model, &mut data, &[0.0; 4], &[0.0; 4], &[0.0; 5]).is_err());
    assert!(aba(
        &model,
        &mut data,
        &[0.0; 4],
        &[0.0; 4],
        &[f64::INFINITY, 0.0, 0.0, 0.0]
    )
    .is_err());
    let wrench = ExternalWrench {
        frame: 99,
        force: Vector3::zeros(),
        torque: Vector3::zeros(),
    };
    assert!(rnea_with_wrenches(
        &model,
        &mut data,
        &[0.0; 4],
        &[0.0; 4],
        &[0.0; 4],
        &[wrench]
    )
    .is_err());
    // A massless chain has a singular mass matrix: a clear error, not NaN.
    let massless = pendulum(0.0, 0.1, 0.0, 0.0);
    let mut b = ModelBuilder::new("massless");
    b.add_joint(JointSpec::revolute(
        "j",
        None,
        Pose::identity(),
        Vector3::z(),
        -1.0,
        1.0,
    ))
    .unwrap();
    let massless_z = b.build().unwrap();
    let mut d = DynamicsData::new(&massless_z);
    let err = forward_dynamics(&massless_z, &mut d, &[0.0], &[0.0], &[1.0]).unwrap_err();
    assert!(err.to_string().contains("singular"), "{err}");
    let _ = massless;
}
