//! Learning tests (issue 4): real training runs through the CLI with fixed seeds. They take
//! minutes on 2 cores, so they are `#[ignore]`d in `cargo test` and run by
//! `scripts/learning_tests.sh` (`cargo test -p rac-train --test learning -- --ignored`).
//! Thresholds (final mean evaluation return, 10 episodes): Pendulum >= -300 within 20k steps,
//! CartPole (discrete agent) >= 400 within 50k steps.

use std::process::Command;

fn final_eval_return(env: &str, reg: &str, lambda: &str, steps: &str, seed: &str) -> f64 {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("learning_{env}_{reg}_{seed}"));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_rac-train"))
        .args([
            "--env",
            env,
            "--reg",
            reg,
            "--lambda",
            lambda,
            "--total-steps",
            steps,
            "--seed",
            seed,
            "--eval-every",
            "5000",
        ])
        .arg("--run-dir")
        .arg(&dir)
        .output()
        .expect("rac-train runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let eval = std::fs::read_to_string(dir.join("eval.csv")).unwrap();
    let last = eval.lines().last().unwrap();
    last.split(',').nth(1).unwrap().parse().unwrap()
}

#[test]
#[ignore = "minutes of training; run by scripts/learning_tests.sh"]
fn pendulum_learns_with_shannon() {
    let ret = final_eval_return("Pendulum", "shannon", "0.2", "20000", "0");
    assert!(
        ret >= -300.0,
        "Pendulum shannon: final eval return {ret} < -300"
    );
}

#[test]
#[ignore = "minutes of training; run by scripts/learning_tests.sh"]
fn pendulum_learns_with_tsallis() {
    let ret = final_eval_return("Pendulum", "tsallis", "0.1", "20000", "0");
    assert!(
        ret >= -300.0,
        "Pendulum tsallis: final eval return {ret} < -300"
    );
}

#[test]
#[ignore = "minutes of training; run by scripts/learning_tests.sh"]
fn cartpole_learns_with_the_discrete_tsallis_agent() {
    let ret = final_eval_return("CartPole", "tsallis", "0.05", "50000", "0");
    assert!(
        ret >= 400.0,
        "CartPole tsallis: final eval return {ret} < 400"
    );
}
