//! `IkSolver::solve` allocates nothing once the solver is built: a counting
//! global allocator (per thread, so the test harness's own threads do not
//! count) sees zero allocations across converging, unreachable, limit-bound
//! and escaping solves.

use hand_kinematics::{builtin, forward_kinematics, Data, IkOptions, IkSolver, IkTarget};
use nalgebra::Vector3;

fn allocations() -> usize {
    dexhand_tests::allocation_count()
}

#[test]
fn solve_allocates_nothing_after_construction() {
    let model = builtin::seed_hand().unwrap();
    let mut data = Data::new(&model);
    let goal: Vec<f64> = model
        .coordinates()
        .iter()
        .map(|c| c.limits.clamp(0.4))
        .collect();
    forward_kinematics(&model, &mut data, &goal).unwrap();
    let tips: Vec<usize> = model.fingertip_frames().collect();
    let reachable: Vec<IkTarget> = tips
        .iter()
        .map(|&f| IkTarget::position(f, data.frame_poses[f].translation.vector))
        .collect();
    let full_pose: Vec<IkTarget> = tips
        .iter()
        .map(|&f| IkTarget::pose(f, &data.frame_poses[f]))
        .collect();
    let unreachable: Vec<IkTarget> = tips
        .iter()
        .map(|&f| IkTarget::position(f, Vector3::new(1.0, 0.0, 0.0)))
        .collect();
    // Straight fingers on their limits with near-saddle_start targets: the
    // saddle that triggers the limit escapes.
    // Start: θ2 slightly bent, θ3 on its lower limit; goal: θ2 on its
    // limit, θ3 slightly bent (the descent lands on θ2 ≈ 0.011, θ3 = 0).
    let mut saddle_start: Vec<f64> = model.neutral().iter().copied().collect();
    let mut near_straight = saddle_start.clone();
    for (i, c) in model.coordinates().iter().enumerate() {
        if c.name.ends_with("j3") {
            near_straight[i] = 0.0247;
        }
        if c.name.ends_with("j2") {
            saddle_start[i] = 0.0155;
        }
    }
    forward_kinematics(&model, &mut data, &near_straight).unwrap();
    let saddle: Vec<IkTarget> = tips
        .iter()
        .map(|&f| IkTarget::position(f, data.frame_poses[f].translation.vector))
        .collect();
    let start: Vec<f64> = goal.iter().map(|g| g + 0.1).collect();
    let mut solver = IkSolver::new(&model, 5);
    let options = IkOptions::default();
    let mut q = start.clone();

    let before = allocations();
    let converged = solver
        .solve(&model, &mut data, &reachable, &mut q, &options)
        .unwrap();
    q.copy_from_slice(&start);
    let pose = solver
        .solve(&model, &mut data, &full_pose, &mut q, &options)
        .unwrap();
    q.copy_from_slice(&start);
    let far = solver
        .solve(&model, &mut data, &unreachable, &mut q, &options)
        .unwrap();
    q.copy_from_slice(&saddle_start);
    let escaped = solver
        .solve(&model, &mut data, &saddle, &mut q, &options)
        .unwrap();
    let after = allocations();

    assert!(converged.converged && converged.iterations > 0);
    assert!(pose.iterations > 0);
    assert!(!far.converged && far.iterations > 0);
    assert!(escaped.converged, "{escaped:?}");
    // The saddle case did need the escape: without it the solve stalls.
    q.copy_from_slice(&saddle_start);
    let mut no_escape = options;
    no_escape.limit_escapes = 0;
    let stalled = solver
        .solve(&model, &mut data, &saddle, &mut q, &no_escape)
        .unwrap();
    assert!(
        !stalled.converged && stalled.cost > escaped.cost,
        "{stalled:?}"
    );
    assert_eq!(
        after - before,
        0,
        "solve allocated {} times",
        after - before
    );
    // The counter does count: a Vec allocation is seen.
    let v: Vec<f64> = std::hint::black_box(Vec::with_capacity(8));
    assert!(allocations() > after, "{}", v.capacity());
}
