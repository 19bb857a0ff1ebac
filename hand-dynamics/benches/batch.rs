//! `hand_dynamics::batch` against a single-thread loop of the per-state
//! calls over the same states: RNEA, CRBA, ABA on the seed hand (nq = 20)
//! and Allegro (nq = 16), 1024 states per iteration, with the baseline
//! build's kernels and with the AVX2 + FMA copy (where the processor has
//! it). Time per state = the reported time / 1024.
//!
//! `cargo bench -p hand-dynamics --bench batch`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use hand_dynamics::batch::{self, BatchData, InstructionSet};
use hand_dynamics::{aba, crba, rnea, DynamicsData};
use hand_kinematics::{builtin, Model};
use rand::{Rng, SeedableRng};

const STATES: usize = 1024;

struct States {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
}

fn states(model: &Model) -> States {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let nq = model.nq();
    let mut q = Vec::with_capacity(STATES * nq);
    for _ in 0..STATES {
        q.extend_from_slice(model.random_configuration(&mut rng).as_slice());
    }
    let mut random = || -> Vec<f64> {
        (0..STATES * nq)
            .map(|_| rng.random_range(-1.0..1.0))
            .collect()
    };
    let (v, a) = (random(), random());
    States { q, v, a }
}

fn bench_model(c: &mut Criterion, label: &str, model: &Model) {
    let nq = model.nq();
    let s = states(model);
    let mut one = DynamicsData::new(model);
    let mut out = vec![0.0; STATES * nq];
    let mut m = vec![0.0; STATES * nq * nq];
    let row = |i: usize| i * nq..(i + 1) * nq;
    c.bench_function(&format!("{label}/rnea/scalar_loop"), |b| {
        b.iter(|| {
            for i in 0..STATES {
                let tau = rnea(model, &mut one, &s.q[row(i)], &s.v[row(i)], &s.a[row(i)]).unwrap();
                out[row(i)].copy_from_slice(tau);
            }
            black_box(out[0])
        })
    });
    c.bench_function(&format!("{label}/crba/scalar_loop"), |b| {
        b.iter(|| {
            for i in 0..STATES {
                let mass = crba(model, &mut one, &s.q[row(i)]).unwrap();
                m[i * nq * nq..(i + 1) * nq * nq].copy_from_slice(mass.as_slice());
            }
            black_box(m[0])
        })
    });
    c.bench_function(&format!("{label}/aba/scalar_loop"), |b| {
        b.iter(|| {
            for i in 0..STATES {
                let qdd = aba(model, &mut one, &s.q[row(i)], &s.v[row(i)], &s.a[row(i)]).unwrap();
                out[row(i)].copy_from_slice(qdd);
            }
            black_box(out[0])
        })
    });
    let mut sets = vec![(InstructionSet::Baseline, "batch_baseline")];
    if InstructionSet::detect() == InstructionSet::Avx2Fma {
        sets.push((InstructionSet::Avx2Fma, "batch_avx2_fma"));
    }
    for (set, name) in sets {
        let mut data = BatchData::with_instruction_set(model, set).unwrap();
        c.bench_function(&format!("{label}/rnea/{name}"), |b| {
            b.iter(|| {
                batch::rnea(model, &mut data, &s.q, &s.v, &s.a, &mut out).unwrap();
                black_box(out[0])
            })
        });
        c.bench_function(&format!("{label}/crba/{name}"), |b| {
            b.iter(|| {
                batch::crba(model, &mut data, &s.q, &mut m).unwrap();
                black_box(m[0])
            })
        });
        c.bench_function(&format!("{label}/aba/{name}"), |b| {
            b.iter(|| {
                batch::aba(model, &mut data, &s.q, &s.v, &s.a, &mut out).unwrap();
                black_box(out[0])
            })
        });
    }
}

fn bench(c: &mut Criterion) {
    bench_model(c, "seed_hand", &builtin::seed_hand().unwrap());
    let allegro = dexhand_tests::model_source("allegro_hand/allegro_hand_right.urdf")
        .and_then(|path| builtin::load(&path).map_err(|e| e.to_string()));
    match allegro {
        Ok(model) => bench_model(c, "allegro", &model),
        Err(e) => eprintln!("allegro skipped: {e}"),
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches);
