//! One torque evaluation of each controller on the 20-joint seed hand,
//! beside one RNEA on the same states (the unit of the targets).
//! The RBF adaptive law runs on all five fingers with its weights adapting
//! (the table divides by five for the per-finger figure).
//!
//! `cargo bench -p hand-control --bench controllers`; `bench/control.sh`
//! prints the ratios to RNEA of one run.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use hand_control::{
    CartesianImpedance, CartesianImpedanceConfig, ComputedTorque, Controller, HybridPostureForce,
    OperationalSpaceConfig, OperationalSpaceControl, Pid, PidConfig, RbfAdaptive,
    RbfAdaptiveConfig, Reference, State,
};
use hand_dynamics::{rnea, DynamicsData};
use hand_kinematics::{builtin, Model};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};

struct States {
    q: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    a: Vec<Vec<f64>>,
}

fn states(model: &Model, n: usize) -> States {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let random = |rng: &mut rand_chacha::ChaCha8Rng| {
        (0..model.nq())
            .map(|_| rng.random_range(-1.0..1.0))
            .collect()
    };
    States {
        q: (0..n)
            .map(|_| model.random_configuration(&mut rng).as_slice().to_vec())
            .collect(),
        v: (0..n).map(|_| random(&mut rng)).collect(),
        a: (0..n).map(|_| random(&mut rng)).collect(),
    }
}

/// A reference with every term active: posture, velocity, acceleration and
/// a fingertip position, velocity and force on every finger.
fn reference(model: &Model) -> Reference {
    let q: Vec<f64> = model
        .coordinates()
        .iter()
        .map(|c| 0.5 * (c.limits.lower + c.limits.upper))
        .collect();
    let mut reference = Reference::hold(model, &q).unwrap();
    reference.qd.fill(0.1);
    reference.qdd.fill(1.0);
    for tip in &mut reference.tips {
        tip.position += Vector3::new(0.002, -0.001, 0.001);
        tip.velocity = Vector3::new(0.01, 0.0, -0.01);
        tip.force = Vector3::new(0.2, -0.1, 0.3);
    }
    reference
}

fn bench_law(
    c: &mut Criterion,
    name: &str,
    model: &Model,
    s: &States,
    reference: &Reference,
    law: &mut dyn Controller,
) {
    let mut data = DynamicsData::new(model);
    let mut tau = vec![0.0; model.nq()];
    let mut k = 0usize;
    c.bench_function(&format!("control/seed_hand/{name}"), |b| {
        b.iter(|| {
            k += 1;
            let i = k % s.q.len();
            let state = State::new(k as f64 * 1e-3, &s.q[i], &s.v[i]);
            law.torque(model, &mut data, &state, reference, &mut tau)
                .unwrap();
            black_box(tau[0])
        })
    });
}

fn controllers(c: &mut Criterion) {
    let model = builtin::seed_hand().unwrap();
    let n = model.nq();
    let s = states(&model, 256);
    let reference = reference(&model);
    let mut data = DynamicsData::new(&model);
    let mut k = 0usize;
    c.bench_function("control/seed_hand/rnea", |b| {
        b.iter(|| {
            k += 1;
            let i = k % s.q.len();
            black_box(rnea(&model, &mut data, &s.q[i], &s.v[i], &s.a[i]).unwrap()[0])
        })
    });
    let mut pid = PidConfig::uniform(&model, 1.0, 2.0, 0.02);
    pid.derivative_time_constant = 5e-3;
    pid.integral_limit.fill(0.1);
    pid.torque_limit.fill(0.5);
    pid.gravity_compensation = true;
    let mut impedance_null = CartesianImpedanceConfig::uniform(&model, 200.0, 2.0);
    impedance_null.null_stiffness.fill(0.5);
    impedance_null.null_damping.fill(0.01);
    let laws: Vec<(&str, Box<dyn Controller>)> = vec![
        (
            "pd",
            Box::new(Pid::pd(&model, &vec![1.0; n], &vec![0.02; n]).unwrap()),
        ),
        (
            "pd_gravity",
            Box::new(Pid::pd_gravity(&model, &vec![1.0; n], &vec![0.02; n]).unwrap()),
        ),
        (
            "pid_gravity_filtered",
            Box::new(Pid::new(&model, pid).unwrap()),
        ),
        (
            "computed_torque",
            Box::new(ComputedTorque::critically_damped(&model, 20.0).unwrap()),
        ),
        (
            "computed_torque_with_tip_forces",
            Box::new(ComputedTorque::critically_damped(&model, 20.0).unwrap()),
        ),
        (
            "hybrid_5_tips",
            Box::new(
                HybridPostureForce::new(&model, &vec![1.0; n], &vec![0.02; n], false).unwrap(),
            ),
        ),
        (
            "impedance_5_tips",
            Box::new(
                CartesianImpedance::new(
                    &model,
                    CartesianImpedanceConfig::uniform(&model, 200.0, 2.0),
                )
                .unwrap(),
            ),
        ),
        (
            "impedance_5_tips_null_space",
            Box::new(CartesianImpedance::new(&model, impedance_null).unwrap()),
        ),
        (
            "rbf_adaptive_5_tips",
            Box::new(
                RbfAdaptive::new(&model, RbfAdaptiveConfig::for_model(&model, 30.0).unwrap())
                    .unwrap(),
            ),
        ),
        (
            "operational_space_5_tips",
            Box::new(
                OperationalSpaceControl::new(
                    &model,
                    OperationalSpaceConfig::for_model(&model, 20.0, 0.5, 0.01),
                )
                .unwrap(),
            ),
        ),
    ];
    let mut joint_only = reference.clone();
    joint_only
        .tips
        .iter_mut()
        .for_each(|t| t.force = Vector3::zeros());
    for (name, mut law) in laws {
        // Computed torque without fingertip forces is the row.
        let r = if name == "computed_torque" {
            &joint_only
        } else {
            &reference
        };
        bench_law(c, name, &model, &s, r, law.as_mut());
    }
    // RNEA again at the end: on a shared machine the two rows bracket the
    // run, and the table divides by their mean.
    c.bench_function("control/seed_hand/rnea_last", |b| {
        b.iter(|| {
            k += 1;
            let i = k % s.q.len();
            black_box(rnea(&model, &mut data, &s.q[i], &s.v[i], &s.a[i]).unwrap()[0])
        })
    });
}

criterion_group!(benches, controllers);
criterion_main!(benches);
