//! The `rac-train tabular` commands through the real binary: JSON outputs, the figures, and
//! the errors bad input gets.

use std::path::PathBuf;
use std::process::Output;

#[path = "../../../tests/support/cli.rs"]
mod cli;
use cli::{assert_one_line_error, rac};

use serde_json::Value;

fn json_of(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn greedy_prints_policy_mu_value() {
    let v = json_of(&rac(&[
        "tabular",
        "greedy",
        "--reg",
        "tsallis",
        "--lambda",
        "0.1",
        "--q",
        "1,0.95,0.5",
    ]));
    let policy: Vec<f64> = serde_json::from_value(v["policy"].clone()).unwrap();
    assert!(
        (policy[0] - 0.75).abs() < 1e-12 && (policy[1] - 0.25).abs() < 1e-12 && policy[2] == 0.0,
        "{v}"
    );
    // mu = k lambda (1 + 2 tau) with tau = 9.25: 0.05 * 19.5.
    assert!((v["mu"].as_f64().unwrap() - 0.975).abs() < 1e-12, "{v}");
    // T = sum pi q + lambda sum pi (1 - pi)/2 = 0.9875 + 0.1 * 0.1875.
    assert!(
        (v["value"].as_f64().unwrap() - (0.9875 + 0.01875)).abs() < 1e-12,
        "{v}"
    );
    let v = json_of(&rac(&[
        "tabular",
        "greedy",
        "--reg",
        "min(shannon, tsallis(k=2))",
        "--lambda",
        "1",
        "--q",
        "-1,0,2.5",
    ]));
    let total: f64 = v["policy"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_f64().unwrap())
        .sum();
    assert!((total - 1.0).abs() < 1e-12);
}

#[test]
fn solve_gridworld_and_file_round_trip() {
    let v = json_of(&rac(&[
        "tabular",
        "solve",
        "--env",
        "gridworld",
        "--size",
        "3",
        "--reg",
        "cos",
        "--lambda",
        "0.05",
    ]));
    assert_eq!(v["policy"].as_array().unwrap().len(), 25);
    assert_eq!(v["policy"][0].as_array().unwrap().len(), 4);
    assert_eq!(v["v"].as_array().unwrap().len(), 25);
    assert_eq!(v["q"][24].as_array().unwrap().len(), 4);
    assert!(v["iterations"].as_u64().unwrap() >= 1);
    assert!(v["bellman_residual"].as_f64().unwrap() < 1e-8);
    let delta = v["sparsity"].as_f64().unwrap();
    assert!(
        (0.25..1.0).contains(&delta),
        "cos at lambda 0.05 is sparse: {delta}"
    );

    // The same through a JSON file and --out.
    let dir = scratch("solve");
    let mdp = rac_core::tabular::gridworld(3, 0.99);
    let file = dir.join("grid.json");
    std::fs::write(&file, mdp.to_json()).unwrap();
    let out_file = dir.join("sol.json");
    let out = rac(&[
        "tabular",
        "solve",
        "--mdp",
        file.to_str().unwrap(),
        "--reg",
        "cos",
        "--lambda",
        "0.05",
        "--out",
        out_file.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let from_file: Value =
        serde_json::from_str(&std::fs::read_to_string(&out_file).unwrap()).unwrap();
    assert_eq!(from_file, v);

    let v = json_of(&rac(&[
        "tabular",
        "solve",
        "--env",
        "random-mdp",
        "--seed",
        "4",
        "--reg",
        "shannon",
        "--lambda",
        "0.5",
        "--method",
        "vi",
    ]));
    assert_eq!(v["sparsity"].as_f64().unwrap(), 1.0, "Theorem 2");
}

#[test]
fn bad_input_gets_a_clear_error_and_exit_code_2() {
    let dir = scratch("bad");
    let bad_mdp = dir.join("bad.json");
    std::fs::write(
        &bad_mdp,
        r#"{"gamma": 1.5, "transitions": [[[1.0]]], "rewards": [[0.0]]}"#,
    )
    .unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "tabular", "greedy", "--reg", "tsallis", "--lambda", "0", "--q", "1,2",
            ],
            "--lambda must be a finite number > 0",
        ),
        (
            vec![
                "tabular", "greedy", "--reg", "tsallis", "--lambda", "-1", "--q", "1,2",
            ],
            "--lambda must be",
        ),
        (
            vec![
                "tabular", "greedy", "--reg", "tsalis", "--lambda", "1", "--q", "1,2",
            ],
            "position 0",
        ),
        (
            vec![
                "tabular",
                "greedy",
                "--reg",
                "cos(theta=3)",
                "--lambda",
                "1",
                "--q",
                "1,2",
            ],
            "theta must be in (0, pi/2]",
        ),
        (
            vec![
                "tabular",
                "solve",
                "--mdp",
                bad_mdp.to_str().unwrap(),
                "--reg",
                "cos",
                "--lambda",
                "1",
            ],
            "gamma must be in [0, 1)",
        ),
        (
            vec![
                "tabular",
                "solve",
                "--mdp",
                "/nonexistent.json",
                "--reg",
                "cos",
                "--lambda",
                "1",
            ],
            "cannot read the MDP file",
        ),
    ];
    for (args, needle) in cases {
        assert_one_line_error(&args, needle);
    }
}

/// The full figures run: every file is written, and the summary shows the paper's claims
/// (Theorem 5's bound holds; sparsity 1 for shannon and mix; 1/|A| for sparse regularizers at
/// small lambda on the random MDP; uniform support at lambda = 100).
#[test]
fn figures_reproduce_section_5_1() {
    let dir = scratch("figures");
    let out = rac(&["tabular", "figures", "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for env in ["random_mdp", "gridworld"] {
        for kind in ["sparsity", "error", "convergence"] {
            for ext in ["csv", "png"] {
                let f = dir.join(format!("{kind}_{env}.{ext}"));
                assert!(
                    f.metadata().map(|m| m.len() > 100).unwrap_or(false),
                    "{}",
                    f.display()
                );
            }
        }
    }
    for f in [
        "phi.png",
        "f_prime.png",
        "probs_random_mdp_state0.png",
        "probs_gridworld_cell_0_0.csv",
        "probs_gridworld_cell_0_2.png",
        "probs_gridworld_cell_2_2.png",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert!(summary["lambdas"].as_array().unwrap().len() >= 40);
    for env in ["random_mdp", "gridworld"] {
        for reg in ["shannon", "tsallis", "cos", "exp", "min", "poly", "mix"] {
            let s = &summary[env][reg];
            assert!(
                s["max_error_over_theorem5_bound"].as_f64().unwrap() <= 1.0 + 1e-9,
                "{env} {reg}: {s}"
            );
            assert!(
                s["min_of_v_lambda_minus_v_star"].as_f64().unwrap() >= -1e-8,
                "{env} {reg}"
            );
            assert_eq!(
                s["sparsity_at_largest_lambda"].as_f64().unwrap(),
                1.0,
                "{env} {reg}"
            );
            let smallest = s["sparsity_at_smallest_lambda"].as_f64().unwrap();
            if reg == "shannon" || reg == "mix" {
                assert_eq!(smallest, 1.0, "{env} {reg}: Theorem 2");
            } else if env == "random_mdp" {
                assert!(
                    (smallest - 0.1).abs() < 0.02,
                    "{env} {reg}: Theorem 3 at lambda 1e-3: {smallest}"
                );
            }
        }
    }
    let csv = std::fs::read_to_string(dir.join("sparsity_random_mdp.csv")).unwrap();
    assert!(csv.starts_with("regularizer,lambda,sparsity,iterations\n"));
}
