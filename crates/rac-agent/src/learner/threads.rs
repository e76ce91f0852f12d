//! Two jobs side by side on two threads, each in its own single-thread rayon pool.
//!
//! RAC's critic step and actor step read the same snapshot of the networks (the actor loss uses
//! the critics before their step, Section 4), so they are independent and can run at once. Each
//! runs inside a one-thread pool so that Burn's matmuls run inline on that thread (gemm's own
//! split over rayon's threads was slower than one thread at SAC's sizes; docs/design.md has the
//! measurement), and two independent halves use two cores without that synchronization.

//!
//! The pools belong to the calling thread (made on its first update), so that learners on
//! several threads (a population's members) each get their two threads.

use rayon::{ThreadPool, ThreadPoolBuilder};

thread_local! {
    static POOLS: [ThreadPool; 2] = {
        let pool = |i: usize| {
            ThreadPoolBuilder::new()
                .num_threads(1)
                .thread_name(move |_| format!("rac-learner-{i}"))
                .build()
                .expect("a one-thread rayon pool can be built")
        };
        [pool(0), pool(1)]
    };
}

/// Runs `a` and `b` at the same time, each on its own thread with matmuls kept single-threaded,
/// and returns both results. A panic in either is passed on.
pub fn side_by_side<RA: Send, RB: Send>(
    a: impl FnOnce() -> RA + Send,
    b: impl FnOnce() -> RB + Send,
) -> (RA, RB) {
    POOLS.with(|[pa, pb]| {
        std::thread::scope(|s| {
            let hb = s.spawn(|| pb.install(b));
            let ra = pa.install(a);
            match hb.join() {
                Ok(rb) => (ra, rb),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        })
    })
}
