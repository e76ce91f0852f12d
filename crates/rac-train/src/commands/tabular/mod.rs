//! `rac-train tabular ...`: the greedy step, exact solves, and the paper's figures.

mod args;
pub mod figures;

pub use args::{FiguresArgs, Method, SolveArgs, TabularCommand, TabularEnv};

use std::path::Path;

use anyhow::{bail, Context, Result};
use rac_core::tabular::{
    gridworld, random_mdp, regularized_policy_iteration, regularized_value_iteration,
    RandomMdpConfig, RpiOptions, TabularMdp, TabularSolution,
};
use serde_json::json;

use crate::spec::{check_lambda, parse_regularizer};

/// `rac-train tabular greedy`: prints the greedy step (Theorem 1) of `q` as JSON.
pub fn greedy(spec: &str, lambda: f64, q: &[f64]) -> Result<()> {
    check_lambda(lambda)?;
    let reg = parse_regularizer(spec)?;
    let step = rac_core::greedy_step(reg.as_ref(), q, lambda)?;
    let out = json!({"policy": step.policy, "mu": step.mu, "value": step.value});
    crate::say!("{out}")?;
    Ok(())
}

/// `rac-train tabular solve`: solves the MDP by RPI or value iteration and prints or writes the JSON.
pub fn solve(args: &SolveArgs) -> Result<()> {
    check_lambda(args.lambda)?;
    let reg = parse_regularizer(&args.reg)?;
    let mdp = match (&args.mdp, args.env) {
        (Some(path), _) => load_mdp(path)?,
        (None, Some(env)) => builtin_env(env, args.size, args.seed, args.gamma)?,
        (None, None) => bail!("give --mdp FILE.json or --env random-mdp|gridworld"),
    };
    let solution = match args.method {
        Method::Rpi => {
            regularized_policy_iteration(&mdp, reg.as_ref(), args.lambda, RpiOptions::default())?
        }
        Method::Vi => regularized_value_iteration(&mdp, reg.as_ref(), args.lambda, 1e-12, 100_000)?,
    };
    let text = solution_json(&mdp, &solution).to_string();
    match &args.out {
        Some(path) => std::fs::write(path, text + "\n")
            .with_context(|| format!("cannot write {}", path.display()))?,
        None => crate::say!("{text}")?,
    }
    Ok(())
}

/// Reads and checks an MDP JSON file.
pub fn load_mdp(path: &Path) -> Result<TabularMdp> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the MDP file {}", path.display()))?;
    TabularMdp::from_json(&text).with_context(|| format!("in {}", path.display()))
}

/// The built-in random MDP (`size` states, default 50) or gridworld (`N = size`, default 5).
pub fn builtin_env(
    env: TabularEnv,
    size: Option<usize>,
    seed: u64,
    gamma: f64,
) -> Result<TabularMdp> {
    if !(0.0..1.0).contains(&gamma) {
        bail!("--gamma must be in [0, 1), got {gamma}");
    }
    Ok(match env {
        TabularEnv::RandomMdp => {
            let n_states = size.unwrap_or(50);
            if n_states == 0 {
                bail!("--size must be >= 1 for random-mdp (it is the number of states)");
            }
            let config = RandomMdpConfig {
                n_states,
                gamma,
                ..RandomMdpConfig::default()
            };
            random_mdp(config, seed)
        }
        TabularEnv::Gridworld => {
            let n = size.unwrap_or(5);
            if n < 2 {
                bail!("--size must be >= 2 for gridworld (the grid is (2N-1)x(2N-1))");
            }
            gridworld(n, gamma)
        }
    })
}

/// The solve output: `{"policy": [S][A], "v": [S], "q": [S][A], "iterations", "sparsity",
/// "bellman_residual"}`.
pub fn solution_json(mdp: &TabularMdp, s: &TabularSolution) -> serde_json::Value {
    let rows = |flat: &[f64]| -> Vec<Vec<f64>> {
        flat.chunks(mdp.n_actions()).map(<[f64]>::to_vec).collect()
    };
    json!({
        "policy": rows(&s.policy),
        "v": s.v,
        "q": rows(&s.q),
        "iterations": s.iterations,
        "sparsity": s.sparsity,
        "bellman_residual": s.bellman_residual,
    })
}

/// Runs `rac-train tabular COMMAND`.
pub fn run(command: TabularCommand) -> Result<()> {
    match command {
        TabularCommand::Greedy { reg, lambda, q } => greedy(&reg, lambda, &q),
        TabularCommand::Solve(args) => solve(&args),
        TabularCommand::Figures(args) => figures::run(&args),
    }
}
