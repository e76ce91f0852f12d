//! Training RAC with a regularizer of your own, through `rac_train` as a library: the same loop,
//! logs and checkpoints as `rac-train --env ...`, with any `Regularizer` in place of `--reg`.
//!
//! Run: `cargo run -p rac-train --example train_custom_regularizer [-- ENV STEPS]`
//! (default: CartPole for 20000 steps; the run goes to `runs/custom-half-square/`).

#[path = "half_square.rs"]
pub mod half_square;

use anyhow::Result;
use rac_core::Regularizer;
use rac_train::train::{train_with, LambdaArg, RunConfig};
use std::sync::Arc;

pub fn main() -> Result<()> {
    let mut args = std::env::args().skip(1);
    let env = args.next().unwrap_or_else(|| "CartPole".into());
    let steps = args.next().map_or(Ok(20_000), |s| s.parse())?;
    run(&env, steps, "runs/custom-half-square".as_ref())
}

/// Trains `env` for `steps` steps with [`half_square::HalfSquare`] into `run_dir`.
pub fn run(env: &str, steps: usize, run_dir: &std::path::Path) -> Result<()> {
    let reg = Arc::new(half_square::HalfSquare);
    let opts = RunConfig {
        env: env.into(),
        reg: reg.name(), // recorded in config.json
        lambda: LambdaArg::Value(0.05),
        total_steps: steps,
        learning_starts: 1000.min(steps / 2),
        lr: 1e-4,
        hidden: vec![64, 64],
        eval_every: 2500.min(steps),
        run_dir: Some(run_dir.to_path_buf()),
        ..RunConfig::default()
    };
    // The regularizer is checked against Assumption 1 before anything is built; with
    // f'(0) finite it uses the paper's sparse head on discrete actions.
    train_with(&opts, reg, false)
}
