//! Writing to the terminal without dying with it.
//!
//! Rust's `println!` and `eprintln!` panic when the stream is closed or full (`rac-train envs |
//! head -1`, a training run whose terminal went away, `2>/dev/full`). So:
//! - [`note!`](crate::note) writes a line to stderr and ignores every error: messages about a
//!   run (progress, evaluations, warnings) never stop or kill it;
//! - [`say!`](crate::say) writes a line to stdout, the product of a command (a listing, a
//!   table, an evaluation's result), and returns an error where that fails: [`OutputClosed`]
//!   for a reader that went away (the command then ends quietly with exit 0, as `head` expects
//!   of the programs it reads), a one-line error naming the stream otherwise (a full disk: exit 2).

use std::io::Write;

/// Standard output was closed by its reader (a broken pipe): nothing more can be said, and
/// nothing is wrong; `rac-train` exits 0 without a message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OutputClosed;

impl std::fmt::Display for OutputClosed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("standard output was closed by its reader")
    }
}

impl std::error::Error for OutputClosed {}

/// Writes `text` to stdout and flushes; see the module doc for the errors.
pub fn stdout(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(OutputClosed.into()),
        Err(e) => Err(anyhow::anyhow!(
            "cannot write to standard output: {e} (redirect it to a file on a disk with space, or to /dev/null)"
        )),
    }
}

/// Writes `text` to stderr, ignoring any error.
pub fn stderr(text: &str) {
    let mut err = std::io::stderr().lock();
    let _ = err.write_all(text.as_bytes()).and_then(|()| err.flush());
}

/// `note!("...", args)`: a line to stderr that never fails (see the module doc).
#[macro_export]
macro_rules! note {
    ($($arg:tt)*) => {
        $crate::out::stderr(&format!("{}\n", format_args!($($arg)*)))
    };
}

/// `say!("...", args)?`: a line to stdout, an error where it cannot be written (see the
/// module doc).
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::out::stdout(&format!("{}\n", format_args!($($arg)*)))
    };
}
