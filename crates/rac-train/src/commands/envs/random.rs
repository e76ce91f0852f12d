//! `rac-train envs random`: the uniform-random-policy baseline that score normalization needs.

use crate::stats::mean_std;
use anyhow::{bail, Result};
use rac_envs::checker::sample_action;
use rac_envs::make;
use rac_envs::seeding::EnvRng;
use rand::SeedableRng;
use serde_json::json;

/// Runs `episodes` episodes of `gym.make(env)` (time limit included) with uniformly random
/// actions. The first reset uses `seed` and later ones continue its stream (Gymnasium's
/// convention); the actions come from a generator seeded with `seed` too. Prints
/// `{"mean_return", "std_return", "mean_length", "std_length", "episodes"}`. For an env that
/// reports its own episodes (the Atari stacks, whose learner episodes are single lives with
/// clipped rewards), an episode is a whole game, with its raw return and length.
pub fn random_baseline(env: &str, episodes: usize, seed: u64) -> Result<()> {
    if episodes == 0 {
        bail!("--episodes must be at least 1");
    }
    let mut env = make(env)?;
    let space = env.action_space().clone();
    let mut rng = EnvRng::seed_from_u64(seed);
    let whole_games = env.reports_episodes();
    let (mut returns, mut lengths) = (Vec::with_capacity(episodes), Vec::with_capacity(episodes));
    for episode in 0..episodes {
        env.reset(if episode == 0 { Some(seed) } else { None });
        let (mut ret, mut len) = (0.0, 0usize);
        loop {
            let step = env.step(&sample_action(&space, &mut rng))?;
            ret += step.reward;
            len += 1;
            if step.done() {
                match (whole_games, step.info.episode) {
                    (false, _) => break,
                    (true, Some(game)) => {
                        (ret, len) = (game.ret, game.length);
                        break;
                    }
                    (true, None) => {
                        env.reset(None);
                    }
                }
            }
        }
        returns.push(ret);
        lengths.push(len as f64);
    }
    let (mean_return, std_return) = mean_std(&returns);
    let (mean_length, std_length) = mean_std(&lengths);
    crate::say!(
        "{}",
        json!({"mean_return": mean_return, "std_return": std_return, "mean_length": mean_length,
               "std_length": std_length, "episodes": episodes})
    )?;
    Ok(())
}
