//! One IK solve: position targets on the 5 fingertips of seed_hand from a
//! perturbed warm start, and one single-finger solve on seed_finger.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use hand_kinematics::{builtin, forward_kinematics, Data, IkOptions, IkSolver, IkTarget, Model};

/// Position targets of every fingertip at `goal`, and a start 0.1 rad off
/// (alternating sign), clamped into the limits.
fn problem(model: &Model, goal: &[f64]) -> (Vec<IkTarget>, Vec<f64>) {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, goal).unwrap();
    let targets = model
        .fingertip_frames()
        .map(|f| IkTarget::position(f, data.frame_poses[f].translation.vector))
        .collect();
    let start = model
        .coordinates()
        .iter()
        .zip(goal)
        .enumerate()
        .map(|(i, (c, g))| c.limits.clamp(g + if i % 2 == 0 { 0.1 } else { -0.1 }))
        .collect();
    (targets, start)
}

fn bench_solve(c: &mut Criterion, name: &str, model: &Model, goal: &[f64]) {
    let (targets, start) = problem(model, goal);
    let mut solver = IkSolver::new(model, targets.len());
    let mut data = Data::new(model);
    let options = IkOptions::default();
    let mut q = start.clone();
    let report = solver
        .solve(model, &mut data, &targets, &mut q, &options)
        .unwrap();
    println!("{name}: {report:?}");
    c.bench_function(name, |b| {
        b.iter(|| {
            q.copy_from_slice(&start);
            black_box(
                solver
                    .solve(model, &mut data, black_box(&targets), &mut q, &options)
                    .unwrap(),
            )
        })
    });
}

fn inverse_kinematics(c: &mut Criterion) {
    let hand = builtin::seed_hand().unwrap();
    let goal: Vec<f64> = hand
        .coordinates()
        .iter()
        .map(|c| c.limits.clamp(0.5))
        .collect();
    bench_solve(c, "ik_seed_hand_5_fingertips", &hand, &goal);
    let finger = builtin::seed_finger().unwrap();
    bench_solve(c, "ik_seed_finger", &finger, &[0.1, 0.6, 0.5, 0.4]);
}

criterion_group!(benches, inverse_kinematics);
criterion_main!(benches);
