//! The greedy step against an independent convex solver: CVXOPT (as in the paper, Appendix H.1),
//! driven by `tests/reference/greedy_cvxopt.py` in the Python venv that `scripts/setup.sh`
//! makes. Agreement is required to 1e-9 in L-infinity on the policy.
//!
//! Without the venv the test fails with the setup command (`RAC_SKIP_REFERENCE=1` skips it, saying so).
//! `min` is not compared: CVXOPT does not converge reliably on
//! its non-smooth epigraph form (the reference script's limitation); `min` is covered by the
//! KKT property tests instead.

mod common;
#[path = "../../../tests/support/reference_python.rs"]
mod reference_python;

use std::io::Write;
use std::process::{Command, Stdio};

use reference_python::{python_or_skip, repo_root};
use serde_json::{json, Value};

/// (spec, the reference script's description of the same phi)
fn families() -> Vec<(&'static str, Value)> {
    let pi2 = std::f64::consts::FRAC_PI_2;
    let shannon = json!({"family": "shannon"});
    let tsallis = |k: f64, q: f64| json!({"family": "tsallis", "k": k, "q": q});
    vec![
        ("shannon", shannon.clone()),
        ("tsallis", tsallis(0.5, 2.0)),
        ("tsallis(k=2, q=3)", tsallis(2.0, 3.0)),
        ("tsallis(k=1, q=1.5)", tsallis(1.0, 1.5)),
        ("tsallis(k=0.7, q=0.5)", tsallis(0.7, 0.5)),
        ("cos", json!({"family": "cos", "theta": pi2})),
        ("cos(theta=1.2)", json!({"family": "cos", "theta": 1.2})),
        (
            "exp",
            json!({"family": "exp", "k": 0.0, "q": std::f64::consts::E}),
        ),
        (
            "exp(k=1, q=2)",
            json!({"family": "exp", "k": 1.0, "q": 2.0}),
        ),
        ("sin(theta=1)", json!({"family": "sin", "theta": 1.0})),
        (
            "poly",
            json!({"family": "sum", "terms": [[1.0, tsallis(0.5, 2.0)], [1.0, tsallis(2.0, 3.0)]]}),
        ),
        (
            "mix",
            json!({"family": "sum", "terms": [[1.0, shannon], [1.0, tsallis(0.5, 2.0)]]}),
        ),
    ]
}

#[test]
fn greedy_step_matches_cvxopt() {
    let Some(python) = python_or_skip("CVXOPT reference") else {
        return;
    };
    let mut cases = Vec::new();
    let mut specs = Vec::new();
    let mut seed = 12345u64;
    let mut uniform = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for (spec, phi) in families() {
        for &n in &[2usize, 3, 5, 10, 30] {
            for &lambda in &[0.01, 0.1, 1.0, 10.0] {
                let scale = [0.1, 1.0, 10.0][(uniform() * 3.0) as usize];
                let q: Vec<f64> = (0..n).map(|_| (uniform() * 3.0 - 1.0) * scale).collect();
                cases.push(json!({"phi": phi, "q": q, "lambda": lambda}));
                specs.push((spec, q, lambda));
            }
        }
    }
    let script = repo_root().join("tests/reference/greedy_cvxopt.py");
    let mut child = Command::new(&python)
        .arg(&script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("the reference solver starts");
    let input = json!({"cases": cases}).to_string();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "the reference solver failed");
    let reference: Value = serde_json::from_slice(&out.stdout).unwrap();
    let policies = reference["policies"].as_array().unwrap();
    assert_eq!(policies.len(), specs.len());
    let mut worst = 0.0_f64;
    for ((spec, q, lambda), want) in specs.iter().zip(policies) {
        let reg = common::reg(spec);
        let got = rac_core::greedy_step(reg.as_ref(), q, *lambda).unwrap();
        let want: Vec<f64> = serde_json::from_value(want.clone()).unwrap();
        let d = got
            .policy
            .iter()
            .zip(&want)
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        worst = worst.max(d);
        assert!(
            d <= 1e-9,
            "{spec}, lambda {lambda}, q {q:?}: rac {:?} vs cvxopt {want:?} (L-inf {d:e})",
            got.policy
        );
    }
    eprintln!(
        "{} cases, worst L-inf difference to CVXOPT: {worst:e}",
        specs.len()
    );
}
