//! Command-line definitions and dispatch.

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::{Parser, Subcommand, ValueEnum};

/// rac: regularized actor-critic (Li, Yang and Zhang, NeurIPS 2019) in Rust.
///
/// Train: `rac-train --env Pendulum --reg tsallis --lambda 0.1`; tools: `rac-train envs`,
/// `rac-train tabular ...`.
#[derive(Debug, Parser)]
#[command(
    name = "rac-train",
    version,
    about,
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true
)]
pub struct Cli {
    /// A tool subcommand; without one, `rac-train` trains.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// The training options (used without a subcommand).
    #[command(flatten)]
    pub train: TrainArgs,
}

/// Training options. Precedence: defaults (SAC's published settings) < `--config FILE` <
/// `--set KEY=VALUE` < the setting flags. Defaults in brackets.
#[derive(Debug, clap::Args)]
pub struct TrainArgs {
    /// A TOML file of settings (keys as the flags, with underscores; see configs/).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Continue a run from RUN_DIR/checkpoint/ with its saved config (flags still override,
    /// e.g. a larger --total-steps).
    #[arg(long, value_name = "RUN_DIR", conflicts_with_all = ["config", "run_dir"])]
    pub resume: Option<PathBuf>,
    /// Replace the run that --run-dir already holds (without it, a fresh run into a directory
    /// that holds a run is refused).
    #[arg(long, conflicts_with = "resume")]
    pub overwrite: bool,
    /// Set any setting by its TOML key, e.g. `--set total_steps=20000` or `--set 'hidden=[64, 64]'`
    /// (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Train a population in this process: one member per seed of START..END (half-open, e.g.
    /// 0..5 for seeds 0 to 4) and per lambda of `--lambda A,B,...`; each member an ordinary run
    /// directory under --run-dir (default runs), named as a sweep names its runs. Running the
    /// same command again skips finished members and resumes the others.
    #[arg(long, value_name = "START..END", value_parser = crate::sweep::population::parse_seeds, conflicts_with_all = ["resume", "seed"])]
    pub seeds: Option<std::ops::Range<u64>>,
    /// Population members trained at once [default: one per two cores].
    #[arg(long, value_name = "N", value_parser = crate::spec::positive_count, conflicts_with = "stacked")]
    pub jobs: Option<usize>,
    /// Train the population as one stack: all members stepped together, one batched update
    /// of stacked networks (for a GPU; slower on the CPU). Continuous-action envs and fixed
    /// lambdas; its runs carry their own numerics (`.../stacked`). docs/training.md.
    #[arg(long)]
    pub stacked: bool,
    /// Every setting (configs/README.md lists them).
    #[command(flatten)]
    pub settings: crate::train::SettingFlags,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Tabular regularized MDPs: the greedy step, exact solves and the paper's figures.
    Tabular {
        /// Which tabular tool.
        #[command(subcommand)]
        command: crate::commands::tabular::TabularCommand,
    },
    /// Run a saved policy: prints {"mean_return", "std_return", "episodes"} of greedy episodes.
    Eval {
        /// A run directory (or its checkpoint/ folder).
        #[arg(long)]
        checkpoint: PathBuf,
        /// Greedy episodes to run.
        #[arg(long, default_value_t = 10)]
        episodes: usize,
        /// Episode k is reset with seed SEED + k.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Episodes played side by side, one batched forward pass per step (the training
        /// setting eval_batch).
        #[arg(long, default_value_t = 1)]
        eval_batch: usize,
    },
    /// Learning curves (PNG and SVG), summary.md and summary.json (mean, sample std, 95%
    /// bootstrap CI and IQM per setting; each regularizer against --baseline) of every run
    /// under RUNS_DIR.
    Plot(crate::report::PlotArgs),
    /// A grid of training runs from a sweep file (see configs/sweep-*.toml): local parallel
    /// jobs, resumable (finished runs skipped, killed ones resumed), or a Slurm job array.
    Sweep {
        /// The sweep file (`out`, `base`, `[run]`, `[grid]`).
        #[arg(long)]
        config: PathBuf,
        /// Runs at a time (local), or the array's concurrency limit (--emit slurm).
        #[arg(long, default_value_t = 1, value_parser = crate::spec::positive_count)]
        jobs: usize,
        /// Write a job script (OUT/sweep.slurm) instead of running.
        #[arg(long, value_enum, conflicts_with_all = ["index", "list"])]
        emit: Option<Emit>,
        /// Run only grid point I (0-based, as --list numbers them) in this process.
        #[arg(long, conflicts_with = "list")]
        index: Option<usize>,
        /// List the runs and their status; run nothing.
        #[arg(long)]
        list: bool,
        /// Override a `[run]` setting, e.g. `--set total_steps=20000`, or a grid axis with a list,
        /// e.g. `--set 'seed=[0]'` (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Train the runs in this process, K at a time on threads (a population), instead of
        /// one child process per run.
        /// With `--emit slurm`, each task trains K runs as a population (on 2K cores); with
        /// `--index I`, the I-th group of K.
        #[arg(long, value_name = "K", conflicts_with = "list", value_parser = crate::spec::positive_count)]
        population: Option<usize>,
        /// With --population: train each population as one stack (one batched update of
        /// stacked networks for all its members; for a GPU). docs/training.md.
        #[arg(long, requires = "population")]
        stacked: bool,
        /// With `--emit slurm`: the partition (`#SBATCH --partition`; default: the cluster's
        /// default partition, checked with `sinfo` where it runs).
        #[arg(long, requires = "emit")]
        partition: Option<String>,
        /// With `--emit slurm`: each task's time limit (`#SBATCH --time`, Slurm's forms, e.g.
        /// 04:00:00); a task is warned 2 minutes before it, checkpoints and requeues.
        #[arg(long, requires = "emit")]
        time: Option<String>,
        /// With `--emit slurm`: CPUs per task (`#SBATCH --cpus-per-task`; default 2 per run of
        /// a task, as one run keeps about 1.76 cores busy).
        #[arg(long, requires = "emit")]
        cpus_per_task: Option<usize>,
    },
    /// Environments: list them (no subcommand), the random baseline, action replays.
    Envs {
        /// Print the list as JSON lines.
        #[arg(long)]
        json: bool,
        /// Which env tool (none: the list).
        #[command(subcommand)]
        command: Option<crate::commands::envs::EnvsCommand>,
    },
}

/// What `sweep --emit` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Emit {
    /// A Slurm job-array script.
    Slurm,
}

/// Defaults, then the config file (or the run's saved config with --resume), then `--set`, then
/// the flags; with `--resume`, the settings that define the run must not change.
fn resolve(a: TrainArgs) -> Result<(crate::train::RunConfig, crate::train::Start)> {
    use crate::train::{RunConfig, Start};
    let saved = match &a.resume {
        Some(dir) => Some(RunConfig::from_run_dir(dir)?),
        None => None,
    };
    let mut c = match (&saved, &a.config) {
        (Some(saved), _) => saved.clone(),
        (None, Some(path)) => RunConfig::from_file(path)?,
        (None, None) => RunConfig::default(),
    };
    c.apply_overrides(&a.set)?;
    a.settings.apply(&mut c);
    let start = match (&saved, a.overwrite) {
        (Some(saved), _) => {
            if c.run_dir != saved.run_dir && c.run_dir != a.resume {
                anyhow::bail!(
                    "--resume {} continues the run in that directory: run_dir cannot be set too (a copy of a run is made with cp -r, then --resume COPY)",
                    a.resume.as_deref().unwrap_or(Path::new("")).display()
                );
            }
            c.run_dir = a.resume.clone();
            crate::train::checkpoint::run_dir::check_resume(saved, &c)?;
            Start::Resume
        }
        (None, true) => Start::Overwrite,
        (None, false) => Start::Fresh,
    };
    if c.env.is_empty() {
        anyhow::bail!("no environment: pass --env NAME (or `env = \"...\"` in the --config file); `rac-train envs` lists them");
    }
    Ok((c, start))
}

/// Runs what the command line asks for: training, or a subcommand; how it ended, typed
/// ([`crate::Error`]).
pub fn run(cli: Cli) -> Result<(), crate::Error> {
    run_command(cli).map_err(crate::Error::from)
}

/// [`run`], its errors as one chain.
fn run_command(cli: Cli) -> Result<()> {
    let Some(command) = cli.command else {
        return train_command(cli.train);
    };
    match command {
        Command::Tabular { command } => crate::commands::tabular::run(command),
        Command::Eval {
            checkpoint,
            episodes,
            seed,
            eval_batch,
        } => crate::train::eval_checkpoint(&checkpoint, episodes, seed, eval_batch),
        Command::Plot(args) => crate::report::plot(&args),
        Command::Sweep {
            config,
            jobs,
            emit,
            index,
            list,
            set,
            population,
            stacked,
            partition,
            time,
            cpus_per_task,
        } => {
            let sweep = crate::sweep::Sweep::load(&config, &set)?;
            if list {
                for (i, p) in sweep.points.iter().enumerate() {
                    let status = match p.status() {
                        crate::sweep::Status::Done => "Done".to_string(),
                        _ if crate::train::held_elsewhere(&p.dir).is_some() => "Training".into(),
                        other => format!("{other:?}"),
                    };
                    crate::say!("{i}\t{status}\t{}", p.dir.display())?;
                }
                Ok(())
            } else if let Some(Emit::Slurm) = emit {
                let options = crate::sweep::slurm::SlurmOptions {
                    partition,
                    time,
                    cpus_per_task,
                    stacked,
                };
                let path = crate::sweep::emit_slurm(&sweep, jobs, population, &options)?;
                crate::say!(
                    "wrote {} ({} runs): sbatch {}",
                    path.display(),
                    sweep.points.len(),
                    path.display()
                )?;
                Ok(())
            } else {
                run_sweep(&sweep, jobs, index, population, stacked)
            }
        }
        Command::Envs { json, command } => crate::commands::envs::run(json, command),
    }
}

/// `rac-train` without a subcommand: one run, or a population (`--seeds`, a list of lambdas).
fn train_command(train: TrainArgs) -> Result<()> {
    use crate::sweep::population::Update;
    let (seeds, jobs, stacked) = (train.seeds.clone(), train.jobs, train.stacked);
    let (config, start) = resolve(train)?;
    let population = seeds.is_some() || config.lambda.values().len() > 1;
    if stacked && !population {
        anyhow::bail!("--stacked trains a population: give its members with --seeds START..END or --lambda A,B,...");
    }
    if !population {
        let reg = crate::spec::parse_regularizer(&config.reg)?;
        return crate::train::train_in(&config, reg, start);
    }
    if start != crate::train::Start::Fresh {
        anyhow::bail!("--resume and --overwrite take one run: to resume a population, run the same command again (finished members are skipped, the others resume)");
    }
    let root = config.run_dir.clone().unwrap_or_else(|| "runs".into());
    let sweep = crate::sweep::population_of(&config, seeds, root)?;
    let update = match stacked {
        true => Update::Stacked,
        false => Update::Separate {
            jobs: jobs.unwrap_or_else(crate::sweep::population::default_jobs),
        },
    };
    crate::sweep::run_population(&sweep, update)
}

/// `rac-train sweep` that trains here: point `index` alone, or the `index`-th group of
/// `population`, or every point (local jobs, one population, or stacks of `population` one
/// after another).
fn run_sweep(
    sweep: &crate::sweep::Sweep,
    jobs: usize,
    index: Option<usize>,
    population: Option<usize>,
    stacked: bool,
) -> Result<()> {
    use crate::sweep::population::{group, Update};
    let update = |k| match stacked {
        true => Update::Stacked,
        false => Update::Separate { jobs: k },
    };
    match (index, population) {
        (Some(i), Some(k)) => crate::sweep::run_population(&group(sweep, k, i)?, update(k)),
        (Some(i), None) => Ok(crate::sweep::run_one(sweep, i)?),
        // Stacks of K, one after another.
        (None, Some(k)) if stacked => (0..sweep.points.len().div_ceil(k))
            .try_for_each(|i| crate::sweep::run_population(&group(sweep, k, i)?, Update::Stacked)),
        (None, Some(k)) => crate::sweep::run_population(sweep, update(k)),
        (None, None) => crate::sweep::run_local(sweep, jobs),
    }
}
