//! SIGINT (Ctrl-C), SIGTERM, SIGHUP and SIGUSR1: the handler sets a flag that the loop (and a
//! long evaluation, and a sweep) reads between steps, so that a run stops at a step boundary
//! with a checkpoint.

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
    /// The run directory (of a population: the root of its members).
    pub run_dir: std::path::PathBuf,
    /// A population's members were interrupted: the same command resumes them all.
    pub population: bool,
}

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.population {
            return write!(
                f,
                "interrupted: every member under {} saved a checkpoint; run the same command again to resume them",
                self.run_dir.display()
            );
        }
        write!(
            f,
            "interrupted at step {}: checkpoint saved; continue with `{} --resume {}`",
            self.step,
            program(),
            self.run_dir.display()
        )
    }
}

/// How the user started rac-train, for a command to repeat: `cargo run -p rac-train --` under
/// `cargo run` (which sets `CARGO_PKG_NAME` for the program it runs; a user who ran it that way
/// may have no `rac-train` on their PATH), else the program as it was invoked.
pub(crate) fn program() -> String {
    if std::env::var_os("CARGO").is_some()
        && std::env::var("CARGO_PKG_NAME").as_deref() == Ok("rac-train")
    {
        return "cargo run -p rac-train --".into();
    }
    match std::env::args().next() {
        Some(arg0) if arg0.contains('/') => arg0,
        _ => "rac-train".into(),
    }
}

impl std::error::Error for Interrupted {}

/// The exit status of an interrupted, resumable run.
pub const EXIT_INTERRUPTED: u8 = 3;

/// Installs the handler of SIGINT (Ctrl-C), SIGTERM (what Slurm and Kubernetes send before a
/// kill), SIGHUP and SIGUSR1 (the warning signal Slurm's `--signal=B:USR1@120` sends before a
/// time limit): each sets the flag; the loop saves a checkpoint at the next step boundary. A
/// second signal while the checkpoint is written only sets the flag again. Installed once per
/// process (a sweep and the run it drives share it).
pub(crate) fn install_stop_handler() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if let Err(e) = ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst)) {
            crate::note!("warning: Ctrl-C and SIGTERM will not save a checkpoint ({e})");
        }
        #[cfg(unix)]
        install_usr1();
    });
}

/// SIGUSR1 sets the flag (ctrlc covers INT, TERM and HUP only).
#[cfg(unix)]
fn install_usr1() {
    extern "C" fn on_usr1(_: libc::c_int) {
        // An atomic store is async-signal-safe.
        STOP.store(true, Ordering::SeqCst);
    }
    // SAFETY: the handler only stores to an atomic; `sigaction` with an empty mask and
    // SA_RESTART is the documented way to install it.
    let ok = unsafe {
        let mut action: libc::sigaction = std::mem::zeroed();
        action.sa_sigaction = on_usr1 as extern "C" fn(libc::c_int) as libc::sighandler_t;
        action.sa_flags = libc::SA_RESTART;
        libc::sigemptyset(&mut action.sa_mask);
        libc::sigaction(libc::SIGUSR1, &action, std::ptr::null_mut()) == 0
    };
    if !ok {
        crate::note!("warning: SIGUSR1 will not save a checkpoint");
    }
}
