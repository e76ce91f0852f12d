//! Populations through the real CLI: `rac-train --lambda A,B --seeds S..E` trains one member per
//! lambda and seed in one process, each an ordinary run directory whose files are byte for byte
//! those of the same run alone (so members running side by side do not touch each other, and a
//! population of one is a single run); SIGTERM stops every member with a checkpoint and exit 3,
//! and the same command again resumes them, bit for bit; `sweep --population K` runs a sweep's
//! points the same way; bad input is a one-line error.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[path = "../../../tests/support/cli.rs"]
mod cli;
use cli::{assert_one_line_error, ok, rac, scratch, terminate, write_sweep};

/// A short Pendulum run's settings.
const RUN: &[&str] = &[
    "--env",
    "Pendulum",
    "--reg",
    "tsallis",
    "--learning-starts",
    "200",
    "--batch-size",
    "32",
    "--hidden",
    "32,32",
    "--eval-every",
    "500",
    "--eval-episodes",
    "1",
];

const MEMBERS: [(&str, u64); 4] = [("0.1", 0), ("auto", 0), ("0.1", 1), ("auto", 1)];

fn member(root: &Path, lambda: &str, seed: u64) -> PathBuf {
    root.join(format!("Pendulum/tsallis-l{lambda}-s{seed}"))
}

fn population(root: &Path, steps: &str) -> Vec<String> {
    let mut args: Vec<String> = RUN.iter().map(|s| s.to_string()).collect();
    args.extend(
        [
            "--lambda",
            "0.1,auto",
            "--seeds",
            "0..2",
            "--jobs",
            "2",
            "--total-steps",
            steps,
            "--run-dir",
            root.to_str().unwrap(),
        ]
        .map(String::from),
    );
    args
}

fn same_files(a: &Path, b: &Path) {
    for file in ["eval.csv", "metrics.csv"] {
        let (x, y) = (
            std::fs::read(a.join(file)).unwrap(),
            std::fs::read(b.join(file)).unwrap(),
        );
        assert!(x == y, "{file}: {} and {} differ", a.display(), b.display());
    }
}

#[test]
fn every_member_is_byte_for_byte_the_run_alone() {
    let root = scratch("population_members");
    let args = population(&root, "1000");
    let out = rac(&args.iter().map(String::as_str).collect::<Vec<_>>());
    ok(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    for (lambda, seed) in MEMBERS {
        let dir = member(&root, lambda, seed);
        assert!(
            err.contains(&format!("member {}: final eval return", dir.display())),
            "{err}"
        );
        let alone = scratch(&format!("population_alone_{lambda}_{seed}"));
        let mut single: Vec<&str> = RUN.to_vec();
        let seed_s = seed.to_string();
        single.extend([
            "--lambda",
            lambda,
            "--seed",
            &seed_s,
            "--total-steps",
            "1000",
            "--run-dir",
            alone.to_str().unwrap(),
        ]);
        ok(&rac(&single));
        same_files(&dir, &alone);
        let config = std::fs::read_to_string(dir.join("config.json")).unwrap();
        assert!(config.contains(&format!("\"seed\": {seed}")), "{config}");
    }
}

#[test]
fn sigterm_stops_every_member_and_the_same_command_resumes_them_bit_for_bit() {
    let (straight, stopped) = (
        scratch("population_straight"),
        scratch("population_stopped"),
    );
    let steps = "6000";
    ok(&rac(&population(&straight, steps)
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()));
    let args = population(&stopped, steps);
    let child = Command::new(env!("CARGO_BIN_EXE_rac-train"))
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Stop it once the first members train (their first evaluation is written).
    let t0 = Instant::now();
    while !member(&stopped, "0.1", 0).join("eval.csv").exists()
        || std::fs::read_to_string(member(&stopped, "0.1", 0).join("eval.csv"))
            .unwrap()
            .lines()
            .count()
            < 3
    {
        assert!(t0.elapsed() < Duration::from_secs(300), "no member started");
        std::thread::sleep(Duration::from_millis(20));
    }
    let (code, err) = terminate(child);
    assert_eq!(code, Some(3), "{err}");
    assert!(
        err.lines()
            .last()
            .is_some_and(|l| l.contains("run the same command again")),
        "the last line says how to resume a population: {err}"
    );
    assert!(
        !member(&stopped, "0.1", 0).join("finished.json").exists(),
        "the running member was not stopped: lengthen the run\n{err}"
    );
    // The same command again: finished members skipped, the others resumed or started.
    let out = rac(&args.iter().map(String::as_str).collect::<Vec<_>>());
    ok(&out);
    for (lambda, seed) in MEMBERS {
        same_files(
            &member(&stopped, lambda, seed),
            &member(&straight, lambda, seed),
        );
    }
}

#[test]
fn sweep_population_trains_the_points_in_one_process() {
    let root = scratch("population_sweep");
    let file = write_sweep(
        &root,
        &[
            "env = \"Pendulum\"",
            "total_steps = 400",
            "learning_starts = 200",
            "batch_size = 32",
            "hidden = [16, 16]",
            "eval_every = 200",
            "eval_episodes = 1",
        ],
        &["reg = [\"shannon\", \"tsallis\"]", "seed = [0]"],
    );
    let out = rac(&[
        "sweep",
        "--config",
        file.to_str().unwrap(),
        "--population",
        "2",
    ]);
    ok(&out);
    for reg in ["shannon", "tsallis"] {
        let finished = std::fs::read_to_string(
            root.join(format!("runs/Pendulum/{reg}-l0.2-s0/finished.json")),
        )
        .unwrap();
        assert!(finished.contains("\"step\":400"), "{finished}");
    }
}

#[test]
fn bad_population_input_is_a_one_line_error() {
    let dir = scratch("population_bad");
    let d = dir.to_str().unwrap();
    let mut args: Vec<&str> = RUN.to_vec();
    args.extend(["--seeds", "3..3", "--run-dir", d]);
    assert_one_line_error(&args, "is empty");
    let mut args: Vec<&str> = RUN.to_vec();
    args.extend(["--seeds", "three", "--run-dir", d]);
    assert_one_line_error(&args, "want START..END");
    let mut args: Vec<&str> = RUN.to_vec();
    args.extend(["--lambda", "0.1,-1", "--seeds", "0..1", "--run-dir", d]);
    assert_one_line_error(&args, "lambda");
    let mut args: Vec<&str> = RUN.to_vec();
    args.extend(["--lambda", "0.1,0.1", "--seeds", "0..2", "--run-dir", d]);
    assert_one_line_error(&args, "would both write");
    let mut args: Vec<&str> = RUN.to_vec();
    args.extend(["--lambda", "0.01,,0.1", "--seeds", "0..2", "--run-dir", d]);
    assert_one_line_error(&args, "lambda");
    let mut args: Vec<&str> = RUN.to_vec();
    args.extend(["--seeds", "0..2", "--jobs", "0", "--run-dir", d]);
    assert_one_line_error(&args, "at least 1");
    let mut args: Vec<&str> = RUN.to_vec();
    args.extend(["--seeds", "0..2", "--seed", "5", "--run-dir", d]);
    assert_one_line_error(&args, "cannot be used with");
    assert!(!dir.exists(), "a refused population creates nothing");
}

#[test]
fn members_trained_at_once_are_checked_against_the_memory_before_any_allocates() {
    let info = std::fs::read_to_string("/proc/meminfo").unwrap();
    let kb: usize = info
        .lines()
        .find(|l| l.starts_with("MemAvailable:"))
        .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        .unwrap();
    // Each member's buffer is half the available memory (Pendulum: 36 bytes a transition), so
    // one fits and two at once do not.
    let per_member = (kb * 1024 / 2 / 36).to_string();
    let dir = scratch("population_memory");
    let mut args: Vec<&str> = RUN.to_vec();
    args.extend([
        "--buffer-size",
        &per_member,
        "--total-steps",
        &per_member,
        "--seeds",
        "0..2",
        "--jobs",
        "2",
        "--run-dir",
        dir.to_str().unwrap(),
    ]);
    assert_one_line_error(&args, "the 2 members trained at once need");
    assert!(!dir.exists(), "nothing is written");
}
