//! The `rac-train` binary as rac-train's integration tests call it (shared via `#[path]`).
#![allow(dead_code)]

use std::process::{Command, Output};

/// Runs `rac-train ARGS` and collects its output.
pub fn rac(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rac-train"))
        .args(args)
        .output()
        .expect("the rac-train binary runs")
}

/// `rac-train ARGS` fails with exit code 2 and a message containing `needle`, without a panic
/// or a backtrace.
pub fn assert_one_line_error(args: &[&str], needle: &str) {
    let out = rac(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: want {needle:?} in {err}");
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "{args:?}: {err}"
    );
}

/// A path `name` under the test's scratch folder, removed if an earlier run left it.
pub fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Asserts that a `rac-train` process succeeded, showing its stderr if not.
pub fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
