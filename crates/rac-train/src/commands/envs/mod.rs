//! `rac-train envs`: list the environments, measure the random-policy baseline, replay actions.

mod args;
mod random;
mod rollout;

pub use args::EnvsCommand;

pub use random::random_baseline;
pub use rollout::rollout;

use anyhow::Result;
use rac_envs::make_unwrapped;
use rac_envs::registry::{available, specs, AtariVariant, EnvKind};
use rac_envs::{BoxSpace, DType, Space};
use rayon::prelude::*;
use serde_json::json;
use std::collections::HashMap;

/// Prints every registered env with its spaces (a table, or JSON lines with `--json`). Envs this
/// build cannot make (MuJoCo without the `mujoco` feature or its files, Atari without the
/// `atari` feature or its ROMs) are listed with the reason. An Atari game is loaded once (ALE
/// takes ~0.2 s per load; the games load in parallel) and its four ids share its spaces.
pub fn list(as_json: bool) -> Result<()> {
    if !as_json {
        crate::say!(
            "{:<26} {:<22} {:<48} {:<28} {:>6} {:>9}",
            "id",
            "name",
            "observation space",
            "action space",
            "limit",
            "threshold"
        )?;
    }
    let atari_spaces: HashMap<&str, Result<(Space, Space), String>> = specs()
        .filter_map(|s| match s.kind {
            EnvKind::Atari {
                rom,
                variant: AtariVariant::NoFrameskipV4,
            } => Some((rom, s.id)),
            _ => None,
        })
        .collect::<Vec<_>>()
        .into_par_iter()
        .map(|(rom, id)| {
            let spaces = make_unwrapped(id)
                .map(|env| (env.observation_space().clone(), env.action_space().clone()))
                .map_err(|e| e.to_string());
            (rom, spaces)
        })
        .collect();
    for spec in specs() {
        let spaces = match spec.kind {
            EnvKind::Atari { rom, variant } => {
                atari_spaces[rom].clone().map(|(obs, act)| match variant {
                    AtariVariant::Dqn { .. } => (dqn_observation_space(), act),
                    _ => (obs, act),
                })
            }
            _ => make_unwrapped(spec.id)
                .map(|env| (env.observation_space().clone(), env.action_space().clone()))
                .map_err(|e| e.to_string()),
        };
        let threshold = spec
            .reward_threshold
            .map_or("-".to_string(), |t| t.to_string());
        match (&spaces, as_json) {
            (Ok((obs, act)), true) => crate::say!(
                "{}",
                json!({"id": spec.id, "name": spec.name, "observation_space": obs,
                       "action_space": act, "max_episode_steps": spec.max_episode_steps,
                       "reward_threshold": spec.reward_threshold})
            )?,
            (Ok((obs, act)), false) => crate::say!(
                "{:<26} {:<22} {:<48} {:<28} {:>6} {:>9}",
                spec.id,
                spec.name,
                obs.describe(),
                act.describe(),
                spec.max_episode_steps
                    .map_or("-".to_string(), |n| n.to_string()),
                threshold
            )?,
            (Err(e), true) => crate::say!(
                "{}",
                json!({"id": spec.id, "name": spec.name, "unavailable": e})
            )?,
            (Err(e), false) => crate::say!("{:<26} {:<22} unavailable: {e}", spec.id, spec.name)?,
        }
    }
    if available().count() < specs().count() && !as_json {
        crate::say!("(the MuJoCo envs need the `mujoco` cargo feature and the Atari games the `atari` feature: run `bash scripts/setup.sh`, then build with `--features atari`)")?;
    }
    Ok(())
}

/// The DQN stack's frames: 84 x 84 x 4 bytes.
fn dqn_observation_space() -> Space {
    let side = rac_envs::atari::DQN_SCREEN;
    Space::Box(BoxSpace::uniform(
        0.0,
        255.0,
        &[side, side, rac_envs::atari::FRAME_STACK],
        DType::Uint8,
    ))
}

/// Runs `rac-train envs [COMMAND]` (`None`: the list).
pub fn run(json: bool, command: Option<EnvsCommand>) -> Result<()> {
    match command {
        None => list(json),
        Some(EnvsCommand::Random {
            env,
            episodes,
            seed,
        }) => random_baseline(&env, episodes, seed),
        Some(EnvsCommand::Rollout {
            env,
            actions,
            init_state,
            seed,
        }) => rollout(&env, &actions, init_state.as_deref(), seed),
    }
}
