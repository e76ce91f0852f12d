//! `rac-train envs`: list the environments, measure the random-policy baseline, replay actions.

mod random;
mod rollout;

pub use random::random_baseline;
pub use rollout::rollout;

use anyhow::Result;
use rac_envs::make_unwrapped;
use rac_envs::registry::{available, ENV_SPECS};
use serde_json::json;

/// Prints every registered env with its spaces (a table, or JSON lines with `--json`). Envs this
/// build cannot make (MuJoCo without the `mujoco` feature, or without libmujoco's model files)
/// are listed with the reason.
pub fn list(as_json: bool) -> Result<()> {
    if !as_json {
        println!(
            "{:<26} {:<22} {:<48} {:<28} {:>6} {:>9}",
            "id", "name", "observation space", "action space", "limit", "threshold"
        );
    }
    for spec in ENV_SPECS {
        let made = make_unwrapped(spec.id);
        let threshold = spec
            .reward_threshold
            .map_or("-".to_string(), |t| t.to_string());
        match (&made, as_json) {
            (Ok(env), true) => println!(
                "{}",
                json!({"id": spec.id, "name": spec.name, "observation_space": env.observation_space(),
                       "action_space": env.action_space(), "max_episode_steps": spec.max_episode_steps,
                       "reward_threshold": spec.reward_threshold})
            ),
            (Ok(env), false) => println!(
                "{:<26} {:<22} {:<48} {:<28} {:>6} {:>9}",
                spec.id,
                spec.name,
                env.observation_space().describe(),
                env.action_space().describe(),
                spec.max_episode_steps
                    .map_or("-".to_string(), |n| n.to_string()),
                threshold
            ),
            (Err(e), true) => println!(
                "{}",
                json!({"id": spec.id, "name": spec.name, "unavailable": e.to_string()})
            ),
            (Err(e), false) => println!("{:<26} {:<22} unavailable: {e}", spec.id, spec.name),
        }
    }
    if available().count() < ENV_SPECS.len() && !as_json {
        println!("(the MuJoCo envs need the `mujoco` cargo feature: run `bash scripts/setup.sh`, then build with default features)");
    }
    Ok(())
}
