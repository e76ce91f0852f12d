//! The arguments of `rac-train envs [random|rollout]`.

use std::path::PathBuf;

use clap::Subcommand;

/// What `rac-train envs` runs besides listing the envs.
#[derive(Debug, Subcommand)]
pub enum EnvsCommand {
    /// Uniform random policy: prints {"mean_return", "std_return", "mean_length", "std_length", "episodes"}.
    Random {
        /// Environment name, e.g. Hopper or Hopper-v5 (`rac-train envs` lists them).
        #[arg(long)]
        env: String,
        /// Episodes to run.
        #[arg(long, default_value_t = 10)]
        episodes: usize,
        /// Seed of the first reset and of the random actions.
        #[arg(long, default_value_t = 0)]
        seed: u64,
    },
    /// Replay a JSON list of actions on the unwrapped env; prints one JSON line per step
    /// {"obs", "reward", "terminated", "truncated"}, continuing past terminations.
    Rollout {
        /// Environment name, e.g. Hopper or Hopper-v5 (`rac-train envs` lists them).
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
