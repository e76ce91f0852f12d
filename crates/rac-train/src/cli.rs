//! Command-line definitions and dispatch.

use std::path::PathBuf;

use anyhow::Result;
use clap::{Parser, Subcommand, ValueEnum};

/// rac: regularized actor-critic (Li, Yang and Zhang, NeurIPS 2019) in Rust.
///
/// Train: `rac-train --env Pendulum --reg tsallis --lambda 0.1`; tools: `rac-train envs`,
/// `rac-train tabular ...`.
#[derive(Debug, Parser)]
#[command(name = "rac-train", version, about, args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    #[command(flatten)]
    pub train: TrainArgs,
}

/// Training options (SAC's published defaults).
#[derive(Debug, clap::Args)]
pub struct TrainArgs {
    /// Environment name (`rac-train envs` lists them), e.g. Hopper, Pendulum.
    #[arg(long, required = true)]
    pub env: Option<String>,
    /// Regularizer spec, e.g. shannon (= SAC), tsallis, cos, exp, `0.5*tsallis + shannon`.
    #[arg(long, default_value = "shannon")]
    pub reg: String,
    /// Regularization coefficient lambda > 0 (SAC's temperature alpha for shannon).
    #[arg(long, default_value_t = 0.2, allow_negative_numbers = true)]
    pub lambda: f64,
    #[arg(long, default_value_t = 1_000_000)]
    pub total_steps: usize,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Where everything of the run goes (default runs/<env>-<reg>-s<seed>).
    #[arg(long)]
    pub run_dir: Option<PathBuf>,
    #[arg(long, default_value_t = 5000)]
    pub eval_every: usize,
    #[arg(long, default_value_t = 10)]
    pub eval_episodes: usize,
    /// Uniform-random steps before learning starts.
    #[arg(long, default_value_t = 5000)]
    pub learning_starts: usize,
    #[arg(long, default_value_t = 256)]
    pub batch_size: usize,
    #[arg(long, default_value_t = 1_000_000)]
    pub buffer_size: usize,
    #[arg(long, default_value_t = 0.99)]
    pub gamma: f64,
    #[arg(long, default_value_t = 0.005)]
    pub tau: f64,
    #[arg(long, default_value_t = 3e-4)]
    pub lr: f64,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Tabular regularized MDPs: the greedy step, exact solves and the paper's figures.
    Tabular {
        #[command(subcommand)]
        command: TabularCommand,
    },
    /// Environments: list them (no subcommand), the random baseline, action replays.
    Envs {
        /// Print the list as JSON lines.
        #[arg(long)]
        json: bool,
        #[command(subcommand)]
        command: Option<EnvsCommand>,
    },
}

#[derive(Debug, Subcommand)]
pub enum EnvsCommand {
    /// Uniform random policy: prints {"mean_return", "std_return", "mean_length", "std_length", "episodes"}.
    Random {
        /// Environment name, e.g. Hopper or Hopper-v5 (`rac-train envs` lists them).
        #[arg(long)]
        env: String,
        #[arg(long, default_value_t = 10)]
        episodes: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
    },
    /// Replay a JSON list of actions on the unwrapped env; prints one JSON line per step
    /// {"obs", "reward", "terminated", "truncated"}, continuing past terminations.
    Rollout {
        #[arg(long)]
        env: String,
        /// JSON list of actions: arrays of numbers (Box) or integers (Discrete).
        #[arg(long)]
        actions: PathBuf,
        /// Start state: {"qpos": [...], "qvel": [...]} (MuJoCo) or {"state": [...]} (classic control).
        #[arg(long)]
        init_state: Option<PathBuf>,
        /// Seed of the reset that precedes the replay.
        #[arg(long, default_value_t = 0)]
        seed: u64,
    },
}

#[derive(Debug, Subcommand)]
pub enum TabularCommand {
    /// One regularized greedy step (Theorem 1): prints {"policy": [...], "mu": x, "value": x}.
    Greedy {
        /// Regularizer spec, e.g. `tsallis`, `cos(theta=1.2)`, `0.5*tsallis + shannon`.
        #[arg(long)]
        reg: String,
        /// Regularization coefficient lambda > 0.
        #[arg(long, allow_negative_numbers = true)]
        lambda: f64,
        /// Action values, comma separated: `--q 1,0.9,0.5`.
        #[arg(
            long,
            value_delimiter = ',',
            allow_hyphen_values = true,
            required = true
        )]
        q: Vec<f64>,
    },
    /// Solve a tabular regularized MDP exactly (RPI by default) and print or write JSON
    /// {"policy", "v", "q", "iterations", "sparsity", "bellman_residual"}.
    Solve(SolveArgs),
    /// Reproduce Section 5.1 and Appendix H: CSVs, PNG plots and summary.json in DIR.
    Figures(FiguresArgs),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TabularEnv {
    /// Appendix H.1's random MDP (S = --size or 50, A = 10).
    RandomMdp,
    /// The (2N-1)x(2N-1) gridworld, N = --size or 5.
    Gridworld,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Method {
    /// Regularized policy iteration (Appendix F).
    Rpi,
    /// Regularized value iteration.
    Vi,
}

#[derive(Debug, clap::Args)]
pub struct SolveArgs {
    /// An MDP JSON file {"gamma": g, "transitions": [S][A][S'], "rewards": [S][A]}.
    #[arg(long, conflicts_with = "env", required_unless_present = "env")]
    pub mdp: Option<PathBuf>,
    /// A built-in environment instead of --mdp.
    #[arg(long, value_enum)]
    pub env: Option<TabularEnv>,
    /// Seed of the random MDP.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Gridworld N (grid of (2N-1)^2 states), or the random MDP's number of states.
    #[arg(long)]
    pub size: Option<usize>,
    /// Discount of a built-in environment.
    #[arg(long, default_value_t = 0.99)]
    pub gamma: f64,
    /// Regularizer spec.
    #[arg(long)]
    pub reg: String,
    /// Regularization coefficient lambda > 0.
    #[arg(long, allow_negative_numbers = true)]
    pub lambda: f64,
    /// Solver.
    #[arg(long, value_enum, default_value_t = Method::Rpi)]
    pub method: Method,
    /// Write the JSON here instead of printing it.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Debug, clap::Args)]
pub struct FiguresArgs {
    /// Output directory (created).
    #[arg(long)]
    pub out: PathBuf,
    /// Number of log-spaced lambdas in [1e-3, 1e2] (at least 40).
    #[arg(long, default_value_t = 41)]
    pub lambdas: usize,
    /// Gridworld N.
    #[arg(long, default_value_t = 5)]
    pub size: usize,
    /// Seed of the random MDP.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Lambda of the RPI convergence panel.
    #[arg(long, default_value_t = 0.1)]
    pub convergence_lambda: f64,
}

fn train(a: TrainArgs) -> Result<()> {
    let env = a.env.unwrap_or_default();
    let run_dir = a.run_dir.unwrap_or_else(|| {
        let reg: String = a.reg.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
        PathBuf::from(format!("runs/{env}-{reg}-s{}", a.seed))
    });
    let agent = rac_agent::continuous::RacConfig { gamma: a.gamma, tau: a.tau, lr: a.lr, ..Default::default() };
    crate::train::train(&crate::train::TrainOptions {
        env,
        reg: a.reg,
        lambda: a.lambda,
        total_steps: a.total_steps,
        seed: a.seed,
        run_dir,
        eval_every: a.eval_every,
        eval_episodes: a.eval_episodes,
        learning_starts: a.learning_starts,
        batch_size: a.batch_size,
        buffer_size: a.buffer_size,
        agent,
    })
}

pub fn run(cli: Cli) -> Result<()> {
    let Some(command) = cli.command else { return train(cli.train) };
    match command {
        Command::Tabular { command } => match command {
            TabularCommand::Greedy { reg, lambda, q } => crate::tabular::greedy(&reg, lambda, &q),
            TabularCommand::Solve(args) => crate::tabular::solve(&args),
            TabularCommand::Figures(args) => crate::tabular::figures::run(&args),
        },
        Command::Envs { json, command } => match command {
            None => crate::envs::list(json),
            Some(EnvsCommand::Random { env, episodes, seed }) => crate::envs::random_baseline(&env, episodes, seed),
            Some(EnvsCommand::Rollout { env, actions, init_state, seed }) => {
                crate::envs::rollout(&env, &actions, init_state.as_deref(), seed)
            }
        },
    }
}
