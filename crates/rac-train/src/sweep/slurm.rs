//! `--emit slurm`: a Slurm job-array script, one array task per run, each running
//! `rac-train sweep --config FILE --index $SLURM_ARRAY_TASK_ID` (so a task skips a finished
//! run and resumes a killed one, as the local sweep does).

use super::Sweep;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

fn absolute(p: &Path) -> Result<PathBuf> {
    std::path::absolute(p).with_context(|| format!("cannot make {} absolute", p.display()))
}

/// Single-quoted for bash.
fn quote(p: &Path) -> String {
    format!("'{}'", p.display().to_string().replace('\'', r"'\''"))
}

/// Refuses a path that cannot be written into the script safely: a line break (it would end a
/// comment or an `#SBATCH` line and inject the rest), or, for a path in an `#SBATCH` line
/// (`in_directive`), any whitespace (sbatch splits the line there).
fn check_path(p: &Path, in_directive: bool) -> Result<()> {
    let text = p.display().to_string();
    if text.chars().any(char::is_control) || (in_directive && text.chars().any(char::is_whitespace))
    {
        anyhow::bail!(
            "--emit slurm: the path {text:?} has {} and cannot go into the job script: use a path \
             without it",
            if in_directive {
                "whitespace or a control character"
            } else {
                "a control character"
            }
        );
    }
    Ok(())
}

/// Writes `OUT/sweep.slurm` (and every run's `run.toml`); at most `jobs` tasks run at once.
/// Returns the script's path. Slurm sends SIGUSR1 to the batch shell two minutes before a
/// task's time limit (`--signal=B:USR1@120`), and SIGTERM on a preemption or `scancel`; the
/// shell passes either on to the run, which stops with a checkpoint and exit status 3, and the
/// task requeues itself, so the next start resumes it. With `population = Some(K)` each task
/// trains K points as one population (`--population K --index I`: the I-th group of K), on
/// 2K cores.
pub fn emit_slurm(sweep: &Sweep, jobs: usize, population: Option<usize>) -> Result<PathBuf> {
    let k = population.unwrap_or(1).max(1);
    let tasks = sweep.points.len().div_ceil(k);
    let pack = match population {
        Some(k) => format!(" --population {k}"),
        None => String::new(),
    };
    let exe = super::exec::rac_binary()?;
    let cwd = std::env::current_dir()?;
    let out = absolute(&sweep.out)?;
    check_path(&out, true)?;
    for p in [exe.as_path(), cwd.as_path(), sweep.file.as_path()]
        .into_iter()
        .chain(sweep.points.iter().map(|p| p.dir.as_path()))
    {
        check_path(p, false)?;
    }
    sweep.write_run_files()?;
    let mut listing = String::new();
    for (i, p) in sweep.points.iter().enumerate() {
        listing.push_str(&format!("#   {}: {}\n", i / k, p.dir.display()));
    }
    let script = format!(
        "#!/bin/bash\n\
         # rac sweep {file}: {n} runs, written by `rac-train sweep --emit slurm`.\n\
         # Submit with: sbatch {script}\n\
         # Each task runs one grid point (skipped if finished, resumed from its checkpoint if killed).\n\
         {listing}\
         #SBATCH --job-name=rac-sweep\n\
         #SBATCH --array=0-{last}%{jobs}\n\
         #SBATCH --cpus-per-task={cpus}\n\
         #SBATCH --output={out}/slurm-%A_%a.log\n\
         #SBATCH --signal=B:USR1@120\n\
         #SBATCH --requeue\n\
         set -uo pipefail\n\
         cd {cwd} || exit 2\n\
         # The run stops with a checkpoint on SIGUSR1 or SIGTERM (exit status 3); then the task requeues.\n\
         {exe} sweep --config {file}{pack} --index \"$SLURM_ARRAY_TASK_ID\" &\n\
         pid=$!\n\
         trap 'kill -USR1 \"$pid\" 2>/dev/null' USR1\n\
         trap 'kill -TERM \"$pid\" 2>/dev/null' TERM\n\
         wait \"$pid\"; status=$?\n\
         while kill -0 \"$pid\" 2>/dev/null; do wait \"$pid\"; status=$?; done\n\
         if [ \"$status\" = 3 ]; then\n\
         \x20 scontrol requeue \"${{SLURM_ARRAY_JOB_ID}}_${{SLURM_ARRAY_TASK_ID}}\"\n\
         fi\n\
         exit \"$status\"\n",
        file = quote(&absolute(&sweep.file)?),
        n = sweep.points.len(),
        script = quote(&out.join("sweep.slurm")),
        last = tasks.saturating_sub(1),
        cpus = 2 * k,
        jobs = jobs.max(1),
        out = out.display(),
        cwd = quote(&cwd),
        exe = quote(&exe),
    );
    let path = sweep.out.join("sweep.slurm");
    std::fs::create_dir_all(&sweep.out)?;
    std::fs::write(&path, script).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path)
}
