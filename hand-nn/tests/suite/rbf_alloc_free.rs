//! The online hot calls allocate nothing: a counting global allocator in its
//! own test binary (one test, so no other test thread allocates meanwhile).

use hand_nn::emg::{EmgConfig, EmgStream};
use hand_nn::{MinMaxScaler, RbfNetwork, Rls, Rols};
use nalgebra::{DMatrix, DVector};

/// Number of allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    let before = dexhand_tests::allocation_count();
    f();
    dexhand_tests::allocation_count() - before
}

#[test]
fn online_updates_forward_passes_and_emg_stream_do_not_allocate() {
    // The counter works: a Vec allocation is seen.
    assert_eq!(allocations(|| drop(std::hint::black_box(vec![1u8; 16]))), 1);

    let (n, k, m) = (3, 12, 2);
    let centres = DMatrix::from_fn(n, k, |j, i| ((i * n + j) as f64 * 0.7).sin());
    let mut net = RbfNetwork::new(centres, DVector::from_element(k, 0.7), m).unwrap();
    let mut rls = Rls::new(k, m, 0.99, 1e4).unwrap();
    let mut rols = Rols::new(k, m, 0.99).unwrap();
    let mut phi = vec![0.0; k];
    let inputs: Vec<[f64; 3]> = (0..200)
        .map(|t| {
            let s = t as f64 * 0.05;
            [s.sin(), s.cos(), (2.0 * s).sin()]
        })
        .collect();
    let count = allocations(|| {
        for x in &inputs {
            let target = [x[0] * x[1], x[2] - x[0]];
            net.update_rls(&mut rls, x, &target).unwrap();
            let out = net.forward(x).unwrap();
            std::hint::black_box(out);
            net.hidden_into(x, &mut phi).unwrap();
            rls.update(&phi, &target).unwrap();
            rols.update(&phi, &target).unwrap();
        }
        std::hint::black_box(rols.solve().unwrap());
    });
    assert_eq!(count, 0, "hot calls allocated {count} times");

    // The streaming EMG chain, with min–max scaling of the features.
    let scaler = MinMaxScaler::fit(&DMatrix::from_fn(4, 32, |r, c| (r * c) as f64)).unwrap();
    let mut stream = EmgStream::new(&EmgConfig::myo_200hz(), 8)
        .unwrap()
        .with_scaler(scaler)
        .unwrap();
    let samples: Vec<[f64; 8]> = (0..500)
        .map(|t| std::array::from_fn(|c| ((t * (c + 3)) as f64 * 0.37).sin() * 20.0))
        .collect();
    let mut windows = 0;
    let count = allocations(|| {
        for s in &samples {
            if stream.push(s).unwrap() {
                windows += 1;
            }
            std::hint::black_box(stream.envelope());
        }
    });
    assert!(windows > 40);
    assert_eq!(count, 0, "EMG stream allocated {count} times");
}
