//! Shared by the crates' reference tests (`#[path = ".../tests/support/reference_python.rs"]`):
//! the Python of the venv that `scripts/setup.sh` makes, which holds the reference
//! implementations (CVXOPT, Gymnasium). Each test binary uses a subset of these helpers.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The repository root.
pub fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `$RAC_PYTHON`, else `.venv/bin/python`, if it exists.
pub fn python() -> Option<PathBuf> {
    let venv = std::env::var_os("RAC_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo_root().join(".venv/bin/python"));
    venv.exists().then_some(venv)
}

/// The venv's Python, or `None` with a message when the reference is missing outside CI; under
/// CI (`CI` set) a missing reference fails the test.
pub fn python_or_skip(what: &str) -> Option<PathBuf> {
    let found = python();
    if found.is_none() {
        assert!(
            std::env::var_os("CI").is_none(),
            "{what}: the reference venv is missing under CI; run `bash scripts/setup.sh`"
        );
        eprintln!("{what}: skipped, no .venv (run `bash scripts/setup.sh` to install the Python references)");
    }
    found
}

/// A scratch path under the target directory for files a reference script writes.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"));
    dir.join(name)
}
