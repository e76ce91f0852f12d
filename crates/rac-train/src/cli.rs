//! Command-line definitions and dispatch.

use std::path::PathBuf;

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
    #[command(subcommand)]
    pub command: Option<Command>,
    #[command(flatten)]
    pub train: TrainArgs,
}

/// Training options. Precedence: defaults (SAC's published settings) < `--config FILE` <
/// these flags. Defaults in brackets.
#[derive(Debug, clap::Args)]
pub struct TrainArgs {
    /// Environment name (`rac-train envs` lists them), e.g. Hopper, Pendulum, CartPole.
    #[arg(long)]
    pub env: Option<String>,
    /// A TOML file of settings (keys as these flags, with underscores; see configs/).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Regularizer spec, e.g. shannon (= SAC), tsallis, cos, exp, `0.5*tsallis + shannon` [shannon].
    #[arg(long)]
    pub reg: Option<String>,
    /// Regularization coefficient lambda > 0 (SAC's temperature alpha for shannon), or `auto`
    /// to learn it (SAC's automatic temperature, generalized) [0.2].
    #[arg(long, allow_negative_numbers = true, value_parser = crate::train::LambdaArg::parse)]
    pub lambda: Option<crate::train::LambdaArg>,
    /// With --lambda auto: the initial lambda [1.0].
    #[arg(long)]
    pub lambda_init: Option<f64>,
    /// With --lambda auto: the target of E[phi(pi)] [see README].
    #[arg(long, allow_negative_numbers = true)]
    pub lambda_target: Option<f64>,
    /// With --lambda auto, discrete actions: target = kappa * phi(1/|A|) [0.5].
    #[arg(long)]
    pub target_kappa: Option<f64>,
    /// Continuous actions: phi on densities above 1, `tangent` (the C^1 extension that keeps
    /// Assumption 1 on all densities; shannon is unchanged) or `raw` (the paper's functions
    /// as they are, e.g. to reproduce exp's divergence) [tangent].
    #[arg(long)]
    pub density_extension: Option<rac_core::DensityExtension>,
    /// Environment steps [1000000].
    #[arg(long)]
    pub total_steps: Option<usize>,
    /// Seed of the env, the networks and the sampling [0].
    #[arg(long)]
    pub seed: Option<u64>,
    /// Where everything of the run goes [runs/<env>-<reg>-s<seed>].
    #[arg(long)]
    pub run_dir: Option<PathBuf>,
    /// Evaluate every N steps [5000].
    #[arg(long)]
    pub eval_every: Option<usize>,
    /// Episodes per evaluation [10].
    #[arg(long)]
    pub eval_episodes: Option<usize>,
    /// Save RUN_DIR/checkpoint/ every N steps [50000] (also at the end, on Ctrl-C, on a NaN).
    #[arg(long)]
    pub checkpoint_every: Option<usize>,
    /// Continue a run from RUN_DIR/checkpoint/ with its saved config (flags still override,
    /// e.g. a larger --total-steps).
    #[arg(long, value_name = "RUN_DIR", conflicts_with_all = ["config", "run_dir"])]
    pub resume: Option<PathBuf>,
    /// Uniform-random steps before learning starts [5000].
    #[arg(long)]
    pub learning_starts: Option<usize>,
    /// Minibatch size [256].
    #[arg(long)]
    pub batch_size: Option<usize>,
    /// Replay buffer capacity [1000000].
    #[arg(long)]
    pub buffer_size: Option<usize>,
    /// Discount [0.99].
    #[arg(long)]
    pub gamma: Option<f64>,
    /// Polyak coefficient of the target critics [0.005].
    #[arg(long)]
    pub tau: Option<f64>,
    /// Adam learning rate [3e-4].
    #[arg(long)]
    pub lr: Option<f64>,
    /// Hidden layer sizes, comma separated [256,256].
    #[arg(long, value_delimiter = ',')]
    pub hidden: Option<Vec<usize>>,
    /// Adam's epsilon [1e-8].
    #[arg(long)]
    pub adam_eps: Option<f64>,
    /// Update the target critics every N gradient steps [1].
    #[arg(long)]
    pub target_update_interval: Option<u64>,
    /// Env steps between rounds of updates [1].
    #[arg(long)]
    pub train_freq: Option<usize>,
    /// Gradient steps per round [1].
    #[arg(long)]
    pub gradient_steps: Option<usize>,
    /// Stop once a greedy evaluation's mean return reaches this [never].
    #[arg(long, allow_negative_numbers = true)]
    pub stop_return: Option<f64>,
    /// Burn backend: flex (CPU, default), ndarray or wgpu (each of the last two needs the cargo
    /// feature of its name) [flex].
    #[arg(long, value_enum)]
    pub device: Option<crate::train::DeviceArg>,
    /// Save the replay buffer in checkpoints (so --resume continues with it).
    #[arg(long)]
    pub save_buffer: bool,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Tabular regularized MDPs: the greedy step, exact solves and the paper's figures.
    Tabular {
        #[command(subcommand)]
        command: crate::commands::tabular::TabularCommand,
    },
    /// Run a saved policy: prints {"mean_return", "std_return", "episodes"} of greedy episodes.
    Eval {
        /// A run directory (or its checkpoint/ folder).
        #[arg(long)]
        checkpoint: PathBuf,
        #[arg(long, default_value_t = 10)]
        episodes: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
    },
    /// Learning curves (PNG and SVG), summary.md and summary.json (mean, sample std, 95%
    /// bootstrap CI and IQM per setting; each regularizer against --baseline) of every run
    /// under RUNS_DIR.
    Plot(crate::report::PlotArgs),
    /// A grid of training runs from a sweep file (see configs/sweep-*.toml): local parallel
    /// jobs, resumable (finished runs skipped, killed ones resumed), or a Slurm job array.
    Sweep {
        /// The sweep file (out, base, [run], [grid]).
        #[arg(long)]
        config: PathBuf,
        /// Runs at a time (local), or the array's concurrency limit (--emit slurm) [1].
        #[arg(long, default_value_t = 1)]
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
        /// Override a [run] setting, e.g. `--set total_steps=20000`, or a grid axis with a list,
        /// e.g. `--set 'seed=[0]'` (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Environments: list them (no subcommand), the random baseline, action replays.
    Envs {
        /// Print the list as JSON lines.
        #[arg(long)]
        json: bool,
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

/// Defaults, then the config file, then the flags.
fn resolve(a: TrainArgs) -> Result<crate::train::RunConfig> {
    let mut c = match (&a.resume, &a.config) {
        (Some(dir), _) => crate::train::RunConfig::from_run_dir(dir)?,
        (None, Some(path)) => crate::train::RunConfig::from_file(path)?,
        (None, None) => crate::train::RunConfig::default(),
    };
    macro_rules! set {
        ($($field:ident),*) => { $( if let Some(v) = a.$field { c.$field = v; } )* };
    }
    set!(
        env,
        reg,
        lambda,
        lambda_init,
        target_kappa,
        density_extension,
        total_steps,
        seed,
        eval_every,
        eval_episodes,
        checkpoint_every,
        learning_starts,
        batch_size,
        buffer_size,
        gamma,
        tau,
        lr,
        hidden,
        adam_eps,
        target_update_interval,
        train_freq,
        gradient_steps,
        device
    );
    if a.run_dir.is_some() {
        c.run_dir = a.run_dir;
    }
    if a.resume.is_some() {
        c.run_dir = a.resume;
    }
    if a.lambda_target.is_some() {
        c.lambda_target = a.lambda_target;
    }
    if a.save_buffer {
        c.save_buffer = true;
    }
    if a.stop_return.is_some() {
        c.stop_return = a.stop_return;
    }
    if c.env.is_empty() {
        anyhow::bail!("no environment: pass --env NAME (or `env = \"...\"` in the --config file); `rac-train envs` lists them");
    }
    Ok(c)
}

pub fn run(cli: Cli) -> Result<()> {
    let Some(command) = cli.command else {
        let resume = cli.train.resume.is_some();
        return crate::train::train(&resolve(cli.train)?, resume);
    };
    match command {
        Command::Tabular { command } => crate::commands::tabular::run(command),
        Command::Eval {
            checkpoint,
            episodes,
            seed,
        } => crate::train::eval_checkpoint(&checkpoint, episodes, seed),
        Command::Plot(args) => crate::report::plot(&args),
        Command::Sweep {
            config,
            jobs,
            emit,
            index,
            list,
            set,
        } => {
            let sweep = crate::sweep::Sweep::load(&config, &set)?;
            if list {
                for (i, p) in sweep.points.iter().enumerate() {
                    println!("{i}\t{:?}\t{}", p.status(), p.dir.display());
                }
                Ok(())
            } else if let Some(Emit::Slurm) = emit {
                let path = crate::sweep::emit_slurm(&sweep, jobs)?;
                println!(
                    "wrote {} ({} runs): sbatch {}",
                    path.display(),
                    sweep.points.len(),
                    path.display()
                );
                Ok(())
            } else if let Some(i) = index {
                crate::sweep::run_one(&sweep, i)
            } else {
                crate::sweep::run_local(&sweep, jobs)
            }
        }
        Command::Envs { json, command } => crate::commands::envs::run(json, command),
    }
}
