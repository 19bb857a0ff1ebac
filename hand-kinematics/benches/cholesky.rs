//! The shared Cholesky factorisation against nalgebra's on the sizes the
//! crates factor (4: a finger's coordinates; 16: Allegro, LEAP; 20:
//! seed_hand; 22: a hand with a wrist): A = L Lᵀ of a preallocated copy of
//! A, then one solve A x = b, both allocation-free.
//!
//! `cargo bench -p hand-kinematics --bench cholesky`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use hand_kinematics::{cholesky_in_place, cholesky_solve_in_place};
use nalgebra::{Cholesky, DMatrix, DVector};

/// A symmetric positive definite n × n matrix with entries of order 1.
fn spd(n: usize) -> DMatrix<f64> {
    let b = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 / 5.0 - 1.0);
    &b * b.transpose() + DMatrix::identity(n, n)
}

fn factor_and_solve(c: &mut Criterion) {
    let mut group = c.benchmark_group("cholesky_factor_solve");
    for n in [4, 16, 20, 22] {
        let a = spd(n);
        let b = DVector::from_fn(n, |i, _| i as f64 - 1.5);
        let mut factor = a.clone();
        let mut x = b.clone();
        group.bench_with_input(BenchmarkId::new("dexhand", n), &n, |bench, &n| {
            bench.iter(|| {
                factor.copy_from(black_box(&a));
                cholesky_in_place(factor.as_mut_slice(), n, 0.0).unwrap();
                x.copy_from(black_box(&b));
                cholesky_solve_in_place(factor.as_slice(), n, x.as_mut_slice());
                black_box(x[0])
            })
        });
        // nalgebra's factorisation in the preallocated matrix: moved into the
        // decomposition and taken back out, so nothing is allocated either.
        let mut buffer = a.clone();
        group.bench_with_input(BenchmarkId::new("nalgebra", n), &n, |bench, _| {
            bench.iter(|| {
                buffer.copy_from(black_box(&a));
                let matrix = std::mem::replace(&mut buffer, DMatrix::zeros(0, 0));
                let cholesky = Cholesky::new(matrix).unwrap();
                x.copy_from(black_box(&b));
                cholesky.solve_mut(&mut x);
                buffer = cholesky.unpack_dirty();
                black_box(x[0])
            })
        });
    }
    group.finish();
}

criterion_group!(benches, factor_and_solve);
criterion_main!(benches);
