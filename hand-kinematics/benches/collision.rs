//! Collision query timings: the full self-collision query (every default pair,
//! signed distance + witnesses) at random postures, and a trajectory check.
//!
//! The Allegro hand (`../shared/models/allegro_hand/allegro_hand_right.urdf`)
//! is benchmarked too once the URDF loader can read it; until then the bench
//! prints why it is skipped.

use criterion::{criterion_group, criterion_main, Criterion};
use hand_kinematics::Pose;
use hand_kinematics::{builtin, forward_kinematics, Data, Model, Shape};
use hand_kinematics::{CollisionModel, CollisionOptions};
use nalgebra::Vector3;
use rand::SeedableRng;

fn bench_self_collision(c: &mut Criterion, label: &str, model: &Model) {
    let mut collision = match CollisionModel::new(model) {
        Ok(collision) => collision,
        Err(e) => {
            eprintln!("{label}: no collision model ({e}); skipped");
            return;
        }
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    // Forward kinematics done beforehand: the bench times the query alone.
    let datas: Vec<Data> = (0..64)
        .map(|_| {
            let q = model.random_configuration(&mut rng);
            let mut data = Data::new(model);
            forward_kinematics(model, &mut data, q.as_slice()).unwrap();
            data
        })
        .collect();
    let options = CollisionOptions::default();
    eprintln!(
        "{label}: {} geometries, {} checked pairs",
        collision.geometry_count(),
        collision.pairs().len()
    );
    let penetrating: usize = datas
        .iter()
        .map(|d| {
            let report = collision.self_collision(model, d, &options).unwrap();
            report.pairs().iter().filter(|p| p.distance() < 0.0).count()
        })
        .sum();
    eprintln!(
        "{label}: {:.1} penetrating pairs per random posture",
        penetrating as f64 / datas.len() as f64
    );
    let mut neutral = Data::new(model);
    forward_kinematics(model, &mut neutral, model.neutral().as_slice()).unwrap();
    c.bench_function(&format!("{label}/self_collision_neutral"), |b| {
        b.iter(|| {
            collision
                .self_collision(model, &neutral, &options)
                .unwrap()
                .min_distance()
        })
    });
    let mut k = 0;
    c.bench_function(&format!("{label}/self_collision_random_posture"), |b| {
        b.iter(|| {
            k = (k + 1) % datas.len();
            collision
                .self_collision(model, &datas[k], &options)
                .unwrap()
                .min_distance()
        })
    });
}

fn bench_trajectory(c: &mut Criterion) {
    let model = builtin::seed_hand().unwrap();
    let mut collision = CollisionModel::new(&model).unwrap();
    collision.remove_pair("palm", "thumb_j2_link").unwrap();
    collision
        .add_object(
            "table",
            Shape::Cuboid {
                half_extents: Vector3::new(0.1, 0.1, 0.005),
            },
            Pose::translation(0.05, 0.0, 0.09),
        )
        .unwrap();
    let coordinate = |name: &str| {
        model
            .coordinates()
            .iter()
            .position(|c| c.name == name)
            .unwrap()
    };
    let mut q0 = model.neutral();
    q0[coordinate("middle_j2")] = 90f64.to_radians();
    q0[coordinate("little_j2")] = 90f64.to_radians();
    let mut q1 = q0.clone();
    q1[coordinate("index_j2")] = 60f64.to_radians();
    q1[coordinate("ring_j2")] = 30f64.to_radians();
    let waypoints = [q0, q1];
    let times = [0.0, 0.5];
    let mut data = Data::new(&model);
    let options = CollisionOptions::default();
    let report = collision
        .check_trajectory(&model, &mut data, &waypoints, &times, &options)
        .unwrap();
    eprintln!(
        "seed_hand trajectory: clear = {}, {} postures, {} pair queries",
        report.is_clear(),
        report.postures,
        report.pair_queries
    );
    c.bench_function("seed_hand/check_trajectory_two_fingers", |b| {
        b.iter(|| {
            collision
                .check_trajectory(&model, &mut data, &waypoints, &times, &options)
                .unwrap()
                .postures
        })
    });
}

fn benches(c: &mut Criterion) {
    let seed_hand = builtin::seed_hand().unwrap();
    bench_self_collision(c, "seed_hand", &seed_hand);
    let allegro = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../shared/models/allegro_hand/allegro_hand_right.urdf"
    );
    match builtin::load(allegro) {
        Ok(model) => bench_self_collision(c, "allegro_right", &model),
        Err(e) => eprintln!("allegro_right skipped: {e}"),
    }
    bench_trajectory(c);
}

criterion_group!(collision, benches);
criterion_main!(collision);
