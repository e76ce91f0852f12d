//! `--resume` continues the run that was stopped, bit for bit, through the real CLI: a run of N
//! steps straight, and the same run killed with SIGKILL after its checkpoint at N/2 (once it has
//! written rows past it, which the resume must cut) and resumed, give identical `eval.csv` and
//! `metrics.csv` (every byte: every value, no tolerance) and the same TensorBoard scalars. The
//! checkpoint holds the networks, targets, optimizers, lambda, the loop's generator (which also
//! draws every network noise), the replay buffer (`save_buffer = auto`) and the env's episode
//! (replayed on resume).
//!
//! Pendulum (continuous, a learned lambda) and CartPole (discrete, with the host buffer and with
//! its device copy, `--replay device`) run here; Hopper (MuJoCo) is
//! `--ignored` for its time (`cargo test -p rac-train --test resume_bitwise -- --ignored`).

use rac_train::train::logs::event_files::{event_files, scalars, ScalarEvent};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[path = "../../../tests/support/cli.rs"]
mod cli;
use cli::{ok, rac, scratch};

/// The last step of `eval.csv`'s rows (0 if none).
fn last_eval_step(dir: &Path) -> usize {
    std::fs::read_to_string(dir.join("eval.csv"))
        .unwrap_or_default()
        .lines()
        .skip(1)
        .filter_map(|l| l.split(',').next()?.parse().ok())
        .last()
        .unwrap_or(0)
}

/// The step of the checkpoint on disk, if any.
fn checkpoint_step(dir: &Path) -> Option<u64> {
    let text = std::fs::read_to_string(dir.join("checkpoint/state.json")).ok()?;
    serde_json::from_str::<serde_json::Value>(&text).ok()?["step"].as_u64()
}

/// Every scalar of the run's event files, oldest file first, without the wall-clock `perf/`
/// ones.
fn tensorboard(dir: &Path) -> Vec<ScalarEvent> {
    event_files(dir)
        .unwrap()
        .iter()
        .flat_map(|f| scalars(&std::fs::read(f).unwrap()))
        .filter(|e| !e.tag.starts_with("perf/"))
        .collect()
}

/// Runs `args` for `n` steps straight into one directory, and into another killed with SIGKILL
/// after its checkpoint at `n / 2` and resumed; asserts the two give the same files.
fn straight_equals_killed_and_resumed(name: &str, args: &[&str], n: usize) {
    let half = n / 2;
    let (n_s, half_s) = (n.to_string(), half.to_string());
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["--total-steps", &n_s, "--checkpoint-every", &half_s]);
    let (a, b) = (
        scratch(&format!("{name}_straight")),
        scratch(&format!("{name}_killed")),
    );
    let with_dir = |dir: &Path| {
        let mut v: Vec<String> = all.iter().map(|s| s.to_string()).collect();
        v.extend(["--run-dir".into(), dir.to_str().unwrap().into()]);
        v
    };
    let straight = with_dir(&a);
    ok(&rac(&straight
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()));

    let mut child = Command::new(env!("CARGO_BIN_EXE_rac-train"))
        .args(with_dir(&b))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill it once its checkpoint at n/2 is on disk and it has evaluated past it.
    let t0 = Instant::now();
    loop {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run finished before it could be killed: lengthen it"
        );
        assert!(t0.elapsed() < Duration::from_secs(600), "the run is stuck");
        if checkpoint_step(&b) == Some(half as u64) && last_eval_step(&b) > half {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !b.join("finished.json").exists(),
        "the run finished before the kill"
    );
    assert_eq!(checkpoint_step(&b), Some(half as u64));
    ok(&rac(&["--resume", b.to_str().unwrap()]));

    for file in ["eval.csv", "metrics.csv"] {
        let (x, y) = (
            std::fs::read_to_string(a.join(file)).unwrap(),
            std::fs::read_to_string(b.join(file)).unwrap(),
        );
        assert!(x.lines().count() > 5, "{file}: {x}");
        assert!(!x.contains(",perf/"), "{file} holds wall-clock rows");
        assert!(
            x == y,
            "{file} differs:\n--- straight\n{x}\n--- resumed\n{y}"
        );
    }
    let (x, y) = (tensorboard(&a), tensorboard(&b));
    assert!(x.len() > 5);
    assert_eq!(x, y, "the TensorBoard scalars differ");
}

#[test]
fn pendulum_with_a_learned_lambda_resumes_bit_for_bit() {
    straight_equals_killed_and_resumed(
        "bitwise_pendulum",
        &[
            "--env",
            "Pendulum",
            "--reg",
            "tsallis",
            "--lambda",
            "auto",
            "--learning-starts",
            "300",
            "--batch-size",
            "64",
            "--hidden",
            "64,64",
            "--eval-every",
            "250",
            "--eval-episodes",
            "1",
            "--seed",
            "3",
        ],
        3000,
    );
}

#[test]
fn cartpole_with_the_device_replay_resumes_bit_for_bit() {
    // The device copy of the buffer starts empty on resume and copies the loaded rows whole.
    straight_equals_killed_and_resumed(
        "bitwise_cartpole_device_replay",
        &[
            "--env",
            "CartPole",
            "--reg",
            "tsallis",
            "--lambda",
            "0.1",
            "--replay",
            "device",
            "--learning-starts",
            "300",
            "--batch-size",
            "64",
            "--hidden",
            "32,32",
            "--eval-every",
            "250",
            "--eval-episodes",
            "2",
            "--seed",
            "6",
        ],
        2000,
    );
}

#[test]
fn cartpole_resumes_bit_for_bit() {
    straight_equals_killed_and_resumed(
        "bitwise_cartpole",
        &[
            "--env",
            "CartPole",
            "--reg",
            "shannon",
            "--lambda",
            "0.1",
            "--learning-starts",
            "300",
            "--batch-size",
            "64",
            "--hidden",
            "64,64",
            "--eval-every",
            "250",
            "--eval-episodes",
            "2",
            "--seed",
            "5",
        ],
        4000,
    );
}

#[test]
#[ignore = "MuJoCo Hopper, ~2 min: cargo test -p rac-train --test resume_bitwise -- --ignored"]
fn hopper_resumes_bit_for_bit() {
    straight_equals_killed_and_resumed(
        "bitwise_hopper",
        &[
            "--env",
            "Hopper",
            "--learning-starts",
            "1000",
            "--eval-every",
            "500",
            "--eval-episodes",
            "2",
            "--seed",
            "1",
        ],
        6000,
    );
}
