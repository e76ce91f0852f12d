//! A population: many runs trained in one process, `jobs` at a time on threads of their own,
//! each an ordinary run (its own env, replay buffer, generator, networks and optimizers, its
//! own run directory, lock, checkpoints and resume), so that `plot`, `eval`, `--resume` and the
//! sweep's skip-or-resume logic see nothing new. Members share nothing but the process: a
//! member's results are bitwise those of the same run alone (tested), one member diverging
//! stops only that member, and a signal stops every member with a checkpoint.
//!
//! Why threads and not one stacked network: on this CPU backend a stack of K networks
//! (`rac_agent::nets::stacked`) is slower than K separate ones from K = 8 (its working set leaves the
//! cache; docs/benchmarks.md), so by default each member keeps its own networks and the members
//! run side by side, two threads each (the halves of an update); `--stacked` trains them as one
//! stack instead, for a GPU ([`super::stacked`], `crate::train::session::stacked`).
//!
//! Two ways in: `rac-train --lambda A,B,... --seeds S..E` (one member per lambda and seed, under
//! `--run-dir`, named as a sweep names its runs) and `rac-train sweep --population K`.

use super::exec::run_one;
use super::Sweep;
use crate::train::{Interrupted, RunConfig};
use anyhow::{bail, Result};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The `index`-th group of `k` points of `sweep` (what one Slurm task of `--emit slurm
/// --population K` trains), as a sweep of its own.
pub fn group(sweep: &Sweep, k: usize, index: usize) -> Result<Sweep> {
    let k = k.max(1);
    let groups = sweep.points.len().div_ceil(k);
    if index >= groups {
        bail!(
            "--index {index} is out of range: {} runs in groups of {k} make {groups} groups (indices 0 to {})",
            sweep.points.len(),
            groups.saturating_sub(1)
        );
    }
    let end = (index * k + k).min(sweep.points.len());
    Ok(Sweep {
        file: sweep.file.clone(),
        out: sweep.out.clone(),
        points: sweep.points[index * k..end].to_vec(),
    })
}

/// The members trained at once by default: one per two cores (each update uses two threads).
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| (n.get() / 2).max(1))
}

/// How a population's members update: each its own learner on threads of its own, or all
/// as one stack (`--stacked`, [`super::stacked`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Update {
    /// Separate learners, `jobs` at a time.
    Separate {
        /// Members trained at once.
        jobs: usize,
    },
    /// One stacked update for all members.
    Stacked,
}

/// Trains every point of `sweep` not done yet in this process, as `update` says, then prints
/// one line per member. An interrupted member makes the whole an [`Interrupted`] (exit 3, the
/// same command resumes every member); a failed one an error naming it, after all have run.
pub fn run_population(sweep: &Sweep, update: Update) -> Result<()> {
    let outcomes = match update {
        Update::Separate { jobs } => train_separately(sweep, jobs)?,
        Update::Stacked => super::stacked::train_stacked(sweep)?,
    };
    report(sweep, outcomes)
}

/// Every member not done yet on threads, `jobs` at a time; each member's outcome by index.
fn train_separately(sweep: &Sweep, jobs: usize) -> Result<Vec<(usize, Result<(), crate::Error>)>> {
    let n = sweep.points.len();
    let configs: Vec<&RunConfig> = sweep.points.iter().map(|p| &p.config).collect();
    crate::train::check_population_memory(&configs, jobs)?;
    crate::note!(
        "population {}: {n} members, {} at a time in this process",
        sweep.file.display(),
        jobs.clamp(1, n.max(1))
    );
    let next = AtomicUsize::new(0);
    let outcomes: Mutex<Vec<(usize, Result<(), crate::Error>)>> = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..jobs.clamp(1, n.max(1)) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                if i >= n || crate::train::session::stop::stop_requested() {
                    return;
                }
                let result = run_one(sweep, i);
                outcomes.lock().expect("no member panics").push((i, result));
            });
        }
    });
    Ok(outcomes.into_inner().expect("no member panics"))
}

/// One line per member's outcome (`(index, outcome)`), then the population's: failed where a
/// member failed, [`Interrupted`] where one was interrupted.
fn report(sweep: &Sweep, mut outcomes: Vec<(usize, Result<(), crate::Error>)>) -> Result<()> {
    outcomes.sort_by_key(|(i, _)| *i);
    let (mut failed, mut busy, mut interrupted) = (Vec::new(), Vec::new(), None);
    for (i, result) in outcomes {
        let point = &sweep.points[i];
        match result {
            Ok(()) => crate::note!("member {}: {}", point.label(), final_eval(&point.dir)),
            Err(crate::Error::Interrupted(stopped)) => {
                crate::note!("member {}: {stopped}", point.label());
                interrupted.get_or_insert(stopped);
            }
            Err(crate::Error::Failed(e)) if e.downcast_ref::<crate::train::Busy>().is_some() => {
                crate::note!("member {}: left to its trainer: {e:#}", point.label());
                busy.push(point.label());
            }
            Err(e) => {
                crate::note!("member {} FAILED: {e:#}", point.label());
                failed.push(point.label());
            }
        }
    }
    super::exec::report_busy(&busy);
    if !failed.is_empty() {
        bail!("{} members failed: {}", failed.len(), failed.join(", "));
    }
    if let Some(stopped) = interrupted {
        return Err(Interrupted {
            step: stopped.step,
            run_dir: sweep.out.clone(),
            population: true,
        }
        .into());
    }
    Ok(())
}

/// `final eval return X at step N`, or why there is none.
fn final_eval(dir: &Path) -> String {
    let text = std::fs::read_to_string(dir.join("eval.csv")).unwrap_or_default();
    match text
        .lines()
        .skip(1)
        .last()
        .map(|l| l.split(',').collect::<Vec<_>>())
    {
        Some(f) if f.len() >= 2 => format!("final eval return {} at step {}", f[1], f[0]),
        _ => "no evaluation".into(),
    }
}

/// The population of `config` over its lambdas (a list, or one value) and `seeds` (`None`: the
/// config's seed): one member per pair, under `root`, named as a sweep names its runs.
pub fn population_of(
    config: &RunConfig,
    seeds: Option<std::ops::Range<u64>>,
    root: PathBuf,
) -> Result<Sweep> {
    let mut base = match toml::Value::try_from(config)? {
        toml::Value::Table(t) => t,
        _ => unreachable!("a struct serializes to a table"),
    };
    base.remove("run_dir");
    let mut grid = toml::Table::new();
    let lambdas: Vec<toml::Value> = config
        .lambda
        .values()
        .iter()
        .map(toml::Value::try_from)
        .collect::<Result<_, _>>()?;
    base.remove("lambda");
    grid.insert("lambda".into(), toml::Value::Array(lambdas));
    let seeds: Vec<i64> = match seeds {
        Some(r) if r.is_empty() => bail!(
            "--seeds {}..{} is empty: give a half-open range START..END with START < END, e.g. 0..5",
            r.start,
            r.end
        ),
        Some(r) => r.map(i64::try_from).collect::<Result<_, _>>().map_err(|_| {
            anyhow::anyhow!("--seeds: a population's seeds must be below 2^63 (TOML integers)")
        })?,
        None => vec![i64::try_from(config.seed).map_err(|_| {
            anyhow::anyhow!("a population's seed must be below 2^63 (TOML integers)")
        })?],
    };
    base.remove("seed");
    grid.insert(
        "seed".into(),
        toml::Value::Array(seeds.into_iter().map(toml::Value::Integer).collect()),
    );
    Sweep::expand(Path::new("the command line"), root, base, grid)
}

/// `--seeds START..END`: a half-open range of seeds, as in Rust (`0..5` is 0 to 4).
pub fn parse_seeds(text: &str) -> Result<std::ops::Range<u64>, String> {
    let err = || format!("--seeds {text}: want START..END (half-open, e.g. 0..5 for seeds 0 to 4)");
    let (a, b) = text.split_once("..").ok_or_else(err)?;
    let (a, b) = (
        a.trim().parse::<u64>().map_err(|_| err())?,
        b.trim().parse::<u64>().map_err(|_| err())?,
    );
    Ok(a..b)
}
