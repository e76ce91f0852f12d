//! Running a sweep's points: all of them as local child processes, `jobs` at a time, or one of
//! them in this process (what a Slurm array task does).

use super::{Point, Status, Sweep};
use crate::train::session::stop::{install_stop_handler, stop_requested};
use anyhow::{bail, Context, Result};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// This binary's path. A binary rebuilt while the sweep runs (`cargo build` replaces the file)
/// shows on Linux as `PATH (deleted)`: the rebuilt one at `PATH` runs the next runs.
pub(super) fn rac_binary() -> Result<std::path::PathBuf> {
    let exe = std::env::current_exe().context("cannot find the rac-train binary")?;
    let text = exe.to_string_lossy();
    Ok(match text.strip_suffix(" (deleted)") {
        Some(path) => std::path::PathBuf::from(path),
        None => exe,
    })
}

/// The command line that runs (or continues) `point` with this binary.
fn command(point: &Point) -> Result<Command> {
    let mut cmd = Command::new(rac_binary()?);
    match point.status() {
        Status::Resume => cmd
            .arg("--resume")
            .arg(&point.dir)
            .arg("--total-steps")
            .arg(point.config.total_steps.to_string()),
        _ => cmd
            .arg("--config")
            .arg(point.dir.join("run.toml"))
            .arg("--run-dir")
            .arg(&point.dir)
            // The sweep owns its directories: a point with no checkpoint starts over.
            .arg("--overwrite"),
    };
    Ok(cmd)
}

fn interrupt(child: &Child) {
    // rac-train saves a checkpoint on SIGINT; `kill` avoids a libc dependency.
    let _ = Command::new("kill")
        .arg("-INT")
        .arg(child.id().to_string())
        .status();
}

/// Runs one point as a child process, its output appended to `DIR/train.log`.
fn spawn_and_wait(point: &Point) -> Result<()> {
    let log_path = point.dir.join("train.log");
    let log = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&log_path)
        .with_context(|| format!("cannot open {}", log_path.display()))?;
    let mut child = command(point)?
        .stdin(Stdio::null())
        .stdout(log.try_clone()?)
        .stderr(log)
        .spawn()
        .context("cannot start rac-train")?;
    let mut signalled = false;
    loop {
        if let Some(status) = child.try_wait()? {
            if status.success() {
                return Ok(());
            }
            if signalled && status.code() == Some(crate::train::EXIT_INTERRUPTED.into()) {
                return Ok(()); // stopped with a checkpoint: the sweep resumes it next time
            }
            bail!("exited with {status}; see {}", log_path.display());
        }
        if stop_requested() && !signalled {
            interrupt(&child);
            signalled = true;
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
    }
}

/// Runs every point not done yet, `jobs` at a time; prints a line per run and a summary.
/// Fails (after all runs) if any run failed; a run that diverged (`finished.json` says
/// `non_finite`) is a result and is listed, not counted as a failure; a run that another
/// rac-train is training (its lock held: another sweep of the same file, here or on another
/// node) is left to it and listed, not started and not counted as a failure, so that several
/// sweeps of one file share its runs.
pub fn run_local(sweep: &Sweep, jobs: usize) -> Result<()> {
    sweep.write_run_files()?;
    let todo: Vec<&Point> = sweep
        .points
        .iter()
        .filter(|p| p.status() != Status::Done)
        .collect();
    crate::note!(
        "sweep {}: {} runs, {} done already, {} to run, {} at a time",
        sweep.file.display(),
        sweep.points.len(),
        sweep.points.len() - todo.len(),
        todo.len(),
        jobs.max(1)
    );
    // A signal (Ctrl-C, SIGTERM, SIGUSR1): no new run starts; running ones get SIGINT (they
    // save a checkpoint).
    install_stop_handler();
    let next = AtomicUsize::new(0);
    let failed = Mutex::new(Vec::new());
    let diverged = Mutex::new(Vec::new());
    let busy = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..jobs.max(1).min(todo.len().max(1)) {
            s.spawn(|| loop {
                if stop_requested() {
                    return;
                }
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(point) = todo.get(i) else { return };
                let how = match point.status() {
                    Status::Resume => "resuming",
                    _ => "starting",
                };
                if let Some(why) = crate::train::held_elsewhere(&point.dir) {
                    crate::note!("[{}/{}] left to its trainer: {why}", i + 1, todo.len());
                    busy.lock().unwrap().push(point.label());
                    continue;
                }
                crate::note!("[{}/{}] {how} {}", i + 1, todo.len(), point.label());
                match spawn_and_wait(point) {
                    Ok(()) if stop_requested() => {
                        crate::note!("interrupted {} (checkpoint saved)", point.label())
                    }
                    Ok(()) => crate::note!("done {}", point.label()),
                    // A run that stopped on a non-finite loss is a result, not a failure.
                    Err(e) => match point.diverged() {
                        Some(step) => {
                            report_diverged(point, step, "see its train.log");
                            diverged.lock().unwrap().push(point.label());
                        }
                        // Taken by another process between the check above and the start.
                        None if crate::train::held_elsewhere(&point.dir).is_some() => {
                            crate::note!("left to its trainer: {}", point.label());
                            busy.lock().unwrap().push(point.label());
                        }
                        None => {
                            crate::note!("FAILED {}: {e:#}", point.label());
                            failed.lock().unwrap().push(point.label());
                        }
                    },
                }
            });
        }
    });
    let failed = failed.into_inner().unwrap();
    if stop_requested() {
        // Exit status 3, as an interrupted run: resumable, not failed.
        return Err(crate::train::Interrupted {
            step: 0,
            run_dir: sweep.out.clone(),
            population: true,
        }
        .into());
    }
    if !failed.is_empty() {
        bail!("{} runs failed: {}", failed.len(), failed.join(", "));
    }
    let diverged = diverged.into_inner().unwrap();
    if !diverged.is_empty() {
        crate::note!("{} runs diverged: {}", diverged.len(), diverged.join(", "));
    }
    report_busy(&busy.into_inner().unwrap());
    crate::note!(
        "sweep done; plot it with `rac-train plot {}`",
        sweep.out.display()
    );
    Ok(())
}

/// The closing line of a sweep or population that left runs to another rac-train training
/// them (nothing when it left none).
pub(super) fn report_busy(busy: &[String]) {
    if !busy.is_empty() {
        crate::note!(
            "{} runs left to the rac-train training them: {} (the same command run again once they end skips them, or says what is left of them)",
            busy.len(),
            busy.join(", ")
        );
    }
}

/// Runs point `index` (0-based, the order of `--list`) in this process: skipped if done,
/// resumed if it has a checkpoint.
pub fn run_one(sweep: &Sweep, index: usize) -> Result<(), crate::Error> {
    run_point(sweep, index).map_err(crate::Error::from)
}

/// [`run_one`], its errors as one chain.
fn run_point(sweep: &Sweep, index: usize) -> Result<()> {
    let Some(point) = sweep.points.get(index) else {
        bail!(
            "--index {index} is out of range: the sweep has {} runs (indices 0 to {})",
            sweep.points.len(),
            sweep.points.len().saturating_sub(1)
        );
    };
    let Some(start) = start_of(point)? else {
        return Ok(());
    };
    let result = crate::spec::parse_regularizer(&point.config.reg)
        .and_then(|reg| crate::train::train_in(&point.config, reg, start));
    settle(point, result)
}

/// How `point` starts in this process, its `run.toml` written: `None` (said) when it is
/// finished already; resumed where it has a checkpoint; else afresh (the sweep owns its
/// directories: a point with no checkpoint starts over).
pub(super) fn start_of(point: &Point) -> Result<Option<crate::train::Start>> {
    point.write_run_file()?;
    Ok(match point.status() {
        Status::Done => {
            crate::note!("{}: finished already, skipped", point.label());
            None
        }
        Status::Resume => Some(crate::train::Start::Resume),
        Status::Fresh => Some(crate::train::Start::Overwrite),
    })
}

/// `point`'s outcome as a sweep counts it: as in a local sweep, a run that diverged is a
/// result (a Slurm array does not mark its task failed, and the sweep skips it when it runs
/// again).
pub(super) fn settle(point: &Point, result: Result<()>) -> Result<()> {
    match (result, point.diverged()) {
        (Err(e), Some(step)) => {
            crate::note!("{e:#}");
            report_diverged(point, step, "see the error above");
            Ok(())
        }
        (result, _) => result,
    }
}

/// The line a sweep prints for a run that diverged; `log` says where its diagnostic is.
fn report_diverged(point: &Point, step: usize, log: &str) {
    crate::note!(
        "diverged {} after step {step} (a non-finite loss or weight; {log}; skipped when the sweep runs again)",
        point.label()
    );
}
