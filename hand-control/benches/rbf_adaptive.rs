//! One RBF adaptive torque evaluation per finger on the 20-joint seed hand
//! (every finger under the law: a 3-D tip task with a null-space posture
//! term, the weights adapting) beside one `hand_dynamics::rnea` on the same
//! model; prints the ratio (target ≤ 2 RNEA per finger).

use std::time::Instant;

use criterion::{criterion_group, criterion_main, Criterion};
use hand_control::{Controller, RbfAdaptive, RbfAdaptiveConfig, Reference, State};
use hand_dynamics::{rnea, DynamicsData};

fn bench(c: &mut Criterion) {
    let model = hand_kinematics::builtin::seed_hand().unwrap();
    let n = model.nq();
    let fingers = model.fingers().len();
    let q: Vec<f64> = (0..n).map(|i| 0.3 + 0.01 * i as f64).collect();
    let qd = vec![0.1; n];
    let qdd = vec![0.2; n];
    let reference = Reference::hold(&model, &vec![0.35; n]).unwrap();
    let mut data = DynamicsData::new(&model);
    let mut control =
        RbfAdaptive::new(&model, RbfAdaptiveConfig::for_model(&model, 30.0).unwrap()).unwrap();
    let mut tau = vec![0.0; n];
    let mut t = 0.0;
    c.bench_function("rbf_adaptive torque, seed_hand (5 fingers)", |b| {
        b.iter(|| {
            t += 1e-4;
            control
                .torque(
                    &model,
                    &mut data,
                    &State::new(t, &q, &qd),
                    &reference,
                    &mut tau,
                )
                .unwrap();
        })
    });
    c.bench_function("rnea, seed_hand", |b| {
        b.iter(|| {
            std::hint::black_box(rnea(&model, &mut data, &q, &qd, &qdd).unwrap()[0]);
        })
    });
    // The ratio, from a plain timing loop (criterion's own estimates are
    // in its report above).
    let reps = 20_000;
    let start = Instant::now();
    for _ in 0..reps {
        t += 1e-4;
        control
            .torque(
                &model,
                &mut data,
                &State::new(t, &q, &qd),
                &reference,
                &mut tau,
            )
            .unwrap();
    }
    let torque = start.elapsed().as_secs_f64() / reps as f64;
    let start = Instant::now();
    for _ in 0..reps {
        std::hint::black_box(rnea(&model, &mut data, &q, &qd, &qdd).unwrap()[0]);
    }
    let one_rnea = start.elapsed().as_secs_f64() / reps as f64;
    println!(
        "rbf_adaptive: {:.2} µs per call, {:.2} µs per finger; rnea {:.2} µs; \
         {:.2} RNEA per finger (target ≤ 2)",
        torque * 1e6,
        torque * 1e6 / fingers as f64,
        one_rnea * 1e6,
        torque / fingers as f64 / one_rnea
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
