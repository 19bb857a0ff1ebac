//! One integrator step of seed_hand at dt = 1 ms: RK4 (four forward
//! dynamics), semi-implicit Euler (one) and the implicit-in-velocity step
//! (one RNEA, one CRBA, one Cholesky of M + h D + h² K).
//!
//! `cargo bench -p hand-dynamics --bench simulation`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use hand_dynamics::{DynamicsData, Integrator, IntegratorKind};
use hand_kinematics::builtin;
use rand::{Rng, SeedableRng};

fn simulation(c: &mut Criterion) {
    let model = builtin::seed_hand().unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let q0 = model.random_configuration(&mut rng).as_slice().to_vec();
    let v0: Vec<f64> = (0..model.nq())
        .map(|_| rng.random_range(-1.0..1.0))
        .collect();
    let tau: Vec<f64> = (0..model.nq())
        .map(|_| rng.random_range(-0.05..0.05))
        .collect();
    for (label, kind) in [
        ("seed_hand/rk4_step_1ms", IntegratorKind::Rk4),
        (
            "seed_hand/semi_implicit_euler_step_1ms",
            IntegratorKind::SemiImplicitEuler,
        ),
        (
            "seed_hand/implicit_velocity_step_1ms",
            IntegratorKind::ImplicitVelocity,
        ),
    ] {
        let mut data = DynamicsData::new(&model);
        let mut integrator = Integrator::new(&model, kind);
        let (mut q, mut v) = (q0.clone(), v0.clone());
        c.bench_function(label, |b| {
            b.iter(|| {
                // Restart from the same state so every iteration does the same work.
                q.copy_from_slice(&q0);
                v.copy_from_slice(&v0);
                integrator
                    .step(&model, &mut data, &mut q, &mut v, &tau, 1e-3)
                    .unwrap();
                black_box(q[0])
            })
        });
    }
}

criterion_group!(benches, simulation);
criterion_main!(benches);
