//! rac's envs against Gymnasium 1.4, step for step.
//!
//! `tests/reference/gym_trace.py` drives Gymnasium (`gym.make`, `reset(seed)`, then
//! `set_state` / `unwrapped.state =` with the reset state, float64 actions, continuing through
//! `.unwrapped` after a termination) and writes JSON traces; here the same initial state and
//! actions are replayed on `make_unwrapped`. Required: every observation value and every reward
//! bitwise equal (as README says; the first difference is reported with its size against 1e-9)
//! and every `terminated` flag equal. MuJoCo: 5 seeds x 300 steps per env (both sides call the
//! same libmujoco); classic control: 5 seeds x 200 steps.
//!
//! Without the venv the tests fail with the setup command (`RAC_SKIP_REFERENCE=1` skips them).

#[path = "../../../tests/support/reference_python.rs"]
mod reference_python;

use rac_envs::{make_unwrapped, Action, EnvState};
use reference_python::{python_or_skip, repo_root, scratch};
use serde::Deserialize;
use std::process::Command;

const TOL: f64 = 1e-9;

#[derive(Deserialize)]
struct TraceStep {
    obs: Vec<f64>,
    reward: f64,
    terminated: bool,
}

#[derive(Deserialize)]
struct Trace {
    env: String,
    seed: u64,
    init_state: EnvState,
    actions: Vec<Action>,
    steps: Vec<TraceStep>,
}

fn gymnasium_traces(env: &str, steps: usize) -> Option<Vec<Trace>> {
    let python = python_or_skip(&format!("differential test {env}"))?;
    let out = scratch(&format!("gym_trace_{env}.json"));
    let status = Command::new(python)
        .arg(repo_root().join("tests/reference/gym_trace.py"))
        .args([
            "--env",
            env,
            "--steps",
            &steps.to_string(),
            "--seeds",
            "0",
            "1",
            "2",
            "3",
            "4",
            "--out",
        ])
        .arg(&out)
        .status()
        .expect("the reference Python runs");
    assert!(status.success(), "gym_trace.py failed for {env}");
    let text = std::fs::read_to_string(&out).expect("the trace was written");
    Some(serde_json::from_str(&text).expect("the trace parses"))
}

/// Replays each trace and returns (max |obs diff|, max |reward diff|, bitwise-equal steps, steps).
fn replay(trace: &Trace) -> (f64, f64, usize, usize) {
    let mut env = make_unwrapped(&trace.env).unwrap_or_else(|e| panic!("{e}"));
    env.reset(Some(trace.seed));
    env.set_state(&trace.init_state)
        .unwrap_or_else(|e| panic!("{e}"));
    let (mut max_obs, mut max_rew, mut bitwise) = (0.0f64, 0.0f64, 0);
    for (t, (action, want)) in trace.actions.iter().zip(&trace.steps).enumerate() {
        let got = env
            .step(action)
            .unwrap_or_else(|e| panic!("{} seed {} step {t}: {e}", trace.env, trace.seed));
        assert_eq!(
            got.obs.len(),
            want.obs.len(),
            "{} step {t}: observation length",
            trace.env
        );
        let obs_diff = got
            .obs
            .iter()
            .zip(&want.obs)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let rew_diff = (got.reward - want.reward).abs();
        assert!(
            obs_diff <= TOL && rew_diff <= TOL,
            "{} seed {} step {t}: |obs diff| {obs_diff:e}, |reward diff| {rew_diff:e} (tolerance {TOL:e}); reward {} vs Gymnasium {}",
            trace.env, trace.seed, got.reward, want.reward
        );
        assert_eq!(
            got.terminated, want.terminated,
            "{} seed {} step {t}: terminated",
            trace.env, trace.seed
        );
        bitwise +=
            usize::from(got.obs == want.obs && got.reward.to_bits() == want.reward.to_bits());
        max_obs = max_obs.max(obs_diff);
        max_rew = max_rew.max(rew_diff);
    }
    (max_obs, max_rew, bitwise, trace.steps.len())
}

fn differential(env: &str, steps: usize) {
    let Some(traces) = gymnasium_traces(env, steps) else {
        return;
    };
    assert_eq!(traces.len(), 5);
    let mut terminations = 0;
    for trace in &traces {
        assert_eq!(trace.steps.len(), steps);
        terminations += trace.steps.iter().filter(|s| s.terminated).count();
        let (obs, rew, bitwise, n) = replay(trace);
        eprintln!("{env} seed {}: max |obs diff| {obs:e}, max |reward diff| {rew:e}, bitwise {bitwise}/{n}", trace.seed);
        assert_eq!(
            bitwise, n,
            "{env} seed {}: only {bitwise} of {n} steps are bitwise equal to Gymnasium's (max |obs diff| {obs:e}, max |reward diff| {rew:e})",
            trace.seed
        );
    }
    eprintln!("{env}: {terminations} terminated steps across the traces");
}

#[test]
fn pendulum_matches_gymnasium() {
    differential("Pendulum-v1", 200);
}

#[test]
fn cartpole_matches_gymnasium() {
    differential("CartPole-v1", 200);
}

#[test]
fn mountain_car_continuous_matches_gymnasium() {
    differential("MountainCarContinuous-v0", 200);
}

#[cfg(feature = "mujoco")]
mod mujoco {
    use super::differential;

    #[test]
    fn hopper_matches_gymnasium() {
        differential("Hopper-v5", 300);
    }

    #[test]
    fn walker2d_matches_gymnasium() {
        differential("Walker2d-v5", 300);
    }

    #[test]
    fn half_cheetah_matches_gymnasium() {
        differential("HalfCheetah-v5", 300);
    }

    #[test]
    fn ant_matches_gymnasium() {
        differential("Ant-v5", 300);
    }
}
