//! The collision query allocates nothing after construction: a counting
//! global allocator (this test binary only) sees zero allocations during
//! `self_collision` / `self_collision_into` on the seed hand with objects.

use hand_kinematics::Pose;

use hand_kinematics::{builtin, forward_kinematics, Data, Shape};
use hand_kinematics::{CollisionModel, CollisionOptions};
use nalgebra::{Point3, Vector3};
use rand::SeedableRng;

/// Allocations made by `f` on this thread.
fn count<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let before = dexhand_tests::allocation_count();
    let r = f();
    (r, dexhand_tests::allocation_count() - before)
}

#[test]
fn self_collision_allocates_nothing() {
    // The counter works.
    let (v, n) = count(|| Vec::<u8>::with_capacity(16));
    assert!(n >= 1 && v.capacity() >= 16);

    let model = builtin::seed_hand().unwrap();
    let mut data = Data::new(&model);
    let mut collision = CollisionModel::new(&model).unwrap();
    collision
        .add_object(
            "box",
            Shape::Cuboid {
                half_extents: Vector3::new(0.02, 0.02, 0.005),
            },
            Pose::translation(0.07, 0.0, 0.03),
        )
        .unwrap();
    let tetra = Shape::ConvexHull {
        vertices: vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(0.02, 0.0, 0.0),
            Point3::new(0.0, 0.02, 0.0),
            Point3::new(0.0, 0.0, 0.02),
        ],
    };
    collision
        .add_object("tetra", tetra, Pose::translation(0.09, 0.02, 0.0))
        .unwrap();
    let options = CollisionOptions::default();
    let mut report = collision.new_report();
    // Neutral (penetrating tip capsules; the index j3 axis runs inside the
    // tetrahedron, so EPA runs), abducted (penetrating links) and random postures.
    let mut postures = vec![model.neutral()];
    let mut abducted = model.neutral();
    abducted[4] = -5f64.to_radians();
    abducted[8] = 5f64.to_radians();
    postures.push(abducted);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for _ in 0..20 {
        postures.push(model.random_configuration(&mut rng));
    }
    let mut total_pairs = 0;
    let mut penetrating = 0;
    for q in &postures {
        forward_kinematics(&model, &mut data, q.as_slice()).unwrap();
        let (min, n) = count(|| {
            collision
                .self_collision(&model, &data, &options)
                .map(|r| r.min_distance())
        });
        assert_eq!(
            n,
            0,
            "self_collision allocated {n} times at posture {}",
            postures.iter().position(|p| p == q).unwrap()
        );
        assert!(min.unwrap().is_finite());
        let (r, n) = count(|| collision.self_collision_into(&model, &data, &options, &mut report));
        r.unwrap();
        assert_eq!(n, 0, "self_collision_into allocated {n} times");
        total_pairs += report.pairs().len();
        penetrating += report.pairs().iter().filter(|p| p.distance() < 0.0).count();
        let (r, n) = count(|| collision.set_object_pose("box", Pose::translation(0.07, 0.0, 0.03)));
        r.unwrap();
        assert_eq!(n, 0);
    }
    assert_eq!(total_pairs, postures.len() * (190 + 2 * 21));
    assert!(penetrating > 0, "the postures include penetrating pairs");
}
