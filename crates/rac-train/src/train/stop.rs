//! Ctrl-C and SIGTERM: the handler sets a flag that the loop (and a long evaluation) reads between steps, so
//! that a run stops at a step boundary with a checkpoint.

use std::sync::atomic::{AtomicBool, Ordering};

/// Set by a signal: the loop saves a checkpoint and stops.
static STOP: AtomicBool = AtomicBool::new(false);

/// Whether Ctrl-C asked the run to stop (long evaluations check it too).
pub(crate) fn stop_requested() -> bool {
    STOP.load(Ordering::SeqCst)
}

/// The error of a run stopped by a signal after a checkpoint: `rac-train` exits with status 3
/// ("interrupted, resumable") and the message says how to continue.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Interrupted {
    /// The step of the checkpoint it saved.
    pub step: usize,
    /// The run directory.
    pub run_dir: std::path::PathBuf,
}

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "interrupted at step {}: checkpoint saved; continue with `rac-train --resume {}`",
            self.step,
            self.run_dir.display()
        )
    }
}

impl std::error::Error for Interrupted {}

/// The exit status of an interrupted, resumable run.
pub const EXIT_INTERRUPTED: u8 = 3;

/// Installs the handler of SIGINT (Ctrl-C), SIGTERM (what Slurm and Kubernetes send before a
/// kill) and SIGHUP: each sets the flag; the loop saves a checkpoint at the next step boundary.
pub(crate) fn install_ctrl_c() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if let Err(e) = ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst)) {
            eprintln!("warning: Ctrl-C and SIGTERM will not save a checkpoint ({e})");
        }
    });
}
