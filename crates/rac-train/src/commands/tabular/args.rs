//! The arguments of `rac-train tabular greedy|solve|figures`.

use std::path::PathBuf;

use clap::{Subcommand, ValueEnum};

/// The subcommands of `rac-train tabular`.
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

/// A built-in tabular environment (Section 5.1, Appendix H.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TabularEnv {
    /// Appendix H.1's random MDP (S = --size or 50, A = 10).
    RandomMdp,
    /// The (2N-1)x(2N-1) gridworld, N = --size or 5.
    Gridworld,
}

/// The solver of `rac-train tabular solve`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Method {
    /// Regularized policy iteration (Appendix F).
    Rpi,
    /// Regularized value iteration.
    Vi,
}

/// The options of `rac-train tabular solve`.
#[derive(Debug, clap::Args)]
pub struct SolveArgs {
    /// An MDP JSON file `{"gamma": g, "transitions": [S][A][S'], "rewards": [S][A]}`.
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

/// The options of `rac-train tabular figures`.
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
