//! `rac-train envs rollout`: replay a list of actions from a given state and print every step,
//! the tool for checking an env against Gymnasium.

use anyhow::{bail, Context, Result};
use rac_envs::{make_unwrapped, Action, Env, EnvState, Space};
use serde_json::{json, Value};
use std::path::Path;

/// Parses one action of the actions file for `space`: an array of numbers for a `Box` (a bare
/// number is accepted for a one-dimensional box), a non-negative integer (or `[integer]`) for
/// `Discrete`.
fn parse_action(value: &Value, space: &Space, index: usize) -> Result<Action> {
    let describe = space.describe();
    match (space, value) {
        (Space::Discrete { n }, Value::Number(x)) => match x.as_u64() {
            Some(i) if (i as usize) < *n => Ok(Action::Discrete(i as usize)),
            _ => bail!("action {index} is {x}: expected an integer in 0..{n} (the action space is {describe})"),
        },
        // `[i]` is accepted for a discrete action too (a one-element array, as NumPy writes it).
        (Space::Discrete { .. }, Value::Array(xs)) if xs.len() == 1 => parse_action(&xs[0], space, index),
        (Space::Box(b), Value::Array(xs)) => {
            let values: Option<Vec<f64>> = xs.iter().map(Value::as_f64).collect();
            match values {
                Some(v) if v.len() == b.flat_dim() => Ok(Action::Continuous(v)),
                _ => bail!("action {index} is {value}: expected an array of {} numbers (the action space is {describe})", b.flat_dim()),
            }
        }
        (Space::Box(b), Value::Number(x)) if b.flat_dim() == 1 => Ok(Action::Continuous(vec![x.as_f64().unwrap_or(f64::NAN)])),
        _ => bail!("action {index} is {value}: it does not fit the action space {describe}"),
    }
}

fn read_json(path: &Path, what: &str) -> Result<Value> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the {what} file {}", path.display()))?;
    serde_json::from_str(&text)
        .with_context(|| format!("the {what} file {} is not valid JSON", path.display()))
}

/// `make_unwrapped(env)`, `reset(seed)`, then `set_state(init)` if given, then one JSON line per
/// action: `{"obs", "reward", "terminated", "truncated"}`. There is no time limit and stepping
/// goes on after a termination, as through Gymnasium's `env.unwrapped`.
pub fn rollout(env: &str, actions: &Path, init_state: Option<&Path>, seed: u64) -> Result<()> {
    let mut env = make_unwrapped(env)?;
    let space = env.action_space().clone();
    let list = match read_json(actions, "actions")? {
        Value::Array(list) => list,
        other => bail!(
            "the actions file {} must hold a JSON list of actions, found {other}",
            actions.display()
        ),
    };
    let actions: Vec<Action> = list
        .iter()
        .enumerate()
        .map(|(i, v)| parse_action(v, &space, i))
        .collect::<Result<_>>()
        .with_context(|| format!("in the actions file {}", actions.display()))?;
    env.reset(Some(seed));
    if let Some(path) = init_state {
        let state: EnvState = serde_json::from_value(read_json(path, "init state")?).with_context(|| {
            format!("the init state file {} must be {{\"qpos\": [...], \"qvel\": [...]}} (MuJoCo) or {{\"state\": [...]}} (classic control)", path.display())
        })?;
        env.set_state(&state)?;
    }
    print_steps(env.as_mut(), &actions)
}

fn print_steps(env: &mut dyn Env, actions: &[Action]) -> Result<()> {
    use std::io::Write;
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    for (t, action) in actions.iter().enumerate() {
        let step = env.step(action).with_context(|| format!("step {t}"))?;
        let line = json!({"obs": step.obs, "reward": step.reward, "terminated": step.terminated, "truncated": step.truncated});
        writeln!(out, "{line}")?;
    }
    out.flush()?;
    Ok(())
}
