//! `rac-train envs`: the list, the random baseline, and `rollout` against a Gymnasium trace.

#[path = "../../../tests/support/reference_python.rs"]
mod reference_python;

use reference_python::{python_or_skip, repo_root, scratch};
use serde_json::Value;
use std::process::{Command, Output};

#[path = "../../../tests/support/cli.rs"]
mod cli;
use cli::rac;

fn stdout(out: &Output) -> String {
    assert!(
        out.status.success(),
        "rac-train failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).expect("utf-8")
}

#[test]
fn envs_lists_every_registered_env_with_its_spaces() {
    let text = stdout(&rac(&["envs", "--json"]));
    let rows: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).expect("a JSON line"))
        .collect();
    let ids: Vec<&str> = rows.iter().map(|r| r["id"].as_str().unwrap()).collect();
    // Without the `mujoco` feature the MuJoCo envs are still listed, as unavailable.
    for id in [
        "Hopper-v5",
        "Walker2d-v5",
        "HalfCheetah-v5",
        "Ant-v5",
        "Pendulum-v1",
        "CartPole-v1",
        "MountainCarContinuous-v0",
    ] {
        assert!(ids.contains(&id), "{id} missing from {ids:?}");
    }
    let cartpole = rows.iter().find(|r| r["id"] == "CartPole-v1").unwrap();
    assert_eq!(cartpole["action_space"]["n"], 2);
    // Atari: listed in every build; with the `atari` feature with the DQN stack's spaces.
    for id in [
        "Breakout-dqn",
        "BreakoutNoFrameskip-v4",
        "ALE/Seaquest-v5",
        "Alien-dqn-sticky",
    ] {
        assert!(ids.contains(&id), "{id} not listed");
    }
    let breakout = rows.iter().find(|r| r["id"] == "Breakout-dqn").unwrap();
    if cfg!(feature = "atari") {
        assert_eq!(
            breakout["observation_space"]["shape"],
            serde_json::json!([84, 84, 4])
        );
        assert_eq!(breakout["observation_space"]["dtype"], "uint8");
        assert_eq!(breakout["action_space"]["n"], 4);
    } else {
        assert!(breakout["unavailable"]
            .as_str()
            .unwrap()
            .contains("--features atari"));
    }
    let table = stdout(&rac(&["envs"]));
    assert!(
        table.contains("Box(-2, 2, (1,), float32)") && table.contains("Discrete(2)"),
        "{table}"
    );
    if cfg!(feature = "mujoco") {
        assert!(
            table.contains("Box(-inf, inf, (11,), float64)")
                && table.contains("Box(-1, 1, (3,), float32)"),
            "{table}"
        );
    }
}

/// The random baseline of an Atari stack counts whole games with raw scores: a random Breakout
/// game (5 lives) lasts well over one life, and the same seed gives the same games.
#[cfg(feature = "atari")]
#[test]
fn random_baseline_of_an_atari_stack_is_per_game() {
    let run = |env: &str| -> Value {
        let args = [
            "envs",
            "random",
            "--env",
            env,
            "--episodes",
            "3",
            "--seed",
            "1",
        ];
        serde_json::from_str(stdout(&rac(&args)).trim()).unwrap()
    };
    let stack = run("Breakout");
    assert_eq!(stack, run("Breakout"), "same seed, same games");
    let raw = run("BreakoutNoFrameskip-v4");
    // A raw game is ~4x the frames of a stack game (frame skip 4) and the scores are alike.
    let (stack_len, raw_len) = (
        stack["mean_length"].as_f64().unwrap(),
        raw["mean_length"].as_f64().unwrap(),
    );
    assert!(
        stack_len > 100.0 && raw_len > 2.0 * stack_len,
        "{stack} {raw}"
    );
    assert!(stack["mean_return"].as_f64().unwrap() >= 0.0, "{stack}");
}

#[test]
fn random_baseline_is_seeded_and_plausible() {
    let run = || -> Value {
        serde_json::from_str(
            stdout(&rac(&[
                "envs",
                "random",
                "--env",
                "CartPole",
                "--episodes",
                "50",
                "--seed",
                "3",
            ]))
            .trim(),
        )
        .unwrap()
    };
    let (a, b) = (run(), run());
    assert_eq!(a, b, "same seed, same baseline");
    for key in ["mean_return", "std_return", "mean_length", "std_length"] {
        assert!(a[key].as_f64().is_some_and(f64::is_finite), "{key} in {a}");
    }
    assert_eq!(a["episodes"], 50);
    // CartPole's reward is 1 per step, so return == length; a random policy lasts ~22 steps.
    assert_eq!(a["mean_return"], a["mean_length"]);
    let mean = a["mean_length"].as_f64().unwrap();
    assert!(
        (12.0..40.0).contains(&mean),
        "random CartPole mean length {mean}"
    );
}

#[test]
fn bad_input_exits_2_with_a_message() {
    let out = rac(&["envs", "random", "--env", "Pendulm"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("did you mean 'Pendulum'") && !err.contains("panicked"),
        "{err}"
    );
    let actions = scratch("bad_actions.json");
    std::fs::write(&actions, "[[0.5], [\"x\"]]").unwrap();
    let out = rac(&[
        "envs",
        "rollout",
        "--env",
        "Pendulum",
        "--actions",
        actions.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("action 1") && err.contains("expected an array of 1 numbers"),
        "{err}"
    );
}

/// `rollout` reproduces a Gymnasium trace through files, as a user would check an env:
/// every obs value and reward bitwise, every terminated flag equal.
fn rollout_matches_gymnasium(env: &str, steps: usize) {
    let Some(python) = python_or_skip("rollout vs Gymnasium") else {
        return;
    };
    let trace_path = scratch(&format!("cli_trace_{env}.json"));
    let ok = Command::new(python)
        .arg(repo_root().join("tests/reference/gym_trace.py"))
        .args([
            "--env",
            env,
            "--seeds",
            "3",
            "--steps",
            &steps.to_string(),
            "--out",
        ])
        .arg(&trace_path)
        .status()
        .unwrap()
        .success();
    assert!(ok, "gym_trace.py failed");
    let trace: Value =
        serde_json::from_str(&std::fs::read_to_string(&trace_path).unwrap()).unwrap();
    let trace = &trace[0];
    let (actions, init) = (
        scratch(&format!("cli_actions_{env}.json")),
        scratch(&format!("cli_init_{env}.json")),
    );
    std::fs::write(&actions, trace["actions"].to_string()).unwrap();
    std::fs::write(&init, trace["init_state"].to_string()).unwrap();
    let text = stdout(&rac(&[
        "envs",
        "rollout",
        "--env",
        env,
        "--seed",
        "3",
        "--actions",
        actions.to_str().unwrap(),
        "--init-state",
        init.to_str().unwrap(),
    ]));
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let want = trace["steps"].as_array().unwrap();
    assert_eq!(lines.len(), want.len());
    for (t, (got, want)) in lines.iter().zip(want).enumerate() {
        assert_eq!(got["obs"], want["obs"], "{env} step {t}: obs");
        assert_eq!(got["reward"], want["reward"], "{env} step {t}: reward");
        assert_eq!(
            got["terminated"], want["terminated"],
            "{env} step {t}: terminated"
        );
        assert_eq!(got["truncated"], false);
    }
}

#[test]
fn rollout_matches_gymnasium_on_cartpole() {
    rollout_matches_gymnasium("CartPole-v1", 100);
}

#[cfg(feature = "mujoco")]
#[test]
fn rollout_matches_gymnasium_on_hopper() {
    rollout_matches_gymnasium("Hopper-v5", 200);
}
