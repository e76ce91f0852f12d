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

/// The cluster settings of the emitted script (`sweep --emit slurm --partition P --time T`).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SlurmOptions {
    /// `#SBATCH --partition`; none: the cluster's default partition, which must exist.
    pub partition: Option<String>,
    /// `#SBATCH --time` in one of Slurm's forms (`MM`, `MM:SS`, `HH:MM:SS`, `D-HH`,
    /// `D-HH:MM`, `D-HH:MM:SS`); none: the partition's limit.
    pub time: Option<String>,
    /// `#SBATCH --cpus-per-task`; none: 2 per run of a task (a run keeps about 1.76 cores busy).
    pub cpus_per_task: Option<usize>,
    /// Each task trains its population as one stack (`--stacked`; with a population only).
    pub stacked: bool,
}

/// Seconds before the time limit at which Slurm warns a task (`--signal=B:USR1@120`).
const WARNING_SECONDS: u64 = 120;
/// The least a task needs after the warning to save its checkpoint and requeue.
const SAVE_SECONDS: u64 = 60;

/// A Slurm time limit in seconds (see [`SlurmOptions::time`]).
pub fn parse_time(text: &str) -> Result<u64> {
    let bad = || {
        anyhow::anyhow!(
            "--time {text:?} is not a Slurm time limit: use MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS, e.g. --time 04:00:00"
        )
    };
    let num = |s: &str| s.parse::<u64>().map_err(|_| bad());
    let (days, rest) = match text.split_once('-') {
        Some((d, r)) => (Some(num(d)?), r),
        None => (None, text),
    };
    let parts: Vec<u64> = rest.split(':').map(num).collect::<Result<_>>()?;
    let (h, m, s) = match (days.is_some(), parts.as_slice()) {
        (false, [m]) => (0, *m, 0),
        (false, [m, s]) => (0, *m, *s),
        (false, [h, m, s]) | (true, [h, m, s]) => (*h, *m, *s),
        (true, [h]) => (*h, 0, 0),
        (true, [h, m]) => (*h, *m, 0),
        _ => return Err(bad()),
    };
    Ok(days.unwrap_or(0) * 86_400 + h * 3600 + m * 60 + s)
}

/// The partitions `sinfo` lists here (the default one marked with a trailing `*`), or `None`
/// where there is no `sinfo` (the script is written on a machine outside the cluster).
fn partitions() -> Option<Vec<String>> {
    let out = std::process::Command::new("sinfo")
        .args(["-h", "-o", "%P"])
        .output()
        .ok()?;
    out.status.success().then(|| {
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .map(|l| l.trim().to_string())
            .filter(|l| !l.is_empty())
            .collect()
    })
}

/// The most CPUs of a node `sinfo` lists here (`None` without `sinfo`).
fn largest_node() -> Option<usize> {
    let out = std::process::Command::new("sinfo")
        .args(["-h", "-N", "-o", "%c"])
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.trim().parse().ok())
        .max()
}

/// The options checked before anything is written (so before `sbatch`): a time limit that
/// leaves a task time to save after the warning, a partition name sbatch can take and, where
/// `sinfo` runs here, a partition that exists (or a default one when none is given) and a node
/// with the CPUs a task asks for (`cpus`).
fn check_options(o: &SlurmOptions, cpus: usize) -> Result<()> {
    if let Some(most) = largest_node() {
        if cpus > most {
            anyhow::bail!(
                "a task asks for {cpus} CPUs and the largest node here has {most}: no task would ever start; pass --cpus-per-task {most} (or a smaller --population)"
            );
        }
    }
    if let Some(t) = &o.time {
        let secs = parse_time(t)?;
        if secs <= WARNING_SECONDS + SAVE_SECONDS {
            anyhow::bail!(
                "--time {t} is {secs} s: a task is warned {WARNING_SECONDS} s before its limit and needs about {SAVE_SECONDS} s more to save its checkpoint; give at least 00:03:01"
            );
        }
    }
    if let Some(p) = &o.partition {
        if p.is_empty()
            || !p
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "_.-".contains(c))
        {
            anyhow::bail!("--partition {p:?} is not a partition name (letters, digits, _ . -)");
        }
    }
    let Some(listed) = partitions() else {
        return Ok(());
    };
    match &o.partition {
        Some(p) if !listed.iter().any(|l| l.trim_end_matches('*') == p) => anyhow::bail!(
            "--partition {p}: this cluster has no such partition (sinfo lists {})",
            listed.join(", ")
        ),
        None if !listed.iter().any(|l| l.ends_with('*')) => anyhow::bail!(
            "this cluster has no default partition: pass --partition NAME (sinfo lists {})",
            listed.join(", ")
        ),
        _ => Ok(()),
    }
}

/// The `#SBATCH` lines of the options given (partition, time limit), one per line.
fn directives(options: &SlurmOptions) -> String {
    let mut lines = String::new();
    if let Some(p) = &options.partition {
        lines.push_str(&format!("#SBATCH --partition={p}\n"));
    }
    if let Some(t) = &options.time {
        lines.push_str(&format!("#SBATCH --time={t}\n"));
    }
    lines
}

/// Writes `OUT/sweep.slurm` (and every run's `run.toml`); at most `jobs` tasks run at once.
/// Returns the script's path. Slurm sends SIGUSR1 to the batch shell two minutes before a
/// task's time limit (`--signal=B:USR1@120`), and SIGTERM on a preemption or `scancel`; the
/// shell passes either on to the run, which stops with a checkpoint and exit status 3, and the
/// task requeues itself, so the next start resumes it. With `population = Some(K)` each task
/// trains K points as one population (`--population K --index I`: the I-th group of K), on
/// 2K cores.
pub fn emit_slurm(
    sweep: &Sweep,
    jobs: usize,
    population: Option<usize>,
    options: &SlurmOptions,
) -> Result<PathBuf> {
    let k = population.unwrap_or(1).max(1);
    let cpus = options.cpus_per_task.unwrap_or(2 * k);
    if cpus == 0 {
        anyhow::bail!("--cpus-per-task must be at least 1");
    }
    check_options(options, cpus)?;
    let tasks = sweep.points.len().div_ceil(k);
    let pack = match (population, options.stacked) {
        (Some(k), false) => format!(" --population {k}"),
        (Some(k), true) => format!(" --population {k} --stacked"),
        (None, _) => String::new(),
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
    let directives = directives(options);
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
         {directives}\
         set -uo pipefail\n\
         # The node must see this machine's paths (a shared file system): say so, do not requeue.\n\
         for p in {exe} {cwd} {file}; do\n\
         \x20 [ -e \"$p\" ] || {{ echo \"rac sweep: $p does not exist on $(hostname): the nodes must see the paths of the machine that wrote this script\" >&2; exit 2; }}\n\
         done\n\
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
        cpus = cpus,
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
