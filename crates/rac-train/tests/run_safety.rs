//! A run directory survives mistakes and signals, through the real CLI: a fresh run never
//! clobbers another (`--overwrite` replaces it), `--resume` refuses to change what defines a run
//! and refuses a finished run with nothing written, SIGTERM, SIGINT and SIGUSR1 stop a run with
//! a checkpoint and exit status 3 (and `--resume` continues it), and one process at a time holds a directory
//! (`rac.lock`, a stale one taken over).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[path = "../../../tests/support/cli.rs"]
mod cli;
use cli::{assert_one_line_error, ok, rac, scratch, send, terminate};

/// Every file under `dir` with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.insert(p.clone(), std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

/// A short CartPole run's flags (300 steps, a checkpoint at 150 and at the end).
fn cartpole<'a>(dir: &'a str, steps: &'a str) -> Vec<&'a str> {
    vec![
        "--env",
        "CartPole",
        "--total-steps",
        steps,
        "--learning-starts",
        "100",
        "--batch-size",
        "32",
        "--hidden",
        "8,8",
        "--eval-every",
        "150",
        "--eval-episodes",
        "1",
        "--checkpoint-every",
        "150",
        "--run-dir",
        dir,
    ]
}

/// A finished 300-step CartPole run in a fresh scratch directory `name`.
fn finished_cartpole(name: &str) -> PathBuf {
    let dir = scratch(name);
    ok(&rac(&cartpole(dir.to_str().unwrap(), "300")));
    dir
}

#[test]
fn a_fresh_run_never_clobbers_a_run_and_overwrite_replaces_it() {
    let dir = finished_cartpole("safety_fresh");
    let d = dir.to_str().unwrap();
    let before = snapshot(&dir);
    assert_one_line_error(&cartpole(d, "300"), "already holds a run");
    assert_one_line_error(&cartpole(d, "300"), "--resume");
    assert_eq!(
        snapshot(&dir),
        before,
        "a refused run touched the directory"
    );
    let mut again = cartpole(d, "300");
    again.push("--overwrite");
    ok(&rac(&again));
    assert!(!dir.join("rac.lock").exists(), "the lock is released");
}

#[test]
fn resume_refuses_to_change_what_defines_the_run_and_touches_nothing() {
    let dir = finished_cartpole("safety_resume");
    let d = dir.to_str().unwrap();
    let before = snapshot(&dir);
    assert_one_line_error(
        &[
            "--resume",
            d,
            "--env",
            "MountainCarContinuous",
            "--total-steps",
            "600",
        ],
        "env: the run has \"CartPole\", given \"MountainCarContinuous\"",
    );
    assert_one_line_error(
        &[
            "--resume",
            d,
            "--hidden",
            "16,16",
            "--seed",
            "3",
            "--total-steps",
            "600",
        ],
        "seed: the run has 0, given 3",
    );
    // A finished run with no more steps: refused before finished.json is touched.
    assert_one_line_error(&["--resume", d], "pass a --total-steps larger than");
    assert_eq!(
        snapshot(&dir),
        before,
        "a refused resume touched the directory"
    );
    // What may change, changes.
    ok(&rac(&[
        "--resume",
        d,
        "--total-steps",
        "450",
        "--eval-every",
        "75",
    ]));
    let finished = std::fs::read_to_string(dir.join("finished.json")).unwrap();
    assert!(finished.contains("\"step\":450"), "{finished}");
}

/// `rac-train ARGS` started in the background, its stderr piped.
fn spawn(args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_rac-train"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// A long Pendulum run into `d`, stopped by `signal` (sent twice, the second during the save)
/// once it trains: a checkpoint, exit status 3, the lock released, and `--resume` continues it
/// to the end.
fn a_signal_stops_the_run_resumably(signal: &str, name: &str) {
    let dir = scratch(name);
    let d = dir.to_str().unwrap();
    let child = spawn(&[
        "--env",
        "Pendulum",
        "--total-steps",
        "1000000",
        "--learning-starts",
        "100",
        "--batch-size",
        "32",
        "--hidden",
        "16,16",
        "--eval-every",
        "1000000",
        "--run-dir",
        d,
    ]);
    // Wait until it trains (its config.json is written once every check has passed).
    let t0 = Instant::now();
    while !dir.join("config.json").exists() {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "the run did not start"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    std::thread::sleep(Duration::from_secs(2));
    // A second process into the same directory is kept out by the lock.
    assert_one_line_error(&cartpole(d, "300"), "another rac-train (pid");
    send(signal, &child);
    // A second signal while the checkpoint is being written only asks again.
    std::thread::sleep(Duration::from_millis(20));
    let _ = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status();
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{signal}: {err}");
    assert!(
        err.contains("interrupted at step") && err.contains("--resume"),
        "{err}"
    );
    let state: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("checkpoint/state.json")).unwrap())
            .unwrap();
    let step = state["step"].as_u64().unwrap();
    assert!(step > 0, "{state}");
    assert_eq!(state["identity"]["env_id"], "Pendulum-v1");
    assert!(
        !dir.join("finished.json").exists(),
        "an interrupted run is not finished"
    );
    assert!(!dir.join("rac.lock").exists(), "the lock is released");
    let more = (step + 50).to_string();
    ok(&rac(&["--resume", d, "--total-steps", &more]));
    let finished = std::fs::read_to_string(dir.join("finished.json")).unwrap();
    assert!(finished.contains(&format!("\"step\":{more}")), "{finished}");
}

#[test]
fn sigterm_saves_a_checkpoint_exits_3_and_the_run_resumes() {
    a_signal_stops_the_run_resumably("-TERM", "safety_sigterm");
}

#[test]
fn ctrl_c_saves_a_checkpoint_exits_3_and_the_run_resumes() {
    a_signal_stops_the_run_resumably("-INT", "safety_sigint");
}

#[test]
fn sigusr1_saves_a_checkpoint_exits_3_and_the_run_resumes() {
    // Slurm's warning signal (`--signal=B:USR1@120`).
    a_signal_stops_the_run_resumably("-USR1", "safety_sigusr1");
}

/// A Pendulum run into `d` of `total` steps, learning from step 100, whose evaluations (every
/// 100 steps) of 300 greedy episodes take most of its time (about 2 s each here).
fn long_evaluations<'a>(d: &'a str, total: &'a str) -> Vec<&'a str> {
    vec![
        "--env",
        "Pendulum",
        "--reg",
        "tsallis",
        "--total-steps",
        total,
        "--learning-starts",
        "100",
        "--batch-size",
        "32",
        "--hidden",
        "32,32",
        "--eval-every",
        "100",
        "--eval-episodes",
        "300",
        "--run-dir",
        d,
    ]
}

/// A [`long_evaluations`] run stopped by SIGTERM in its first evaluation (step 100): the
/// evaluation cut short, its row not written, the checkpoint at step 100 asking for it. The
/// signal is sent a while after the run starts (steps 1-100 are random actions, milliseconds);
/// one that lands before the evaluation is tried again, later.
fn stopped_in_the_first_evaluation(name: &str, total: &str) -> PathBuf {
    let cut = (0..5).find_map(|attempt| {
        let dir = scratch(&format!("{name}_{attempt}"));
        let child = spawn(&long_evaluations(dir.to_str().unwrap(), total));
        let t0 = Instant::now();
        while !dir.join("config.json").exists() {
            assert!(t0.elapsed() < Duration::from_secs(120), "no start");
            std::thread::sleep(Duration::from_millis(10));
        }
        std::thread::sleep(Duration::from_millis(150 * (attempt + 1)));
        let (code, err) = terminate(child);
        assert_eq!(code, Some(3), "{err}");
        err.contains("step 100: the evaluation was cut short by the signal")
            .then_some(dir)
    });
    let dir = cut.expect("no signal of 5 landed in the evaluation of step 100");
    let state: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("checkpoint/state.json")).unwrap())
            .unwrap();
    assert_eq!(state["step"], 100, "{state}");
    assert_eq!(state["eval_due"], true, "{state}");
    assert_eq!(steps(&dir.join("eval.csv")), Vec::<usize>::new());
    dir
}

/// `--resume DIR` succeeds and says it does the evaluation of step 100 again.
fn resume_redoes_the_evaluation(dir: &Path) {
    let out = rac(&["--resume", dir.to_str().unwrap()]);
    ok(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("step 100: the evaluation cut short by the stop, again"),
        "{err}"
    );
    // Its line says it was redone rather than quoting a speed over no steps.
    let line = err
        .lines()
        .find(|l| l.starts_with("step      100: eval return"));
    assert!(
        line.is_some_and(|l| l.contains("(redone after the stop, ") && !l.contains("steps/s")),
        "{err}"
    );
}

/// A signal that lands in an evaluation cuts it short; the checkpoint asks for it
/// (`eval_due`), and the resumed run does it before its first step, so the stopped and resumed
/// run writes the rows of the run never stopped, byte for byte. Where the cut evaluation is the
/// last step's, the resume does it and finishes the run.
#[test]
fn an_evaluation_cut_short_by_a_signal_is_done_again_on_resume() {
    let straight = scratch("safety_eval_straight");
    ok(&rac(&long_evaluations(straight.to_str().unwrap(), "200")));
    let dir = stopped_in_the_first_evaluation("safety_eval_cut", "200");
    resume_redoes_the_evaluation(&dir);
    for file in ["eval.csv", "metrics.csv"] {
        assert!(
            std::fs::read(dir.join(file)).unwrap() == std::fs::read(straight.join(file)).unwrap(),
            "{file} of the stopped run differs from the run never stopped"
        );
    }

    let last = stopped_in_the_first_evaluation("safety_eval_cut_last", "100");
    assert!(!last.join("finished.json").exists());
    resume_redoes_the_evaluation(&last);
    assert_eq!(steps(&last.join("eval.csv")), vec![100]);
    let finished = std::fs::read_to_string(last.join("finished.json")).unwrap();
    assert!(finished.contains("\"step\":100"), "{finished}");
}

#[test]
fn a_lock_left_by_a_dead_process_is_taken_over() {
    let dir = scratch("safety_stale_lock");
    std::fs::create_dir_all(&dir).unwrap();
    // No process has pid 4194304 (above Linux's pid_max limit).
    std::fs::write(dir.join("rac.lock"), "4194304\n").unwrap();
    let out = rac(&cartpole(dir.to_str().unwrap(), "300"));
    ok(&out);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("taking it over"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!dir.join("rac.lock").exists());
}

/// The steps of a CSV's rows (first field).
fn steps(path: &Path) -> Vec<usize> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect()
}

#[test]
fn a_killed_run_resumes_from_its_checkpoint_without_repeating_rows() {
    let dir = scratch("safety_sigkill");
    let d = dir.to_str().unwrap();
    let mut child = spawn(&[
        "--env",
        "CartPole",
        "--total-steps",
        "1000000",
        "--learning-starts",
        "100",
        "--batch-size",
        "32",
        "--hidden",
        "8,8",
        "--eval-every",
        "100",
        "--eval-episodes",
        "1",
        "--checkpoint-every",
        "300",
        "--run-dir",
        d,
    ]);
    // Kill it (no chance to save) once it has evaluated past its first checkpoint.
    let t0 = Instant::now();
    loop {
        assert!(
            t0.elapsed() < Duration::from_secs(240),
            "the run did not get past step 300"
        );
        let evals = std::fs::read_to_string(dir.join("eval.csv")).unwrap_or_default();
        if dir.join("checkpoint/state.json").exists() && evals.lines().count() > 4 {
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        dir.join("rac.lock").exists(),
        "SIGKILL leaves the lock behind"
    );
    let state: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("checkpoint/state.json")).unwrap())
            .unwrap();
    let saved = state["step"].as_u64().unwrap() as usize;
    let to = (saved + 200).to_string();
    let out = rac(&["--resume", d, "--total-steps", &to]);
    ok(&out);
    assert!(String::from_utf8_lossy(&out.stderr).contains("taking it over"));
    let evals = steps(&dir.join("eval.csv"));
    assert!(
        evals.windows(2).all(|w| w[0] < w[1]),
        "repeated eval rows: {evals:?}"
    );
    assert_eq!(evals.last(), Some(&(saved + 200)));
    let metrics = steps(&dir.join("metrics.csv"));
    let first_after = metrics.iter().position(|&s| s > saved).unwrap();
    assert!(
        metrics[first_after..].iter().all(|&s| s > saved)
            && metrics[..first_after].iter().all(|&s| s <= saved),
        "metrics.csv repeats the steps after the checkpoint"
    );
}

#[test]
fn settings_out_of_range_are_one_line_errors() {
    for (flag, value, needle) in [
        ("--gamma", "1.5", "gamma must be in [0, 1]"),
        ("--lr", "0", "lr must be a finite number > 0"),
        (
            "--hidden",
            "0,64",
            "hidden must be one or more layer sizes >= 1",
        ),
        (
            "--target-kappa",
            "0",
            "target_kappa must be a finite number > 0",
        ),
        ("--buffer-size", "0", "buffer_size must be at least 1"),
        ("--eval-batch", "0", "eval_batch must be at least 1"),
        ("--sync-every", "0", "sync_every must be at least 1"),
        // Updates wait for min(batch_size 256, learning_starts 5000) = 256 transitions.
        ("--buffer-size", "50", "no update would ever run"),
        // f32's largest is about 3.4e38: 1e40 would enter the networks as infinity.
        (
            "--lambda",
            "1e40",
            "--lambda 1e40 does not fit the networks' f32 numbers",
        ),
    ] {
        assert_one_line_error(&["--env", "CartPole", flag, value], needle);
    }
    assert_one_line_error(
        &[
            "--env",
            "CartPole",
            "--lambda",
            "auto",
            "--lambda-init",
            "1e39",
        ],
        "--lambda-init 1e39 does not fit the networks' f32 numbers",
    );
    assert_one_line_error(
        &["eval", "--checkpoint", "/nonexistent", "--eval-batch", "0"],
        "--eval-batch must be at least 1",
    );
    // The largest seed is valid: the evaluation seeds (seed + 1000000 + k) wrap around.
    let dir = scratch("safety_max_seed");
    let mut args = cartpole(dir.to_str().unwrap(), "300");
    args.extend(["--seed", "18446744073709551615"]);
    ok(&rac(&args));
}

#[test]
fn plot_follows_symlinked_runs_but_not_symlink_loops() {
    let root = scratch("safety_plot_loop");
    let run = root.join("study/CartPole/run-s0");
    let d = run.to_str().unwrap();
    ok(&rac(&cartpole(d, "300")));
    // A loop: study/CartPole/again -> study.
    std::os::unix::fs::symlink(root.join("study"), root.join("study/CartPole/again")).unwrap();
    let out = rac(&["plot", root.join("study").to_str().unwrap()]);
    ok(&out);
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("(1 runs)")
            || String::from_utf8_lossy(&out.stderr).contains("(1 runs)"),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn an_interrupted_checkpoint_save_is_recovered_and_a_corrupt_file_is_named() {
    let dir = finished_cartpole("safety_recover");
    let d = dir.to_str().unwrap();
    // A crash between the two renames of a save: the old checkpoint aside, a half-written new one.
    std::fs::rename(dir.join("checkpoint"), dir.join("checkpoint.old")).unwrap();
    std::fs::create_dir(dir.join("checkpoint.tmp")).unwrap();
    std::fs::write(dir.join("checkpoint.tmp/state.json"), "{").unwrap();
    let out = rac(&["--resume", d, "--total-steps", "450"]);
    ok(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("recovered the previous checkpoint"), "{err}");
    assert!(err.contains("unfinished checkpoint save"), "{err}");
    assert!(!dir.join("checkpoint.tmp").exists() && !dir.join("checkpoint.old").exists());
    // A corrupt network file: a one-line error that names it.
    let file = std::fs::read_dir(dir.join("checkpoint"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .find(|p| p.extension().is_some_and(|e| e == "bpk"))
        .expect("a network file");
    std::fs::write(&file, b"not a burnpack file").unwrap();
    let name = file.file_name().unwrap().to_str().unwrap().to_string();
    assert_one_line_error(&["--resume", d, "--total-steps", "600"], &name);
}

#[test]
fn the_same_seed_twice_gives_identical_files() {
    let (a, b) = (scratch("safety_same_seed_a"), scratch("safety_same_seed_b"));
    for dir in [&a, &b] {
        let mut args = cartpole(dir.to_str().unwrap(), "600");
        args.extend(["--seed", "7"]);
        ok(&rac(&args));
    }
    for file in ["eval.csv", "metrics.csv"] {
        let (x, y) = (
            std::fs::read_to_string(a.join(file)).unwrap(),
            std::fs::read_to_string(b.join(file)).unwrap(),
        );
        assert!(x.lines().count() > 3, "{file}: {x}");
        assert!(x == y, "{file} differs between two runs of one seed");
    }
    // The wall-clock rows are in perf.csv, not in metrics.csv.
    let perf = std::fs::read_to_string(a.join("perf.csv")).unwrap();
    assert!(perf.contains(",perf/checkpoint_seconds,"), "{perf}");
    assert!(!std::fs::read_to_string(a.join("metrics.csv"))
        .unwrap()
        .contains(",perf/"));
}
