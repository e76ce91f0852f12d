//! Learning tests: real training runs through the CLI with the committed configs and
//! fixed seeds, stopped as soon as a greedy evaluation (10 episodes) reaches the threshold
//! (`--stop-return`). Thresholds: Pendulum >= -300 within 20k steps (shannon and tsallis, seed
//! 0); CartPole-v1 solved, >= 475 within 50k steps, by the discrete tsallis agent (the paper's
//! sparse head) on seeds 0, 1 and 2 (measured: 15k, 5k and 32.5k steps). The ignored test holds
//! the bar, at least 4 of the seeds 0-4 of each of shannon, tsallis and cos solved
//! within 50k (~15 min; `bash scripts/learning_tests.sh` runs it; docs/results.md, "The
//! discrete agent").

use std::path::Path;
use std::process::Command;

/// Trains `config` with `extra` flags and `seed` until an evaluation reaches `goal` or `budget`
/// steps pass; returns the best evaluation `(step, mean_return)`.
fn best_eval(config: &str, extra: &[&str], seed: u64, goal: f64, budget: usize) -> (usize, f64) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let name = format!("learning_{config}_{}_s{seed}", extra.join("_"));
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name.replace(['/', '.'], "_"));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_rac-train"))
        .arg("--config")
        .arg(root.join("configs").join(config))
        .args(extra)
        .args([
            "--seed",
            &seed.to_string(),
            "--stop-return",
            &goal.to_string(),
        ])
        .args(["--total-steps", &budget.to_string()])
        .arg("--run-dir")
        .arg(&dir)
        .output()
        .expect("rac-train runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let eval = std::fs::read_to_string(dir.join("eval.csv")).unwrap();
    let best = eval
        .lines()
        .skip(1)
        .map(|line| {
            let mut f = line.split(',');
            let step: usize = f.next().unwrap().parse().unwrap();
            (step, f.next().unwrap().parse::<f64>().unwrap())
        })
        .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
    eprintln!("{config} {extra:?} seed {seed}: best eval {best:?}\n{stderr}");
    best
}

/// CartPole-v1 with `reg` and `seed` reaches 475 within 50k steps.
fn cartpole_solves(reg: &str, seed: u64) {
    let (step, ret) = best_eval("cartpole.toml", &["--reg", reg], seed, 475.0, 50_000);
    assert!(
        ret >= 475.0,
        "CartPole {reg} seed {seed}: best eval return {ret} (step {step}) < 475 within 50k steps"
    );
}

#[test]
fn pendulum_learns_with_shannon() {
    let (step, ret) = best_eval(
        "pendulum.toml",
        &["--reg", "shannon", "--lambda", "0.2"],
        0,
        -300.0,
        20_000,
    );
    assert!(
        ret >= -300.0,
        "Pendulum shannon: best eval return {ret} (step {step}) < -300 within 20k steps"
    );
}

#[test]
fn pendulum_learns_with_tsallis() {
    let (step, ret) = best_eval(
        "pendulum.toml",
        &["--reg", "tsallis", "--lambda", "0.1"],
        0,
        -300.0,
        20_000,
    );
    assert!(
        ret >= -300.0,
        "Pendulum tsallis: best eval return {ret} (step {step}) < -300 within 20k steps"
    );
}

#[test]
fn cartpole_is_solved_by_the_sparse_tsallis_agent_on_seed_0() {
    cartpole_solves("tsallis", 0);
}

#[test]
fn cartpole_is_solved_by_the_sparse_tsallis_agent_on_seed_1() {
    cartpole_solves("tsallis", 1);
}

#[test]
fn cartpole_is_solved_by_the_sparse_tsallis_agent_on_seed_2() {
    cartpole_solves("tsallis", 2);
}

/// At least 4 of the seeds 0-4 of each of shannon, tsallis and cos (the bar; the
/// measured counts are in docs/results.md).
#[test]
#[ignore = "~15 min: bash scripts/learning_tests.sh"]
fn cartpole_is_solved_on_4_of_5_seeds_by_shannon_tsallis_and_cos() {
    let mut short = Vec::new();
    for reg in ["shannon", "tsallis", "cos"] {
        let mut missed = Vec::new();
        for seed in 0..5 {
            let (step, ret) = best_eval("cartpole.toml", &["--reg", reg], seed, 475.0, 50_000);
            if ret < 475.0 {
                missed.push(format!("seed {seed}: best {ret} at step {step}"));
            }
        }
        if missed.len() > 1 {
            short.push(format!("{reg}: {missed:?}"));
        }
    }
    assert!(
        short.is_empty(),
        "solved on fewer than 4 of 5 seeds: {short:?}"
    );
}
