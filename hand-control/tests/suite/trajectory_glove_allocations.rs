//! The hot calls of trajectories and the glove pipeline allocate nothing:
//! a counting global allocator in its own test binary.

use hand_control::glove::{Debounce, GloveMap, GloveSensorModel, GloveStream, GraspTrace};
use hand_control::trajectory::{FingertipTrajectory, MinimumJerk};
use nalgebra::Vector3;

/// Number of allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    let before = dexhand_tests::allocation_count();
    f();
    dexhand_tests::allocation_count() - before
}

#[test]
fn sampling_mapping_debouncing_and_streaming_do_not_allocate() {
    assert_eq!(allocations(|| drop(std::hint::black_box(vec![1u8; 16]))), 1);

    let times = [0.0, 0.3, 0.8, 1.2];
    let waypoints = [
        [0.0, 0.1, 0.2],
        [0.5, 0.4, 0.1],
        [0.2, 0.9, 0.0],
        [0.3, 0.3, 0.3],
    ];
    let spline = MinimumJerk::through_waypoints(&times, &waypoints).unwrap();
    let tip = FingertipTrajectory::rest_to_rest(
        &Vector3::zeros(),
        &Vector3::new(0.01, 0.02, 0.0),
        0.0,
        1.0,
    )
    .unwrap();
    let (mut x, mut v, mut a, mut j) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
    let count = allocations(|| {
        for k in 0..2000 {
            let t = -0.1 + k as f64 * 1e-3;
            spline.sample(t, &mut x, &mut v, &mut a).unwrap();
            spline.derivative(t, 3, &mut j).unwrap();
            std::hint::black_box(tip.sample(t).unwrap());
        }
    });
    assert_eq!(count, 0, "trajectory sampling allocated");

    let model = hand_kinematics::builtin::seed_hand().unwrap();
    let map = GloveMap::seed_hand_glove22(&model).unwrap();
    let glove = GloveSensorModel::generic22();
    let recording = GraspTrace::default().record(&glove).unwrap();
    let mut stream = GloveStream::new(map.clone(), Debounce::DEFAULT_THRESHOLD, 30.0).unwrap();
    let mut debounce = Debounce::new(20, Debounce::DEFAULT_THRESHOLD).unwrap();
    let (mut q, mut q_d, mut qd_d) = (vec![0.0; 20], vec![0.0; 20], vec![0.0; 20]);
    let mut reading = vec![0.0; 22];
    let count = allocations(|| {
        for (&t, r) in recording.times.iter().zip(&recording.readings) {
            map.map(r, &mut q).unwrap();
            debounce.apply(&q).unwrap();
            stream.update(t, r).unwrap();
            for step in 0..33 {
                stream
                    .reference(t + step as f64 * 1e-3, &mut q_d, &mut qd_d)
                    .unwrap();
            }
        }
        glove
            .reading_into(&glove.open_angles, &mut reading)
            .unwrap();
    });
    assert_eq!(count, 0, "glove pipeline allocated");
}
