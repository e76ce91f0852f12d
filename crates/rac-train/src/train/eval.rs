//! Greedy evaluation: during training and `rac-train eval --checkpoint DIR`.

use super::checkpoint;
use super::config::RunConfig;
use super::env::make_env;
use super::learner::{Learner, Mode};
use crate::stats::mean_std;
use crate::tabular::parse_regularizer;
use anyhow::{bail, Result};
use burn::tensor::Device;
use rac_agent::temperature::LambdaSetting;
use rac_envs::Env;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Runs `episodes` episodes with the greedy policy (`tanh(mean)` or the argmax); episode k
/// resets with `seed + k`.
pub fn evaluate(
    learner: &Learner,
    env: &mut dyn Env,
    episodes: usize,
    seed: u64,
    dev: &Device,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<f64>> {
    let mut returns = Vec::with_capacity(episodes);
    for k in 0..episodes {
        let (mut obs, _) = env.reset(Some(seed + k as u64));
        let mut ret = 0.0;
        loop {
            let step = env.step(&learner.act(&obs, Mode::Greedy, dev, rng))?;
            ret += step.reward;
            if step.done() {
                break;
            }
            obs = step.obs;
        }
        returns.push(ret);
    }
    Ok(returns)
}

/// `rac-train eval --checkpoint DIR`: the saved policy's greedy returns, one JSON line.
pub fn eval_checkpoint(dir: &std::path::Path, episodes: usize, seed: u64) -> Result<()> {
    if episodes == 0 {
        bail!("--episodes must be at least 1");
    }
    let run_dir = if dir.ends_with("checkpoint") {
        dir.parent().unwrap_or(dir).to_path_buf()
    } else {
        dir.to_path_buf()
    };
    let opts = RunConfig::from_run_dir(&run_dir)?;
    let reg = parse_regularizer(&opts.reg)?;
    let mut env = make_env(&opts.env)?;
    let action_space = env.action_space().clone();
    let base = opts.device.device()?;
    base.seed(seed);
    let fresh = Learner::new(
        env.observation_space(),
        &action_space,
        reg,
        LambdaSetting::Fixed(1.0),
        opts.rac_config(),
        &base.clone().autodiff(),
    );
    // A fixed-lambda learner ignores the temperature files: acting needs only the networks.
    let learner = checkpoint::load(&run_dir, fresh)?.0;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let returns = evaluate(&learner, env.as_mut(), episodes, seed, &base, &mut rng)?;
    let (mean, std) = mean_std(&returns);
    println!(
        "{}",
        serde_json::json!({"mean_return": mean, "std_return": std, "episodes": episodes, "env": opts.env, "reg": opts.reg})
    );
    Ok(())
}
