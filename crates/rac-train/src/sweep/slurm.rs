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

/// Writes `OUT/sweep.slurm` (and every run's `run.toml`); at most `jobs` tasks run at once.
/// Returns the script's path.
pub fn emit_slurm(sweep: &Sweep, jobs: usize) -> Result<PathBuf> {
    sweep.write_run_files()?;
    let exe = super::exec::rac_binary()?;
    let cwd = std::env::current_dir()?;
    let out = absolute(&sweep.out)?;
    let mut listing = String::new();
    for (i, p) in sweep.points.iter().enumerate() {
        listing.push_str(&format!("#   {i}: {}\n", p.dir.display()));
    }
    let script = format!(
        "#!/bin/bash\n\
         # rac sweep {file}: {n} runs, written by `rac-train sweep --emit slurm`.\n\
         # Submit with: sbatch {script}\n\
         # Each task runs one grid point (skipped if finished, resumed from its checkpoint if killed).\n\
         {listing}\
         #SBATCH --job-name=rac-sweep\n\
         #SBATCH --array=0-{last}%{jobs}\n\
         #SBATCH --cpus-per-task=2\n\
         #SBATCH --output={out}/slurm-%A_%a.log\n\
         set -euo pipefail\n\
         cd {cwd}\n\
         exec {exe} sweep --config {file} --index \"$SLURM_ARRAY_TASK_ID\"\n",
        file = quote(&absolute(&sweep.file)?),
        n = sweep.points.len(),
        script = quote(&out.join("sweep.slurm")),
        last = sweep.points.len().saturating_sub(1),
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
