//! The run directory's guards: a fresh run never clobbers another ([`prepare_fresh`]), one
//! process at a time holds a run ([`crate::train::checkpoint::lock::RunLock`]), and a resume may change only the settings that
//! do not define the run ([`check_resume`]). Every refusal happens before anything is written.

use crate::train::settings::{RunConfig, SETTINGS};
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// How a run starts in its directory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// A new run; refused where the directory already holds one.
    Fresh,
    /// Continue from `RUN_DIR/checkpoint/`.
    Resume,
    /// A new run that replaces whatever run the directory holds.
    Overwrite,
}

/// The files a run writes; a directory with any of them holds a run.
const RUN_FILES: &[&str] = &[
    "config.json",
    "eval.csv",
    "metrics.csv",
    "finished.json",
    "numerics.json",
    "checkpoint",
    "checkpoint.tmp",
    "checkpoint.old",
];

/// The run files in `dir` (TensorBoard event files included).
fn run_files(dir: &Path) -> Vec<PathBuf> {
    let mut found: Vec<PathBuf> = RUN_FILES
        .iter()
        .map(|f| dir.join(f))
        .filter(|p| p.exists())
        .collect();
    if let Ok(entries) = std::fs::read_dir(dir) {
        found.extend(entries.flatten().map(|e| e.path()).filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("events.out.tfevents."))
        }));
    }
    found
}

/// Makes `dir` ready for a fresh run: refused (nothing touched) if it holds a run, unless
/// `overwrite`, which removes that run's files first.
pub fn prepare_fresh(dir: &Path, overwrite: bool) -> Result<()> {
    let found = run_files(dir);
    if found.is_empty() {
        return Ok(());
    }
    if !overwrite {
        bail!(
            "{} already holds a run ({}): continue it with `--resume {}`, replace it with \
             `--overwrite`, or pick another --run-dir",
            dir.display(),
            found
                .iter()
                .filter_map(|p| p.file_name().and_then(|n| n.to_str()))
                .collect::<Vec<_>>()
                .join(", "),
            dir.display()
        );
    }
    for path in found {
        let removed = if path.is_dir() {
            std::fs::remove_dir_all(&path)
        } else {
            std::fs::remove_file(&path)
        };
        removed.with_context(|| format!("--overwrite: cannot remove {}", path.display()))?;
    }
    Ok(())
}

/// The settings that define a run (`fixed_on_resume` in [`SETTINGS`]) with their values in `c`:
/// what a checkpoint records of its run, so that a resume is checked against the checkpoint's
/// own record and not only against `config.json`, which a user can edit.
pub fn defining_settings(c: &RunConfig) -> serde_json::Map<String, serde_json::Value> {
    let all = serde_json::to_value(c).unwrap_or_default();
    SETTINGS
        .iter()
        .filter(|s| s.fixed_on_resume)
        .map(|s| (s.key.to_string(), all[s.key].clone()))
        .collect()
}

/// `wanted` against the settings a checkpoint recorded ([`defining_settings`]): a difference
/// means `config.json` was edited after the run started, and is refused with both values.
pub fn check_recorded(
    recorded: &serde_json::Map<String, serde_json::Value>,
    wanted: &RunConfig,
) -> Result<()> {
    let now = defining_settings(wanted);
    let changed: Vec<String> = recorded
        .iter()
        .filter(|(k, v)| now.get(*k).is_some_and(|w| w != *v))
        .map(|(k, v)| {
            format!(
                "{k}: the checkpoint was made with {v}, the run's config.json now says {}",
                now[k]
            )
        })
        .collect();
    if !changed.is_empty() {
        bail!(
            "the run's config.json no longer matches its checkpoint ({}): was config.json edited? Put the values back, or start a new run with another --run-dir",
            changed.join("; ")
        );
    }
    Ok(())
}

/// The run files in `dir` that are there but are not regular files (a directory or a symlink to
/// a device in the place of `eval.csv`, ...): refused before a resume writes anything.
pub fn check_run_files(dir: &Path) -> Result<()> {
    for name in [
        "config.json",
        "eval.csv",
        "metrics.csv",
        "perf.csv",
        "finished.json",
        "numerics.json",
    ] {
        let path = dir.join(name);
        match std::fs::metadata(&path) {
            Ok(m) if !m.is_file() => bail!(
                "{} is not a regular file (a directory, a device or a link to one): a run's files must be plain files; move it away, or start the run afresh with --overwrite",
                path.display()
            ),
            Ok(_) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => bail!("cannot read {}: {e}", path.display()),
        }
    }
    Ok(())
}

/// Refuses a resume whose settings (`wanted`) differ from the run's saved ones (`saved`) in a
/// setting that defines the run (`fixed_on_resume` in the settings table), naming each with
/// both values.
pub fn check_resume(saved: &RunConfig, wanted: &RunConfig) -> Result<()> {
    let (a, b) = (serde_json::to_value(saved)?, serde_json::to_value(wanted)?);
    let changed: Vec<String> = SETTINGS
        .iter()
        .filter(|s| s.fixed_on_resume && a[s.key] != b[s.key])
        .map(|s| format!("{}: the run has {}, given {}", s.key, a[s.key], b[s.key]))
        .collect();
    if !changed.is_empty() {
        bail!(
            "--resume cannot change what defines the run ({}); drop those flags, or start a new \
             run with another --run-dir",
            changed.join("; ")
        );
    }
    Ok(())
}

pub use crate::train::checkpoint::lock::RunLock;
