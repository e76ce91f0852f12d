//! `rac-train sweep --config SWEEP.toml`: a grid of training runs (env x regularizer x lambda x
//! seed, or any other run setting), each in its own directory, run as local parallel jobs
//! (`--jobs N`) or written out as a Slurm job array (`--emit slurm`).
//!
//! The sweep file (see configs/sweep-*.toml):
//! ```toml
//! out = "results/regularizers"      # run directories go under here
//! base = "hopper.toml"              # optional: a run config every run starts from (a path
//!                                   # relative to the sweep file; `out` is relative to the
//!                                   # working folder, like `--run-dir`)
//! [run]                             # optional: settings shared by every run (run-config keys)
//! total_steps = 100_000
//! [grid]                            # every key a list: one run per combination
//! env = ["Hopper", "HalfCheetah"]
//! reg = ["shannon", "tsallis", "exp"]
//! lambda = [0.01, 0.1, 1.0]
//! seed = [0, 1]
//! ```
//! A run's directory is `OUT/<env>/<reg>-l<lambda>[-<key>=<value>...]-s<seed>`, and its merged
//! settings are written there as `run.toml` before it starts. Resumable: a run whose
//! `finished.json` covers its `total_steps` is skipped, one with a checkpoint resumes from it
//! (also a finished run given more steps), the others start fresh.
//! Every combination is checked (keys, regularizer, lambda, env name) before anything runs.

mod exec;
pub mod population;
pub mod slurm;
pub mod stacked;

pub use exec::{run_local, run_one};
pub use population::{population_of, run_population};
pub use slurm::emit_slurm;

use crate::train::settings::config::toml_message;
use crate::train::settings::parse_override;
use crate::train::{read_finished, Reason, RunConfig};
use anyhow::{bail, Context, Result};
use serde::Deserialize;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The sweep file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    out: PathBuf,
    base: Option<PathBuf>,
    #[serde(default)]
    run: toml::Table,
    grid: toml::Table,
}

/// One combination of the grid: its directory and its settings.
#[derive(Debug, Clone)]
pub struct Point {
    /// The run directory, `OUT/<env>/<reg>-l<lambda>[-<key>=<value>...]-s<seed>`.
    pub dir: PathBuf,
    /// The merged settings (base file, `[run]`, the grid values), as written to `run.toml`.
    pub table: toml::Table,
    /// The checked run config of `table`.
    pub config: RunConfig,
}

/// Where a point stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// `finished.json` is there (for this many steps): skipped.
    Done,
    /// A checkpoint is there: continues from it.
    Resume,
    /// Nothing yet.
    Fresh,
}

impl Point {
    /// Done if `finished.json` says the run reached this point's `total_steps`, stopped at
    /// `stop_return` or diverged (a non-finite loss); a run finished with fewer steps continues
    /// from its checkpoint.
    pub fn status(&self) -> Status {
        let done = read_finished(&self.dir)
            .is_some_and(|f| f.reason != Reason::TotalSteps || f.step >= self.config.total_steps);
        if done {
            Status::Done
        } else if self.dir.join("checkpoint/state.json").is_file()
            || self.dir.join("checkpoint.old/state.json").is_file()
        {
            Status::Resume
        } else {
            Status::Fresh
        }
    }

    /// `Some(step)` if the run stopped on a non-finite loss or weight after `step`.
    pub fn diverged(&self) -> Option<usize> {
        read_finished(&self.dir)
            .filter(|f| f.reason == Reason::NonFinite)
            .map(|f| f.step)
    }

    /// Writes `DIR/run.toml`, the merged settings (creating the directory); a finished run's
    /// directory is left as it is (its record is the run that was made, perhaps linked in from
    /// another study).
    pub fn write_run_file(&self) -> Result<()> {
        if self.status() == Status::Done {
            return Ok(());
        }
        std::fs::create_dir_all(&self.dir)
            .with_context(|| format!("cannot create {}", self.dir.display()))?;
        std::fs::write(self.dir.join("run.toml"), toml::to_string(&self.table)?)?;
        Ok(())
    }

    /// A short description for messages.
    pub fn label(&self) -> String {
        self.dir.display().to_string()
    }
}

/// The expanded sweep.
#[derive(Debug)]
pub struct Sweep {
    /// The sweep file.
    pub file: PathBuf,
    /// Its output folder (`out`).
    pub out: PathBuf,
    /// Every combination, seed outermost.
    pub points: Vec<Point>,
}

/// Grid keys in the order of directory names and of the loops (the first varies slowest; the
/// seed is the innermost directory part but the outermost loop, so that a partial sweep has
/// every setting with the first seed).
const NAMED: [&str; 3] = ["env", "reg", "lambda"];

/// A value as it appears in a directory name: letters, digits and `.+-` kept, the rest `_`.
fn name_part(v: &toml::Value) -> String {
    let text = match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    };
    text.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || ".+-".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The grid's axes (`key = [values]`, each a non-empty list) in directory-name order: env,
/// reg, lambda, the other keys alphabetically, seed last.
fn grid_axes(path: &Path, grid: &toml::Table) -> Result<Vec<(String, Vec<toml::Value>)>> {
    let mut axes: Vec<(String, Vec<toml::Value>)> = Vec::new();
    for (key, values) in grid {
        let toml::Value::Array(values) = values else {
            bail!(
                "sweep file {}: grid.{key} must be a list, e.g. {key} = [{values}]",
                path.display()
            );
        };
        if values.is_empty() {
            bail!("sweep file {}: grid.{key} is an empty list", path.display());
        }
        axes.push((key.clone(), values.clone()));
    }
    let rank = |k: &str| match NAMED.iter().position(|n| *n == k) {
        Some(i) => (i, String::new()),
        None if k == "seed" => (NAMED.len() + 1, String::new()),
        None => (NAMED.len(), k.to_string()),
    };
    axes.sort_by_key(|(k, _)| rank(k));
    Ok(axes)
}

impl Sweep {
    /// Reads and expands `path`, checking every combination. `overrides` (`KEY=VALUE`, the
    /// value in TOML syntax or a bare word) replace `[run]` settings, e.g. `total_steps=20000`
    /// for a short first pass that a later full sweep continues, or a grid axis with a list,
    /// e.g. `seed=[0]`.
    pub fn load(path: &Path, overrides: &[String]) -> Result<Sweep> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read the sweep file {}", path.display()))?;
        let file: SweepFile = toml::from_str(&text).map_err(|e| {
            anyhow::anyhow!(
                "sweep file {}: {} (the keys are out, base, [run] and [grid])",
                path.display(),
                toml_message(&text, &e)
            )
        })?;
        if file.out.as_os_str().is_empty() {
            bail!(
                "sweep file {}: out is empty: name the folder its runs go to, e.g. out = \"runs/my-sweep\"",
                path.display()
            );
        }
        let mut base = match &file.base {
            Some(b) => {
                // Relative to the sweep file's folder (`out` is relative to the working folder).
                let b = &path.parent().unwrap_or(Path::new(".")).join(b);
                let t = std::fs::read_to_string(b).with_context(|| {
                    format!(
                        "sweep file {}: cannot read base = {}",
                        path.display(),
                        b.display()
                    )
                })?;
                toml::from_str::<toml::Table>(&t).map_err(|e| {
                    anyhow::anyhow!("base config {}: {}", b.display(), toml_message(&t, &e))
                })?
            }
            None => toml::Table::new(),
        };
        base.extend(file.run.clone());
        let mut grid = file.grid.clone();
        apply_overrides(path, overrides, &mut base, &mut grid)?;
        Self::expand(path, file.out, base, grid)
    }

    /// The sweep of `grid` (every value a list) over the settings `base`, its runs under `out`;
    /// `path` names the sweep in messages (its file, or the command line of a population).
    pub fn expand(
        path: &Path,
        out: PathBuf,
        base: toml::Table,
        grid: toml::Table,
    ) -> Result<Sweep> {
        for key in ["run_dir", "resume"] {
            if base.contains_key(key) || grid.contains_key(key) {
                bail!(
                    "sweep file {}: `{key}` is set by the sweep (drop it)",
                    path.display()
                );
            }
        }
        let axes = grid_axes(path, &grid)?;
        // Loop order: seed outermost, then the rest.
        let mut loop_axes = axes.clone();
        loop_axes.sort_by_key(|(k, _)| if k == "seed" { 0 } else { 1 });

        let mut points = Vec::new();
        // Each run directory's index in `points`: a hash lookup, so that a grid of 10^5 runs
        // expands in linear time.
        let mut index_of_dir: HashMap<PathBuf, usize> = HashMap::new();
        for combo in product(&loop_axes) {
            let mut table = base.clone();
            for (k, v) in &combo {
                table.insert(k.clone(), v.clone());
            }
            let value_of = |k: &str| combo.iter().find(|(key, _)| key == k).map(|(_, v)| v);
            let get = |k: &str| value_of(k).or_else(|| table.get(k)).map(name_part);
            let env = get("env").unwrap_or_else(|| "env".into());
            let mut name = format!(
                "{}-l{}",
                get("reg").unwrap_or_else(|| "shannon".into()),
                get("lambda").unwrap_or_else(|| "0.2".into())
            );
            for (k, _) in axes
                .iter()
                .filter(|(k, _)| !NAMED.contains(&k.as_str()) && k != "seed")
            {
                name.push_str(&format!("-{k}={}", get(k).unwrap_or_default()));
            }
            name.push_str(&format!("-s{}", get("seed").unwrap_or_else(|| "0".into())));
            let dir = out.join(env).join(name);
            let config = check(&table, &dir).with_context(|| {
                let what: Vec<String> = combo.iter().map(|(k, v)| format!("{k}={v}")).collect();
                format!("sweep file {}: the run {}", path.display(), what.join(" "))
            })?;
            if let Some(earlier) = index_of_dir.insert(dir.clone(), points.len()) {
                bail!(
                    "{}: the runs {} and {} would both write {}: list each grid value once",
                    path.display(),
                    earlier + 1,
                    points.len() + 1,
                    dir.display()
                );
            }
            points.push(Point { dir, table, config });
        }
        Ok(Sweep {
            file: path.to_path_buf(),
            out,
            points,
        })
    }

    /// Writes each point's `run.toml` (creating its directory).
    pub fn write_run_files(&self) -> Result<()> {
        self.points.iter().try_for_each(Point::write_run_file)
    }
}

/// The run config of one merged table, checked as `rac-train` would check it.
fn check(table: &toml::Table, dir: &Path) -> Result<RunConfig> {
    let mut config: RunConfig =
        toml::Value::Table(table.clone())
            .try_into()
            .map_err(|e: toml::de::Error| {
                anyhow::anyhow!("{} (every key is listed in configs/README.md)", e.message())
            })?;
    if config.env.is_empty() {
        bail!("no env: set `env` in [run], [grid] or the base file");
    }
    config.run_dir = Some(dir.to_path_buf());
    crate::train::check_config(&config)?;
    Ok(config)
}

/// Every combination of the axes' values (the first axis varies slowest).
fn product(axes: &[(String, Vec<toml::Value>)]) -> Vec<Vec<(String, toml::Value)>> {
    axes.iter().fold(vec![Vec::new()], |acc, (key, values)| {
        acc.into_iter()
            .flat_map(|prefix| {
                values.iter().map(move |v| {
                    let mut next = prefix.clone();
                    next.push((key.clone(), v.clone()));
                    next
                })
            })
            .collect()
    })
}

/// `--set KEY=VALUE` on a sweep: a list replaces a grid axis, anything else a `[run]` setting.
fn apply_overrides(
    path: &Path,
    overrides: &[String],
    base: &mut toml::Table,
    grid: &mut toml::Table,
) -> Result<()> {
    for o in overrides {
        let (key, value) = parse_override(o)?;
        match (grid.contains_key(&key), value.is_array()) {
            (true, true) => {
                grid.insert(key, value);
            }
            (true, false) => bail!(
                "--set {o}: `{key}` is a grid key of {}: give a list, e.g. --set '{key}=[...]'",
                path.display()
            ),
            (false, _) => {
                base.insert(key, value);
            }
        }
    }
    Ok(())
}
