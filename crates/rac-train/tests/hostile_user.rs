//! A run directory survives a hostile user, through the real CLI, real processes, signals and
//! files (the attacks beside `run_safety.rs`): closed and full output streams, SIGKILL right
//! after a checkpoint, a stop after the last evaluation, locks of other pid namespaces and of
//! unrelated processes, networks too large to allocate, corrupt and edited checkpoints, run
//! files that are not files, duplicate runs in `plot`, and the smaller holes.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[path = "../../../tests/support/cli.rs"]
mod cli;
use cli::{assert_one_line_error, ok, rac, read, scratch, wait_for};

const BIN: &str = env!("CARGO_BIN_EXE_rac-train");

/// Tiny Pendulum runs (the shorthand `A`).
fn pendulum<'a>(dir: &'a str, steps: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![
        "--env",
        "Pendulum",
        "--learning-starts",
        "500",
        "--eval-episodes",
        "2",
        "--hidden",
        "32,32",
        "--batch-size",
        "32",
        "--total-steps",
        steps,
        "--run-dir",
        dir,
    ];
    v.extend(extra);
    v
}

fn finished_step(dir: &Path) -> Option<u64> {
    let v: serde_json::Value = serde_json::from_str(&read(&dir.join("finished.json"))).ok()?;
    v["step"].as_u64()
}

#[test]
fn closed_and_full_output_streams_never_kill_a_command() {
    // Training whose stderr reader goes away after two lines keeps training to the end.
    let dir = scratch("hostile_pipe");
    let d = dir.to_str().unwrap();
    let mut child = Command::new(BIN)
        .args(pendulum(d, "3000", &["--eval-every", "500"]))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    lines.next();
    lines.next();
    drop(lines);
    let status = child.wait().unwrap();
    assert!(status.success(), "{status}");
    assert_eq!(finished_step(&dir), Some(3000));
    // Its stderr on a full disk: the same.
    let dir = scratch("hostile_full_stderr");
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let status = Command::new(BIN)
        .args(pendulum(
            dir.to_str().unwrap(),
            "1500",
            &["--eval-every", "500"],
        ))
        .stdout(Stdio::null())
        .stderr(full)
        .status()
        .unwrap();
    assert!(status.success(), "{status}");
    assert_eq!(finished_step(&dir), Some(1500));
    // A listing read by `head -1`: exit 0, nothing on stderr.
    for args in [
        vec!["envs"],
        vec![
            "tabular", "greedy", "--reg", "tsallis", "--lambda", "0.1", "--q", "1,0",
        ],
    ] {
        let mut child = Command::new(BIN)
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success() && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
    // A result that cannot be written: a one-line error, exit 2.
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = Command::new(BIN)
        .args([
            "eval",
            "--checkpoint",
            dir.to_str().unwrap(),
            "--episodes",
            "1",
        ])
        .stdout(full)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("cannot write to standard output") && !err.contains("panicked"),
        "{err}"
    );
}

#[test]
fn sigkill_right_after_a_checkpoint_off_an_evaluation_step_resumes_byte_equal() {
    let extra = ["--eval-every", "500", "--checkpoint-every", "1700"];
    let whole = scratch("hostile_kill_whole");
    ok(&rac(&pendulum(whole.to_str().unwrap(), "3000", &extra)));
    let dir = scratch("hostile_kill");
    let d = dir.to_str().unwrap();
    let mut child = Command::new(BIN)
        .args(pendulum(d, "3000", &extra))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    wait_for("the checkpoint at step 1700", 120, || {
        read(&dir.join("checkpoint/state.json")).contains("\"step\": 1700")
    });
    child.kill().unwrap();
    child.wait().unwrap();
    ok(&rac(&["--resume", d]));
    for f in ["eval.csv", "metrics.csv"] {
        assert!(
            read(&dir.join(f)) == read(&whole.join(f)),
            "{f} differs from the run never stopped"
        );
    }
}

#[test]
fn a_run_stopped_after_its_last_evaluation_finishes_on_resume() {
    // The state a SIGTERM after the final evaluation and checkpoint leaves: no finished.json.
    let dir = scratch("hostile_end");
    let d = dir.to_str().unwrap();
    ok(&rac(&pendulum(d, "1000", &["--eval-every", "500"])));
    let eval = read(&dir.join("eval.csv"));
    std::fs::remove_file(dir.join("finished.json")).unwrap();
    ok(&rac(&["--resume", d]));
    assert_eq!(finished_step(&dir), Some(1000));
    assert_eq!(read(&dir.join("eval.csv")), eval, "nothing is run again");
    // Finished now: resuming without more steps is refused, with more it continues.
    assert_one_line_error(
        &["--resume", d],
        "pass a --total-steps larger than its 1000",
    );
    // A run finished by stop_return: the same refusal (it ended before its total_steps).
    let dir = scratch("hostile_stop_return");
    let d = dir.to_str().unwrap();
    ok(&rac(&pendulum(
        d,
        "2000",
        &["--eval-every", "500", "--stop-return", "-100000"],
    )));
    assert_eq!(finished_step(&dir), Some(500));
    let before = read(&dir.join("finished.json"));
    assert_one_line_error(&["--resume", d], "is finished");
    assert_eq!(read(&dir.join("finished.json")), before);
}

/// A long run in a new pid namespace (`unshare --pid --fork --mount-proc --kill-child`: the
/// namespace ends with `unshare`), holding `dir`.
fn run_in_another_namespace(dir: &str) -> std::process::Child {
    Command::new("unshare")
        .args(["--pid", "--fork", "--mount-proc", "--kill-child", BIN])
        .args(pendulum(dir, "1000000", &["--eval-every", "100000"]))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("unshare (util-linux) runs; the test needs root for a new pid namespace")
}

#[test]
fn a_holder_in_another_pid_namespace_is_not_taken_for_dead() {
    let dir = scratch("hostile_ns");
    let d = dir.to_str().unwrap();
    let mut child = run_in_another_namespace(d);
    wait_for("the run's lock", 60, || {
        dir.join("rac.lock").exists() && dir.join("config.json").exists()
    });
    let lock = read(&dir.join("rac.lock"));
    // Its pid (1 or 2 inside its namespace) is some other process out here.
    assert!(
        lock.contains("\"pid\":1") || lock.contains("\"pid\":2"),
        "{lock}"
    );
    assert_one_line_error(
        &pendulum(d, "1000", &["--overwrite"]),
        "cannot be told whether it still runs",
    );
    assert_one_line_error(&["--resume", d], "remove");
    assert_eq!(read(&dir.join("rac.lock")), lock, "the lock is untouched");
    // A SIGKILL to the holder leaves its lock; its namespace is gone, but from here that
    // cannot be seen either: the message says how to clear it, and a cleared lock works.
    let _ = child.kill();
    let _ = child.wait();
    wait_for("the namespace's end", 30, || {
        std::fs::read_dir("/proc")
            .unwrap()
            .flatten()
            .all(|e| !read(&e.path().join("cmdline")).contains(d))
    });
    assert_one_line_error(&["--resume", d, "--total-steps", "1000"], "by hand");
    std::fs::remove_file(dir.join("rac.lock")).unwrap();
}

#[test]
fn a_lock_naming_an_unrelated_live_process_says_how_to_clear_it_or_is_taken_over() {
    let dir = scratch("hostile_lock_pid1");
    let d = dir.to_str().unwrap();
    ok(&rac(&pendulum(d, "1000", &["--eval-every", "500"])));
    // The older bare-pid format with a live pid (init): refused with the way out.
    std::fs::write(dir.join("rac.lock"), "1\n").unwrap();
    assert_one_line_error(&["--resume", d, "--total-steps", "1500"], "remove");
    // This machine's format with pid 1 but another start time: pid reuse, taken over.
    let me: serde_json::Value = {
        let scratch_run = scratch("hostile_lock_probe");
        let mut child = Command::new(BIN)
            .args(pendulum(
                scratch_run.to_str().unwrap(),
                "1000000",
                &["--eval-every", "100000"],
            ))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        wait_for("a lock to read", 60, || {
            read(&scratch_run.join("rac.lock")).contains('}')
        });
        let v = serde_json::from_str(&read(&scratch_run.join("rac.lock"))).unwrap();
        let _ = child.kill();
        let _ = child.wait();
        v
    };
    let mut reused = me.clone();
    reused["pid"] = 1.into();
    reused["start"] = 999_999_999_999u64.into();
    std::fs::write(dir.join("rac.lock"), reused.to_string()).unwrap();
    let out = rac(&["--resume", d, "--total-steps", "1500"]);
    ok(&out);
    assert!(String::from_utf8_lossy(&out.stderr).contains("another process"));
    // A directory in the lock's place: a one-line error naming it.
    std::fs::create_dir(dir.join("rac.lock")).unwrap();
    assert_one_line_error(
        &["--resume", d, "--total-steps", "2000"],
        "rac.lock is not a file",
    );
}

#[test]
fn networks_too_large_to_hold_are_refused_before_anything_is_allocated() {
    let dir = scratch("hostile_hidden");
    let d = dir.to_str().unwrap();
    let t0 = Instant::now();
    assert_one_line_error(
        &[
            "--env",
            "Pendulum",
            "--hidden",
            "1000000000,1000000000",
            "--run-dir",
            d,
        ],
        "use smaller layers",
    );
    assert!(
        t0.elapsed() < Duration::from_secs(20),
        "refused only after {:?}",
        t0.elapsed()
    );
    assert!(!dir.join("rac.lock").exists(), "no lock left behind");
}

/// A finished 1000-step Pendulum run, checkpoint at 1000.
fn finished(name: &str) -> PathBuf {
    let dir = scratch(name);
    ok(&rac(&pendulum(
        dir.to_str().unwrap(),
        "1000",
        &["--eval-every", "500"],
    )));
    dir
}

#[test]
fn a_corrupt_or_edited_checkpoint_is_named_as_such() {
    // One weight's bytes overwritten: the manifest names the file.
    let dir = finished("hostile_corrupt");
    let d = dir.to_str().unwrap();
    let actor = dir.join("checkpoint/actor.bpk");
    let mut bytes = std::fs::read(&actor).unwrap();
    let n = bytes.len();
    bytes[n - 8..n - 4].copy_from_slice(&f32::NAN.to_le_bytes());
    std::fs::write(&actor, &bytes).unwrap();
    assert_one_line_error(
        &["--resume", d, "--total-steps", "2000"],
        "actor.bpk is not what the save wrote",
    );
    assert_one_line_error(&["eval", "--checkpoint", d], "is corrupt");
    // The same NaN with a manifest that agrees (corruption before the hash): the weights
    // themselves are checked.
    let manifest_path = dir.join("checkpoint/manifest.json");
    let mut manifest: serde_json::Value = serde_json::from_str(&read(&manifest_path)).unwrap();
    manifest["actor.bpk"]["fnv1a"] = format!(
        "{:016x}",
        rac_train::train::checkpoint::numerics::fnv1a(&bytes)
    )
    .into();
    std::fs::write(&manifest_path, manifest.to_string()).unwrap();
    assert_one_line_error(
        &["--resume", d, "--total-steps", "2000"],
        "a network weight is not finite",
    );
    // The buffer deleted, the step edited: corrupt, not "the buffer was not saved".
    let dir = finished("hostile_buffer");
    let d = dir.to_str().unwrap();
    std::fs::remove_file(dir.join("checkpoint/buffer.bin")).unwrap();
    assert_one_line_error(
        &["--resume", d, "--total-steps", "2000"],
        "buffer.bin is missing",
    );
    // The manifest itself deleted: a format-2 save always writes one, so it is corrupt, not
    // an old checkpoint to load unchecked.
    let dir = finished("hostile_manifest");
    let d = dir.to_str().unwrap();
    std::fs::remove_file(dir.join("checkpoint/manifest.json")).unwrap();
    assert_one_line_error(
        &["--resume", d, "--total-steps", "2000"],
        "manifest.json is missing",
    );
    assert_one_line_error(&["eval", "--checkpoint", d], "manifest.json is missing");
    let dir = finished("hostile_step");
    let d = dir.to_str().unwrap();
    let state = dir.join("checkpoint/state.json");
    std::fs::write(
        &state,
        read(&state).replace("\"step\": 1000", "\"step\": 0"),
    )
    .unwrap();
    let eval = read(&dir.join("eval.csv"));
    assert_one_line_error(
        &["--resume", d, "--total-steps", "2000"],
        "state.json is not what the save wrote",
    );
    assert_eq!(read(&dir.join("eval.csv")), eval, "the logs are not cut");
    // config.json edited to another regularizer or seed: the checkpoint's record refuses it.
    for (from, to) in [
        ("\"reg\": \"shannon\"", "\"reg\": \"tsallis\""),
        ("\"seed\": 0", "\"seed\": 7"),
    ] {
        let dir = finished("hostile_edit");
        let config = dir.join("config.json");
        std::fs::write(&config, read(&config).replace(from, to)).unwrap();
        assert_one_line_error(
            &["--resume", dir.to_str().unwrap(), "--total-steps", "2000"],
            "was config.json edited",
        );
    }
}

#[test]
fn run_files_that_are_not_files_are_refused_before_anything_is_written() {
    let dir = finished("hostile_not_files");
    let d = dir.to_str().unwrap();
    let (config, eval) = (read(&dir.join("config.json")), read(&dir.join("eval.csv")));
    std::fs::remove_file(dir.join("metrics.csv")).unwrap();
    std::fs::create_dir(dir.join("metrics.csv")).unwrap();
    assert_one_line_error(
        &["--resume", d, "--total-steps", "5000"],
        "metrics.csv is not a regular file",
    );
    assert_eq!(
        read(&dir.join("config.json")),
        config,
        "config.json was rewritten"
    );
    assert_eq!(read(&dir.join("eval.csv")), eval, "eval.csv was cut");
    // eval.csv a link to an endless device: refused at once, not read until memory runs out.
    let dir = finished("hostile_dev_full");
    let d = dir.to_str().unwrap();
    std::fs::remove_file(dir.join("eval.csv")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", dir.join("eval.csv")).unwrap();
    let t0 = Instant::now();
    assert_one_line_error(
        &["--resume", d, "--total-steps", "2000"],
        "eval.csv is not a regular file",
    );
    assert!(t0.elapsed() < Duration::from_secs(20));
    // checkpoint.old as a plain file: named, with what to do.
    let dir = finished("hostile_old_file");
    std::fs::write(dir.join("checkpoint.old"), "x").unwrap();
    assert_one_line_error(
        &["--resume", dir.to_str().unwrap(), "--total-steps", "2000"],
        "checkpoint.old is not a checkpoint directory",
    );
}

#[test]
fn plot_refuses_two_runs_of_one_seed() {
    let root = scratch("hostile_plot_dupes");
    let a = root.join("a");
    ok(&rac(&pendulum(
        a.to_str().unwrap(),
        "1000",
        &["--eval-every", "500"],
    )));
    for copy in ["b", "c"] {
        let to = root.join(copy);
        std::fs::create_dir_all(&to).unwrap();
        for f in ["config.json", "eval.csv"] {
            std::fs::copy(a.join(f), to.join(f)).unwrap();
        }
    }
    assert_one_line_error(&["plot", root.to_str().unwrap()], "has two runs of seed 0");
}

#[test]
fn the_smaller_holes_are_closed() {
    let dir = scratch("hostile_small");
    let d = dir.to_str().unwrap();
    assert_one_line_error(
        &pendulum(d, "1000", &["--stop-return", "nan"]),
        "stop_return must be a number",
    );
    let dir = finished("hostile_set_run_dir");
    assert_one_line_error(
        &[
            "--resume",
            dir.to_str().unwrap(),
            "--total-steps",
            "2000",
            "--set",
            "run_dir=\"/tmp/elsewhere\"",
        ],
        "run_dir cannot be set",
    );
    assert_one_line_error(
        &[
            "tabular",
            "greedy",
            "--reg",
            "tsallis",
            "--lambda",
            "1e-300",
            "--q",
            "1e308,-1e308",
        ],
        "is not a finite number",
    );
}

#[test]
fn a_sweep_stopped_by_sigterm_exits_3_and_resumes() {
    let dir = scratch("hostile_sweep");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("sweep.toml");
    std::fs::write(
        &file,
        format!(
            "out = \"{}\"\n[run]\nenv = \"Pendulum\"\ntotal_steps = 200000\nlearning_starts = 500\n\
             hidden = [32, 32]\nbatch_size = 32\neval_every = 100000\neval_episodes = 1\n\
             [grid]\nseed = [0, 1]\n",
            dir.join("out").display()
        ),
    )
    .unwrap();
    let child = Command::new(BIN)
        .args(["sweep", "--config", file.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let first = dir.join("out/Pendulum/shannon-l0.2-s0");
    wait_for("the first run to train", 60, || {
        first.join("numerics.json").exists()
    });
    std::thread::sleep(Duration::from_millis(2000));
    let (code, err) = cli::terminate(child);
    assert_eq!(code, Some(3), "{err}");
    assert!(err.contains("run the same command again"), "{err}");
    assert!(
        first.join("checkpoint/state.json").exists(),
        "the running run saved a checkpoint"
    );
}
