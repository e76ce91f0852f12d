//! A stacked population through the real CLI (`--stacked`, `rac-train`'s `train::session::stacked`):
//! its members, stepped together with one batched update of stacked networks, equal the same
//! members trained by their own learners within float tolerance (the stacked sums round in
//! another order, nothing else differs: every random number is the member's own); each
//! member's checkpoint is cut out of the stack, so a stopped stacked population resumes bit for
//! bit; members resumed at different steps train as one stack per step; its runs carry their
//! own numerics; bad input is a one-line error.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[path = "../../../tests/support/cli.rs"]
mod cli;
use cli::{assert_one_line_error, ok, rac, scratch, terminate, write_sweep};

/// The grid: two regularizers (grouped apart in the stack's `phi`) x two seeds, lambda 0.2.
const MEMBERS: [(&str, u64); 4] = [
    ("shannon", 0),
    ("tsallis", 0),
    ("shannon", 1),
    ("tsallis", 1),
];

/// A sweep file of a short Pendulum grid into `root/runs`, `steps` long: 400 updates (from
/// step 600) with a logged one at step 1000.
fn sweep_file(root: &Path, steps: usize) -> PathBuf {
    let steps = format!("total_steps = {steps}");
    write_sweep(
        root,
        &[
            "env = \"Pendulum\"",
            "lambda = 0.2",
            &steps,
            "learning_starts = 600",
            "batch_size = 32",
            "hidden = [32, 32]",
            "eval_every = 500",
            "eval_episodes = 2",
        ],
        &["reg = [\"shannon\", \"tsallis\"]", "seed = [0, 1]"],
    )
}

fn member(root: &Path, reg: &str, seed: u64) -> PathBuf {
    root.join(format!("runs/Pendulum/{reg}-l0.2-s{seed}"))
}

fn sweep(file: &Path, stacked: bool) -> Vec<String> {
    let mut args = [
        "sweep",
        "--config",
        file.to_str().unwrap(),
        "--population",
        "4",
    ]
    .map(String::from)
    .to_vec();
    if stacked {
        args.push("--stacked".into());
    }
    args
}

fn run(args: &[String]) {
    ok(&rac(&args.iter().map(String::as_str).collect::<Vec<_>>()));
}

/// `file`'s rows after the header, each split at commas.
fn rows(dir: &Path, file: &str) -> Vec<Vec<String>> {
    std::fs::read_to_string(dir.join(file))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

/// `|a - b| <= tol (1 + |b|)`.
fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

#[test]
fn a_stacked_population_equals_its_members_trained_by_their_own_learners() {
    let (st, sep) = (scratch("stacked_equal_st"), scratch("stacked_equal_sep"));
    run(&sweep(&sweep_file(&st, 1000), true));
    run(&sweep(&sweep_file(&sep, 1000), false));
    // Tolerance: 1e-4 relative (`close`) on every number after 400 updates (measured here:
    // at most 2.2e-7). The stacked sums' rounding, the only difference, grows through
    // training (a 256-wide Pendulum run differs by about 5e-3 after 1000 updates); a wrong
    // random stream or a member trained on another's state moves these numbers by far more:
    // the members of two seeds differ beyond the tolerance (asserted below).
    let tol = 1e-4;
    let final_eval = |dir: &Path| rows(dir, "eval.csv")[1][1].parse::<f64>().unwrap();
    for reg in ["shannon", "tsallis"] {
        let (a, b) = (
            final_eval(&member(&sep, reg, 0)),
            final_eval(&member(&sep, reg, 1)),
        );
        assert!(!close(a, b, tol), "{reg}: seeds 0 and 1 end at {a} and {b}");
    }
    let mut worst = 0f64;
    for (reg, seed) in MEMBERS {
        let (a, b) = (member(&st, reg, seed), member(&sep, reg, seed));
        let numerics = std::fs::read_to_string(a.join("numerics.json")).unwrap();
        assert!(numerics.contains("/stacked\""), "{numerics}");
        let own = std::fs::read_to_string(b.join("numerics.json")).unwrap();
        assert!(!own.contains("stacked"), "{own}");
        let eval = (rows(&a, "eval.csv"), rows(&b, "eval.csv"));
        assert_eq!(eval.0.len(), 2, "evaluations at 500 and 1000");
        for (x, y) in eval.0.iter().zip(&eval.1) {
            assert_eq!(x[0], y[0]);
            let (p, q) = (x[1].parse::<f64>().unwrap(), y[1].parse::<f64>().unwrap());
            worst = worst.max((p - q).abs() / (1.0 + q.abs()));
            assert!(
                close(p, q, tol),
                "{reg} s{seed} eval at {}: {p} vs {q}",
                x[0]
            );
        }
        // Every row the stacked run logs is one the separate run logs, with a close value; the
        // separate run also logs the diag/* rows a stacked update does not measure.
        let metrics = (rows(&a, "metrics.csv"), rows(&b, "metrics.csv"));
        let theirs: Vec<&Vec<String>> = metrics
            .1
            .iter()
            .filter(|r| !r[1].starts_with("diag/"))
            .collect();
        assert_eq!(
            metrics.0.len(),
            theirs.len(),
            "{reg} s{seed}: the logged rows differ"
        );
        let mut train = 0;
        for (x, y) in metrics.0.iter().zip(theirs) {
            assert_eq!((&x[0], &x[1]), (&y[0], &y[1]), "{reg} s{seed}");
            let (p, q) = (x[2].parse::<f64>().unwrap(), y[2].parse::<f64>().unwrap());
            worst = worst.max((p - q).abs() / (1.0 + q.abs()));
            assert!(
                close(p, q, tol),
                "{reg} s{seed} {} at {}: {p} vs {q}",
                x[1],
                x[0]
            );
            train += usize::from(x[1].starts_with("train/"));
        }
        assert_eq!(train, 4, "the update of step 1000 logs its four losses");
    }
    println!("largest relative difference {worst:e} (tolerance {tol:e})");
}

#[test]
fn a_stopped_stacked_population_resumes_bit_for_bit_and_only_stacked() {
    let (straight, stopped) = (scratch("stacked_straight"), scratch("stacked_stopped"));
    run(&sweep(&sweep_file(&straight, 4000), true));
    let file = sweep_file(&stopped, 4000);
    let args = sweep(&file, true);
    let child = Command::new(env!("CARGO_BIN_EXE_rac-train"))
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Stop it after its second evaluation (step 1000: the stack has trained 400 updates).
    let first = member(&stopped, "shannon", 0);
    let t0 = Instant::now();
    while std::fs::read_to_string(first.join("eval.csv")).map_or(0, |t| t.lines().count()) < 3 {
        assert!(
            t0.elapsed() < Duration::from_secs(300),
            "the population did not start"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let (code, err) = terminate(child);
    assert_eq!(code, Some(3), "{err}");
    assert!(
        !first.join("finished.json").exists(),
        "the population finished before the stop: lengthen it\n{err}"
    );
    // Its own learner refuses to resume a stacked member: other numerics.
    let dir = first.to_str().unwrap();
    assert_one_line_error(&["--resume", dir], "resume it with --stacked");
    run(&args);
    for (reg, seed) in MEMBERS {
        for f in ["eval.csv", "metrics.csv"] {
            let (a, b) = (member(&stopped, reg, seed), member(&straight, reg, seed));
            let same = std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap();
            assert!(
                same,
                "{reg} s{seed}: {f} of the resumed stack differs from the straight one"
            );
        }
    }
    // A member's checkpoint is an ordinary one: `eval` plays it.
    let out = rac(&["eval", "--checkpoint", dir, "--episodes", "1"]);
    ok(&out);
    assert!(String::from_utf8_lossy(&out.stdout).contains("mean_return"));
}

/// `rac-train` population arguments for Pendulum seeds `seeds`, stacked, `steps` long, in `dir`.
fn seeds_population(dir: &Path, seeds: &str, steps: &str) -> Vec<String> {
    let args = [
        "--env",
        "Pendulum",
        "--lambda",
        "0.2",
        "--learning-starts",
        "200",
        "--batch-size",
        "32",
        "--hidden",
        "32,32",
        "--eval-every",
        "300",
        "--eval-episodes",
        "1",
        "--stacked",
        "--seeds",
        seeds,
        "--total-steps",
        steps,
        "--run-dir",
        dir.to_str().unwrap(),
    ];
    args.map(String::from).to_vec()
}

#[test]
fn members_at_different_steps_train_as_one_stack_per_step() {
    let (mixed, alone) = (scratch("stacked_mixed"), scratch("stacked_alone"));
    // Seed 0 to step 600 first; then seeds 0 and 1 to 1000: seed 0 resumes at 601, seed 1
    // starts at 1, so they cannot step together: two stacks, one after the other.
    run(&seeds_population(&mixed, "0..1", "600"));
    let out = rac(&seeds_population(&mixed, "0..2", "1000")
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>());
    ok(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    for seed in [0, 1] {
        let dir = mixed.join(format!("Pendulum/shannon-l0.2-s{seed}"));
        assert!(
            err.contains(&format!("member {}: final eval return", dir.display())),
            "{err}"
        );
        let finished = std::fs::read_to_string(dir.join("finished.json")).unwrap();
        assert!(finished.contains("\"step\":1000"), "{finished}");
    }
    // Seed 1's stack held seed 1 alone: byte for byte the stack of seed 1 alone.
    run(&seeds_population(&alone, "1..2", "1000"));
    for f in ["eval.csv", "metrics.csv"] {
        let (a, b) = (
            std::fs::read(mixed.join("Pendulum/shannon-l0.2-s1").join(f)).unwrap(),
            std::fs::read(alone.join("Pendulum/shannon-l0.2-s1").join(f)).unwrap(),
        );
        assert!(a == b, "{f} of seed 1 differs from its stack alone");
    }
}

#[test]
fn a_stack_on_the_device_replay_trains_as_on_the_host_replay() {
    let (host, device) = (
        scratch("stacked_replay_host"),
        scratch("stacked_replay_device"),
    );
    run(&seeds_population(&host, "0..2", "700"));
    let mut args = seeds_population(&device, "0..2", "700");
    args.extend(["--replay", "device"].map(String::from));
    run(&args);
    for seed in [0, 1] {
        for f in ["eval.csv", "metrics.csv"] {
            let run = format!("Pendulum/shannon-l0.2-s{seed}");
            let a = std::fs::read(host.join(&run).join(f)).unwrap();
            let b = std::fs::read(device.join(&run).join(f)).unwrap();
            assert!(a == b, "seed {seed}: {f} differs between the replays");
        }
    }
}

#[test]
fn a_member_that_diverges_ends_alone_and_the_others_resume_from_their_checkpoint() {
    // exp's raw phi overflows on HalfCheetah's first batch (tests/support/cli.rs); shannon does
    // not. Their stack checks every 10 updates.
    let root = scratch("stacked_diverge");
    let file = write_sweep(
        &root,
        &[
            "env = \"HalfCheetah\"",
            "lambda = 0.1",
            "seed = 3",
            "learning_starts = 100",
            "total_steps = 400",
            "eval_every = 200",
            "eval_episodes = 1",
            "checkpoint_every = 100",
            "density_extension = \"raw\"",
            "sync_every = 10",
        ],
        &["reg = [\"exp\", \"shannon\"]"],
    );
    let args = [
        "sweep",
        "--config",
        file.to_str().unwrap(),
        "--population",
        "2",
        "--stacked",
    ];
    let out = rac(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(3),
        "the others stopped, resumable: {err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    let dir = |reg: &str| root.join(format!("runs/HalfCheetah/{reg}-l0.1-s3"));
    let finished = std::fs::read_to_string(dir("exp").join("finished.json")).unwrap();
    assert!(finished.contains("non_finite"), "{finished}");
    assert!(err.contains("member 0 of the stacked population"), "{err}");
    assert!(
        !dir("shannon").join("finished.json").exists(),
        "shannon did not diverge: it is not finished"
    );
    assert!(
        err.contains("this run keeps its checkpoint of step 100"),
        "{err}"
    );
    // The same command again: exp is a result (skipped), shannon resumes alone and finishes.
    let out = rac(&args);
    ok(&out);
    let finished = std::fs::read_to_string(dir("shannon").join("finished.json")).unwrap();
    assert!(finished.contains("\"step\":400"), "{finished}");
}

#[test]
fn what_a_stack_cannot_train_is_a_one_line_error() {
    let dir = scratch("stacked_bad");
    let d = dir.join("runs");
    let d = d.to_str().unwrap();
    let base = ["--env", "Pendulum", "--total-steps", "300", "--run-dir", d];
    let with = |extra: &[&'static str]| {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        args
    };
    assert_one_line_error(&with(&["--stacked"]), "--stacked trains a population");
    assert_one_line_error(
        &with(&["--stacked", "--lambda", "0.1,auto"]),
        "takes fixed lambdas",
    );
    assert_one_line_error(
        &with(&["--stacked", "--seeds", "0..2", "--stop-return", "-100"]),
        "stop_return",
    );
    assert_one_line_error(
        &[
            "--env",
            "CartPole",
            "--total-steps",
            "300",
            "--run-dir",
            d,
            "--stacked",
            "--seeds",
            "0..2",
        ],
        "continuous-action envs",
    );
    assert_one_line_error(
        &with(&["--stacked", "--seeds", "0..2", "--jobs", "2"]),
        "--jobs",
    );
    let file = sweep_file(&dir, 300);
    let text = std::fs::read_to_string(&file).unwrap() + "gamma = [0.99, 0.98]\n";
    std::fs::write(&file, text).unwrap();
    let args = sweep(&file, true);
    assert_one_line_error(
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        "setting `gamma` differs",
    );
    assert!(
        !dir.join("runs/Pendulum").exists()
            || std::fs::read_dir(dir.join("runs/Pendulum"))
                .unwrap()
                .all(|e| !e.unwrap().path().join("eval.csv").exists()),
        "a refused population trained nothing"
    );
}
