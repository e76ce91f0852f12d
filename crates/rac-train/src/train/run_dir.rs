//! The run directory's guards: a fresh run never clobbers another ([`prepare_fresh`]), one
//! process at a time holds a run ([`RunLock`]), and a resume may change only the settings that
//! do not define the run ([`check_resume`]). Every refusal happens before anything is written.

use super::settings::{RunConfig, SETTINGS};
use anyhow::{bail, Context, Result};
use std::io::Write;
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

/// `RUN_DIR/rac.lock`: held by the process that trains in the directory (its pid inside),
/// removed when the run ends. A lock whose process is gone (killed) is stale and taken over.
#[derive(Debug)]
pub struct RunLock {
    path: PathBuf,
    /// The directories `acquire` created, innermost first: removed again at the end if they are
    /// empty, so that a run refused before it wrote anything (a bad device, an unknown env)
    /// leaves no directory behind.
    created: Vec<PathBuf>,
}

impl RunLock {
    /// Takes the lock of `dir` (creating the directory), or says which process holds it.
    pub fn acquire(dir: &Path) -> Result<Self> {
        let created: Vec<PathBuf> = dir
            .ancestors()
            .take_while(|d| !d.as_os_str().is_empty() && !d.exists())
            .map(Path::to_path_buf)
            .collect();
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create the run directory {}", dir.display()))?;
        let path = dir.join("rac.lock");
        for _ in 0..2 {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut file) => {
                    writeln!(file, "{}", std::process::id())
                        .and_then(|()| file.sync_all())
                        .with_context(|| format!("cannot write {}", path.display()))?;
                    return Ok(RunLock { path, created });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let holder = std::fs::read_to_string(&path).unwrap_or_default();
                    let pid: Option<u32> = holder.trim().parse().ok();
                    if pid.is_some_and(alive) {
                        bail!(
                            "another rac-train (pid {}) is training in {}: wait for it, or stop \
                             it first (a lock it left behind when killed is taken over)",
                            pid.unwrap_or_default(),
                            dir.display()
                        );
                    }
                    eprintln!(
                        "note: {} was left by a process that is gone (pid {}); taking it over",
                        path.display(),
                        holder.trim()
                    );
                    let _ = std::fs::remove_file(&path);
                }
                Err(e) => {
                    return Err(e).with_context(|| format!("cannot create {}", path.display()))
                }
            }
        }
        bail!("cannot take the lock {}", path.display())
    }
}

impl Drop for RunLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
        // `remove_dir` removes only empty directories: a run that wrote anything keeps its own.
        for dir in &self.created {
            if std::fs::remove_dir(dir).is_err() {
                break;
            }
        }
    }
}

/// Whether process `pid` exists (Linux: `/proc/PID`; elsewhere every pid counts as alive, so a
/// stale lock is removed by hand).
fn alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return false;
    }
    if cfg!(target_os = "linux") {
        Path::new(&format!("/proc/{pid}")).exists()
    } else {
        true
    }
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
