//! Support shared by the tests of the dexhand crates, and the home of the
//! cross-crate tests (`tests/tests/`).
//!
//! - [`CountingAllocator`]: a global allocator that counts the allocations of
//!   each thread, so a test binary can prove that a hot call allocates
//!   nothing (declare it with `#[global_allocator]`, then compare
//!   [`allocation_count`] before and after the call).
//! - [`shared_path`]: files of `../shared/` (real hand models, EMG
//!   recordings), found beside the checkout wherever it is cloned.
//! - `nn_fixtures` (feature `nn`): a random network of the paper's shape
//!   and the metadata of an untrained one, for the tests of the EMG force
//!   paths in hand-control and hand-experiments.

#[cfg(feature = "nn")]
pub mod nn_fixtures;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::{Path, PathBuf};

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// The system allocator, counting every `alloc` and `realloc` of the
/// calling thread (other test threads do not disturb the count).
pub struct CountingAllocator;

#[inline]
fn count_one() {
    // `try_with`: the thread-local may be gone while a thread shuts down.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every call forwards to `System` unchanged; the counter is a
// const-initialised thread-local `Cell` that never allocates.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count_one();
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Allocations made so far by the calling thread (when the binary's global
/// allocator is a [`CountingAllocator`]; always 0 otherwise).
pub fn allocation_count() -> usize {
    ALLOCATIONS.try_with(|c| c.get()).unwrap_or(0)
}

/// `relative` under the folder of third-party data: `$DEXHAND_SHARED` when
/// set, else the `shared/` folder that sits beside the checkout (the first
/// ancestor of this crate holding `shared/<relative>`; the rule of
/// `scripts/shared_dir.sh`), or an error message saying where it was looked
/// for.
pub fn shared_path(relative: &str) -> Result<PathBuf, String> {
    if let Some(root) = std::env::var_os("DEXHAND_SHARED") {
        let path = PathBuf::from(&root).join(relative);
        return if path.exists() {
            Ok(path)
        } else {
            Err(format!(
                "{} (from DEXHAND_SHARED) not found; `scripts/fetch_shared.sh {}` downloads it",
                path.display(),
                PathBuf::from(root).display()
            ))
        };
    }
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    here.ancestors()
        .map(|a| a.join("shared").join(relative))
        .find(|p| p.exists())
        .ok_or_else(|| {
            format!(
                "shared/{relative} not found beside {}: run `scripts/fetch_shared.sh` \
                 (downloads the third-party data into ../shared) or set DEXHAND_SHARED",
                here.display()
            )
        })
}

/// The models the algorithm property tests run on: every built-in model and
/// the real Allegro and LEAP hands of `shared/models` (as paths relative to
/// `shared/models/`); [`model_source`] turns an entry into what
/// `hand_kinematics::builtin::load` takes.
pub const TEST_MODELS: &[&str] = &[
    "seed_finger",
    "seed_finger_coupled",
    "seed_hand",
    "biomimetic_hand",
    "modular_hand",
    "allegro_hand/allegro_hand_right.urdf",
    "leap_hand/leap_hand_right.urdf",
];

/// A [`TEST_MODELS`] entry as a built-in name or, for a `.urdf`, the full
/// path of `shared/models/<entry>`.
pub fn model_source(entry: &str) -> Result<String, String> {
    if !entry.ends_with(".urdf") {
        return Ok(entry.to_string());
    }
    let path = shared_path(&format!("models/{entry}"))?;
    Ok(path.display().to_string())
}
