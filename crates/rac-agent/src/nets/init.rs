//! Seeded initialization. Burn's device generator, which `Module` initialization and
//! `Tensor::random` draw from, is one per process: two threads that seed it and draw from it at
//! the same time interleave their draws, and each gets the numbers of neither seed.
//!
//! [`hold`] takes the generator for the calling thread (one process-wide lock, reentrant on
//! its thread); [`seeded`] seeds it and builds under that hold. Learners built at the same time
//! (a population's members) each get the networks of their own seed; a test that draws from
//! the generator holds it for its whole body, so that tests run side by side do not draw from
//! each other's streams.

use burn::tensor::Device;
use std::cell::Cell;
use std::sync::{Mutex, MutexGuard};

static GENERATOR: Mutex<()> = Mutex::new(());

thread_local! {
    /// How many [`Hold`]s the current thread has open.
    static DEPTH: Cell<usize> = const { Cell::new(0) };
}

/// The device generator held by this thread until dropped (see [`hold`]).
pub struct Hold {
    _lock: Option<MutexGuard<'static, ()>>,
}

impl Drop for Hold {
    fn drop(&mut self) {
        DEPTH.with(|d| d.set(d.get() - 1));
    }
}

/// Hold the device generator: no other thread seeds it or draws through [`seeded`] or a
/// [`Hold`] until the returned value is dropped. A thread that already holds it gets a nested
/// hold at once.
pub fn hold() -> Hold {
    let nested = DEPTH.with(|d| d.get() > 0);
    let lock = if nested {
        None
    } else {
        Some(
            GENERATOR
                .lock()
                .unwrap_or_else(|poisoned| poisoned.into_inner()),
        )
    };
    DEPTH.with(|d| d.set(d.get() + 1));
    Hold { _lock: lock }
}

/// `build()` run with the device generator seeded to `seed` and held (see [`hold`]) from the
/// seeding to the end of `build`.
pub fn seeded<T>(dev: &Device, seed: u64, build: impl FnOnce() -> T) -> T {
    let _hold = hold();
    dev.seed(seed);
    build()
}
