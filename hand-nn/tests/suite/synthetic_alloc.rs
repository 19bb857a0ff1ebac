//! The generator allocates its buffers once: the number of allocations does
//! not grow with the number of samples (no per-sample or per-spike
//! allocation), at 1 kHz and through the 200 Hz decimation.

use hand_nn::emg::synthetic::{generate, Grasp, SyntheticConfig};

fn allocations(config: &SyntheticConfig) -> usize {
    let before = dexhand_tests::allocation_count();
    let rec = generate(config, Grasp::PowerGrasp, 5).unwrap();
    let after = dexhand_tests::allocation_count();
    assert!(rec.force.iter().any(|f| *f > 1.0));
    after - before
}

#[test]
fn allocation_count_is_independent_of_duration() {
    for base in [SyntheticConfig::default(), SyntheticConfig::myo_200hz()] {
        let short = allocations(&{
            let mut config = base.clone();
            config.duration_s = 3.0;
            config
        });
        let long = allocations(&{
            let mut config = base.clone();
            config.duration_s = 12.0;
            config
        });
        assert_eq!(short, long, "{short} allocations for 3 s, {long} for 12 s");
        assert!(short < 100, "{short}");
    }
}
