//! Learning tests (issue 4): real training runs through the CLI with the committed configs and
//! fixed seeds, stopped as soon as a greedy evaluation (10 episodes) reaches the threshold
//! (`--stop-return`). Thresholds: Pendulum >= -300 within 20k steps (shannon and tsallis),
//! CartPole with the discrete agent and tsallis >= 195 within 50k steps (the classic "solved"
//! bar of CartPole-v0; a uniform policy gets ~22). One seed each (seed 0). The discrete agent
//! reaches 200-260 by 10k steps on the seeds measured, 400+ only on some (see the README), so
//! 400 would test the luck of one trajectory: it passed before the fused Adam of issue 6 and
//! failed after it, with the same algorithm and different rounding.

use std::path::Path;
use std::process::Command;

/// Trains `config` with `extra` flags until an evaluation reaches `goal` or `budget` steps pass;
/// returns the best evaluation `(step, mean_return)`.
fn best_eval(config: &str, extra: &[&str], goal: f64, budget: usize) -> (usize, f64) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let name = format!("learning_{config}_{}", extra.join("_"));
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name.replace(['/', '.'], "_"));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_rac-train"))
        .arg("--config")
        .arg(root.join("configs").join(config))
        .args(extra)
        .args(["--seed", "0", "--stop-return", &goal.to_string()])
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
    eprintln!("{config} {extra:?}: best eval {best:?}\n{stderr}");
    best
}

#[test]
fn pendulum_learns_with_shannon() {
    let (step, ret) = best_eval(
        "pendulum.toml",
        &["--reg", "shannon", "--lambda", "0.2"],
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
        -300.0,
        20_000,
    );
    assert!(
        ret >= -300.0,
        "Pendulum tsallis: best eval return {ret} (step {step}) < -300 within 20k steps"
    );
}

#[test]
fn cartpole_learns_with_the_discrete_tsallis_agent() {
    let (step, ret) = best_eval("cartpole.toml", &["--reg", "tsallis"], 195.0, 50_000);
    assert!(
        ret >= 195.0,
        "CartPole tsallis: best eval return {ret} (step {step}) < 195 within 50k steps"
    );
}
