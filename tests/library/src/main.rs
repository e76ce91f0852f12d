//! rac as a library: a regularizer of one's own, trained on Pendulum with rac's loop, logs and
//! checkpoints, and a MuJoCo env from rac's registry.
//!
//! `cargo run -- RUN_DIR [STEPS]`

use anyhow::Result;
use rac_core::Regularizer;
use rac_train::train::{train_with, LambdaArg, RunConfig};
use std::sync::Arc;

// rac's example regularizer (`phi(x) = (1 - x)^2 / 2 + (1 - x)`), the one docs/library.md
// writes out; a crate of your own defines its regularizer in place.
#[path = "../../../examples/half_square.rs"]
mod half_square;
use half_square::HalfSquare;

fn main() -> Result<()> {
    let mut args = std::env::args().skip(1);
    let run_dir = args.next().unwrap_or_else(|| "runs/library-user".into());
    let steps: usize = args.next().map_or(Ok(2000), |s| s.parse())?;

    // A MuJoCo env: libmujoco is found through the rpath of build.rs.
    let mut hopper = rac_envs::make("Hopper")?;
    let (obs, _) = hopper.reset(Some(0));
    println!("Hopper-v5 reset: {} observations", obs.len());

    let opts = RunConfig {
        env: "Pendulum".into(),
        reg: HalfSquare.name(),
        lambda: LambdaArg::Value(0.1),
        total_steps: steps,
        learning_starts: steps / 2,
        eval_every: steps,
        eval_episodes: 1,
        hidden: vec![32, 32],
        run_dir: Some(run_dir.into()),
        ..RunConfig::default()
    };
    train_with(&opts, Arc::new(HalfSquare), false)?;
    println!("trained {steps} steps");
    Ok(())
}
