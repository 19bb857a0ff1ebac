//! The generator allocates its buffers once: the number of allocations does
//! not grow with the number of samples (no per-sample or per-spike
//! allocation), at 1 kHz and through the 200 Hz decimation.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use hand_nn::emg::synthetic::{generate, Grasp, SyntheticConfig};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations(config: &SyntheticConfig) -> usize {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let rec = generate(config, Grasp::PowerGrasp, 5).unwrap();
    let after = ALLOCATIONS.load(Ordering::Relaxed);
    assert!(rec.force.iter().any(|f| *f > 1.0));
    after - before
}

#[test]
fn allocation_count_is_independent_of_duration() {
    for base in [SyntheticConfig::default(), SyntheticConfig::myo_200hz()] {
        let short = allocations(&SyntheticConfig {
            duration_s: 3.0,
            ..base.clone()
        });
        let long = allocations(&SyntheticConfig {
            duration_s: 12.0,
            ..base.clone()
        });
        assert_eq!(short, long, "{short} allocations for 3 s, {long} for 12 s");
        assert!(short < 100, "{short}");
    }
}
