//! The env the agent sees: `make(name)`, with the agent's [-1, 1] actions rescaled to the env's
//! bounds for a `Box` action space.

use anyhow::Result;
use rac_envs::wrappers::RescaleAction;
use rac_envs::{make, Env, Space};

pub fn make_env(name: &str) -> Result<Box<dyn Env>> {
    let env = make(name)?;
    Ok(match env.action_space() {
        Space::Box(_) => Box::new(RescaleAction::new(env, -1.0, 1.0)?),
        Space::Discrete { .. } => env,
    })
}
