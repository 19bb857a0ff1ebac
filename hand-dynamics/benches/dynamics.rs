//! RNEA, CRBA, ABA, Coriolis matrix and gravity on the built-in hands.
//!
//! `cargo bench -p hand-dynamics --bench dynamics`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use hand_dynamics::{aba, coriolis_matrix, crba, gravity, rnea, DynamicsData};
use hand_kinematics::{builtin, Model};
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

fn bench_model(c: &mut Criterion, label: &str, model: &Model) {
    let mut data = DynamicsData::new(model);
    let s = states(model, 256);
    let mut k = 0;
    let mut next = || {
        k = (k + 1) % 256;
        k
    };
    c.bench_function(&format!("{label}/rnea"), |b| {
        b.iter(|| {
            let i = next();
            black_box(rnea(model, &mut data, &s.q[i], &s.v[i], &s.a[i]).unwrap()[0])
        })
    });
    c.bench_function(&format!("{label}/crba"), |b| {
        b.iter(|| {
            let i = next();
            black_box(crba(model, &mut data, &s.q[i]).unwrap()[(0, 0)])
        })
    });
    c.bench_function(&format!("{label}/aba"), |b| {
        b.iter(|| {
            let i = next();
            black_box(aba(model, &mut data, &s.q[i], &s.v[i], &s.a[i]).unwrap()[0])
        })
    });
    c.bench_function(&format!("{label}/coriolis_matrix"), |b| {
        b.iter(|| {
            let i = next();
            black_box(coriolis_matrix(model, &mut data, &s.q[i], &s.v[i]).unwrap()[(0, 0)])
        })
    });
    c.bench_function(&format!("{label}/gravity"), |b| {
        b.iter(|| {
            let i = next();
            black_box(gravity(model, &mut data, &s.q[i]).unwrap()[0])
        })
    });
}

/// The Allegro hand from `shared/models` beside the checkout, if present.
fn allegro() -> Option<Model> {
    let path = dexhand_tests::shared_path("models/allegro_hand/allegro_hand_right.urdf").ok()?;
    Model::from_urdf_file(&path).ok()
}

fn dynamics(c: &mut Criterion) {
    for name in ["seed_finger", "seed_hand"] {
        let model = builtin::by_name(name).unwrap();
        bench_model(c, name, &model);
    }
    if let Some(model) = allegro() {
        bench_model(c, "allegro", &model);
    }
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
