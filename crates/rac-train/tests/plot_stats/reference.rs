//! The NumPy and SciPy side of `plot_stats.rs`: `tests/reference/plot_stats.py` run in the
//! reference venv, and the comparison of summary.json with its numbers.

use super::reference_python::{python, repo_root};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The SciPy these tests were written against (tests/reference/requirements.txt).
const SCIPY: &str = "scipy==1.17.1";

/// The venv's Python with SciPy; panics with the install command where either is missing.
pub fn reference_python() -> PathBuf {
    let Some(py) = python() else {
        panic!(
            "no reference Python (.venv/bin/python, or $RAC_PYTHON): run `bash scripts/setup.sh` \
             (it makes .venv and installs tests/reference/requirements.txt, SciPy included)"
        );
    };
    let scipy = Command::new(&py)
        .args(["-c", "import scipy"])
        .status()
        .expect("the venv's python runs");
    assert!(
        scipy.success(),
        "SciPy is missing from {}: run `{} -m pip install {SCIPY}` (pinned in tests/reference/requirements.txt)",
        py.display(),
        py.display()
    );
    py
}

/// `tests/reference/plot_stats.py SUMMARY`: NumPy's and SciPy's numbers.
pub fn reference(summary: &Path) -> Value {
    let py = reference_python();
    let script = repo_root().join("tests/reference/plot_stats.py");
    let out = Command::new(&py)
        .arg(&script)
        .arg(summary)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}: {}",
        script.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn close(what: &str, got: &Value, want: &Value, tol: f64) {
    let (g, w) = (f(got), f(want));
    assert!(
        (g - w).abs() <= tol,
        "{what}: rac {g}, reference {w} (tolerance {tol})"
    );
}

/// Both ends of an interval within `tol`.
fn close_ci(what: &str, got: &Value, want: &Value, tol: f64) {
    for i in 0..2 {
        close(&format!("{what}[{i}]"), &got[i], &want[i], tol);
    }
}

/// Every number of `summary` against the reference. Tolerances: 1e-9 for what is computed
/// in closed form (means, std, IQM, the t intervals, P(X > Y), Welch's p, Holm's adjusted p,
/// the detectable difference: SciPy's and rac's t CDFs agree to ~1e-12, rac's t quantile is
/// a bisection to 1e-12); the verdict exactly; P(X > Y)'s bootstrap interval within 0.1 (its
/// values are multiples of 1 / (2 n m); the ends moved by at most 0.042).
pub fn check_against_reference(summary: &Value, reference: &Value) {
    let groups = summary["groups"].as_array().unwrap();
    assert_eq!(groups.len(), reference["groups"].as_array().unwrap().len());
    for (g, r) in groups.iter().zip(reference["groups"].as_array().unwrap()) {
        for metric in ["final", "auc"] {
            let what = format!("{} {} {metric}", g["reg"], g["lambda"]);
            let (g, r) = (&g[metric], &r[metric]);
            close(&format!("{what} mean"), &g["mean"], &r["mean"], 1e-9);
            close(&format!("{what} iqm"), &g["iqm"], &r["iqm"], 1e-9);
            if g["values"].as_array().unwrap().len() < 2 {
                assert!(g["std"].is_null() && g["ci"][0].is_null() && g["ci"][1].is_null());
                continue;
            }
            close(&format!("{what} std"), &g["std"], &r["std"], 1e-9);
            close_ci(&format!("{what} ci"), &g["ci"], &r["ci"], 1e-7);
        }
    }
    assert_eq!(
        summary["family"]["size"], reference["family_size"],
        "family size"
    );
    let comparisons = summary["comparisons"].as_array().unwrap();
    assert_eq!(
        comparisons.len(),
        reference["comparisons"].as_array().unwrap().len()
    );
    for (c, r) in comparisons
        .iter()
        .zip(reference["comparisons"].as_array().unwrap())
    {
        for metric in ["final", "auc"] {
            let what = format!("{} vs {} {metric}", c["reg"], c["baseline"]);
            let (c, r) = (&c[metric], &r[metric]);
            close(
                &format!("{what} difference"),
                &c["difference"],
                &r["difference"],
                1e-9,
            );
            close(
                &format!("{what} P"),
                &c["p_improvement"],
                &r["p_improvement"],
                1e-12,
            );
            let verdict = c["verdict"].as_str().unwrap();
            assert!(
                verdict.starts_with(r["verdict"].as_str().unwrap()),
                "{what}: {verdict} vs {}",
                r["verdict"]
            );
            if r.get("welch_p").is_none() {
                assert!(
                    c["welch_p"].is_null() && c["ci"][0].is_null() && c["adjusted_p"].is_null(),
                    "{what}: {c}"
                );
                continue;
            }
            close(
                &format!("{what} Welch p"),
                &c["welch_p"],
                &r["welch_p"],
                1e-9,
            );
            close(
                &format!("{what} adjusted p"),
                &c["adjusted_p"],
                &r["adjusted_p"],
                1e-9,
            );
            close(
                &format!("{what} detectable"),
                &c["detectable"],
                &r["detectable"],
                1e-7,
            );
            close_ci(&format!("{what} ci"), &c["ci"], &r["ci"], 1e-7);
            close_ci(
                &format!("{what} P ci"),
                &c["p_improvement_ci"],
                &r["p_improvement_ci"],
                0.1,
            );
        }
    }
}
