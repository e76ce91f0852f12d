//! Ctrl-C: the handler sets a flag that the loop (and a long evaluation) reads between steps, so
//! that a run stops at a step boundary with a checkpoint.

use std::sync::atomic::{AtomicBool, Ordering};

/// Set by Ctrl-C: the loop saves a checkpoint and stops.
static STOP: AtomicBool = AtomicBool::new(false);

/// Whether Ctrl-C asked the run to stop (long evaluations check it too).
pub(crate) fn stop_requested() -> bool {
    STOP.load(Ordering::SeqCst)
}

pub(crate) fn install_ctrl_c() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if let Err(e) = ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst)) {
            eprintln!("warning: Ctrl-C will not save a checkpoint ({e})");
        }
    });
}
