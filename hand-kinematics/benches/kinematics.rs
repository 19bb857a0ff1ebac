//! Forward kinematics and fingertip Jacobians on the built-in hands.
//!
//! `cargo bench -p hand-kinematics --bench kinematics`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use hand_kinematics::{builtin, forward_kinematics, frame_jacobian, Data, Model};
use nalgebra::Matrix6xX;
use rand::SeedableRng;

fn postures(model: &Model, n: usize) -> Vec<Vec<f64>> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    (0..n)
        .map(|_| model.random_configuration(&mut rng).as_slice().to_vec())
        .collect()
}

fn bench_model(c: &mut Criterion, label: &str, model: &Model) {
    let mut data = Data::new(model);
    let qs = postures(model, 256);
    let mut jac = Matrix6xX::zeros(model.nq());
    let tips: Vec<usize> = model.fingertip_frames().collect();
    let mut k = 0;
    c.bench_function(&format!("{label}/forward_kinematics"), |b| {
        b.iter(|| {
            k = (k + 1) % qs.len();
            forward_kinematics(model, &mut data, black_box(&qs[k])).unwrap();
        })
    });
    forward_kinematics(model, &mut data, &qs[0]).unwrap();
    c.bench_function(&format!("{label}/one_fingertip_jacobian"), |b| {
        b.iter(|| frame_jacobian(model, &data, black_box(tips[tips.len() / 2]), &mut jac).unwrap())
    });
    c.bench_function(&format!("{label}/all_fingertip_jacobians"), |b| {
        b.iter(|| {
            for &tip in &tips {
                frame_jacobian(model, &data, black_box(tip), &mut jac).unwrap();
            }
        })
    });
}

/// The Allegro hand from `shared/models` beside the checkout, if present.
fn allegro() -> Option<Model> {
    let path = dexhand_tests::shared_path("models/allegro_hand/allegro_hand_right.urdf").ok()?;
    Model::from_urdf_file(&path).ok()
}

fn kinematics(c: &mut Criterion) {
    for name in ["seed_finger", "seed_hand"] {
        let model = builtin::by_name(name).unwrap();
        bench_model(c, name, &model);
    }
    if let Some(model) = allegro() {
        bench_model(c, "allegro", &model);
    }
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
