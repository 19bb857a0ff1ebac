//! The dynamics algorithms allocate nothing once `DynamicsData` exists.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use hand_dynamics::{
    aba, coriolis_matrix, crba, forward_dynamics, gravity, kinetic_energy, nonlinear_effects,
    potential_energy, rnea, DynamicsData,
};
use hand_kinematics::builtin;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn dynamics_hot_calls_do_not_allocate() {
    for name in ["seed_hand", "seed_finger_coupled", "biomimetic_hand"] {
        let model = builtin::by_name(name).unwrap();
        let mut data = DynamicsData::new(&model);
        let q: Vec<f64> = (0..model.nq()).map(|i| 0.1 * i as f64).collect();
        let v: Vec<f64> = (0..model.nq()).map(|i| 0.5 - 0.1 * i as f64).collect();
        let a: Vec<f64> = (0..model.nq()).map(|i| 0.2 * i as f64 - 1.0).collect();
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        for _ in 0..5 {
            rnea(&model, &mut data, &q, &v, &a).unwrap();
            nonlinear_effects(&model, &mut data, &q, &v).unwrap();
            crba(&model, &mut data, &q).unwrap();
            coriolis_matrix(&model, &mut data, &q, &v).unwrap();
            gravity(&model, &mut data, &q).unwrap();
            forward_dynamics(&model, &mut data, &q, &v, &a).unwrap();
            if !model.has_couplings() {
                aba(&model, &mut data, &q, &v, &a).unwrap();
            }
            kinetic_energy(&model, &mut data, &q, &v).unwrap();
            potential_energy(&model, &mut data, &q).unwrap();
        }
        let count = ALLOCATIONS.load(Ordering::SeqCst) - before;
        assert_eq!(count, 0, "{name}: {count} allocations");
    }
}
