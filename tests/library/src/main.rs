//! rac as a library: a regularizer of one's own, trained on Pendulum with rac's loop, logs and
//! checkpoints, and a MuJoCo env from rac's registry.
//!
//! `cargo run -- RUN_DIR [STEPS]`

use anyhow::Result;
use rac_core::{Regularizer, Tensor};
use rac_train::train::{train_with, LambdaArg, RunConfig};
use std::sync::Arc;

/// `phi(x) = (1 - x)^2 / 2 + (1 - x)`: non-increasing, `phi(1) = 0`, `x phi(x)` strictly concave
/// on (0, 1] (Assumption 1), with `f'(0) = 3/2` finite, so it can be sparse (Theorem 2).
#[derive(Debug)]
struct HalfSquare;

impl Regularizer for HalfSquare {
    fn name(&self) -> String {
        "half-square".into()
    }
    fn phi(&self, x: f64) -> f64 {
        0.5 * (1.0 - x).powi(2) + (1.0 - x)
    }
    fn phi_tensor(&self, x: Tensor<1>) -> Tensor<1> {
        let m = x.neg().add_scalar(1.0);
        m.clone().square().mul_scalar(0.5) + m
    }
}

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
