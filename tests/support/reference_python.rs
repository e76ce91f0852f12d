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

/// The venv's Python. A missing reference fails the test with the command that installs it,
/// unless the developer opts out with `RAC_SKIP_REFERENCE=1`: then `None`, and the test output
/// says `SKIPPED`.
pub fn python_or_skip(what: &str) -> Option<PathBuf> {
    let found = python();
    if found.is_none() {
        assert!(
            std::env::var_os("RAC_SKIP_REFERENCE").is_some_and(|v| v == "1"),
            "{what}: the reference venv (.venv/bin/python or $RAC_PYTHON) is missing: run \
             `bash scripts/setup.sh` (or set RAC_SKIP_REFERENCE=1 to skip the reference tests)"
        );
        eprintln!("SKIPPED {what}: no reference venv and RAC_SKIP_REFERENCE=1");
    }
    found
}

/// A scratch path under the target directory for files a reference script writes.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"));
    dir.join(name)
}
