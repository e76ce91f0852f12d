//! `rac-train plot --baseline` on hand-made run directories: summary.json holds the per-seed
//! values written to eval.csv (in seed order), and every statistic computed from them agrees
//! with NumPy and SciPy (`tests/reference/plot_stats.py`): the sample std, the IQM
//! (`scipy.stats.trim_mean(x, 0.25)`), Welch's p (`scipy.stats.ttest_ind(x, y,
//! equal_var=False)`), P(X > Y) (`mannwhitneyu(x, y).statistic / (n m)`), and the bootstrap
//! intervals within their Monte Carlo error. A run written by another program (`"reg":
//! "sb3-sac"`, extra config keys, no metrics.csv or finished.json) is read and can be the
//! baseline.
//!
//! The reference needs the venv of `scripts/setup.sh` with SciPy; without it the test fails
//! with the command that installs it.

#[path = "../../../tests/support/cli.rs"]
mod cli;
#[path = "../../../tests/support/reference_python.rs"]
mod reference_python;

#[path = "plot_stats/reference.rs"]
mod reference;

use cli::{assert_one_line_error, rac};
use reference::{check_against_reference, reference, reference_python};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// `(reg, lambda, early, final)`: the run of seed `i` has the eval.csv `1000: 0`,
/// `2000: early[i]`, `3000: final[i]`, so its AUC (mean over training) is
/// `(2 early + final) / 4`.
type Setting = (&'static str, &'static str, &'static [f64], &'static [f64]);

const SETTINGS: &[Setting] = &[
    (
        "shannon",
        "0.1",
        &[150.0, 210.0, 120.0, 260.0, 180.0, 170.0],
        &[310.0, 480.0, 295.0, 620.0, 410.0, 350.0],
    ),
    (
        "tsallis",
        "0.1",
        &[300.0, 420.0, 280.0, 500.0, 390.0, 350.0],
        &[900.0, 1150.0, 780.0, 1320.0, 990.0, 1040.0],
    ),
    (
        "exp",
        "0.1",
        &[140.0, 230.0, 110.0, 200.0, 260.0],
        &[330.0, 520.0, 280.0, 450.0, 600.0],
    ),
    ("cos", "0.1", &[200.0], &[500.0]),
    // No shannon at lambda 1: no comparison there.
    ("tsallis", "1", &[100.0, 120.0], &[200.0, 260.0]),
];

/// Stable-Baselines3 SAC runs in rac's format, at lambda 0.1 (SB3's `ent_coef`).
const SB3: Setting = (
    "sb3-sac",
    "0.1",
    &[190.0, 230.0, 150.0, 250.0],
    &[400.0, 520.0, 350.0, 610.0],
);

/// `(seed, early, final)` of each run of a setting.
fn runs_of(&(_, _, early, last): &Setting) -> impl Iterator<Item = (u64, f64, f64)> {
    early
        .iter()
        .zip(last)
        .enumerate()
        .map(|(seed, (&e, &l))| (seed as u64, e, l))
}

fn fresh_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn auc(early: f64, last: f64) -> f64 {
    (2.0 * early + last) / 4.0
}

/// A run directory per seed; the directory names sort against the seeds (`z` for seed 0), so
/// that the seed order of summary.json is not the path order.
fn write_runs(root: &Path) {
    for setting @ (reg, lambda, _, _) in SETTINGS {
        for (seed, early, last) in runs_of(setting) {
            let dir = root.join(format!("{reg}-l{lambda}-{}", (b'z' - seed as u8) as char));
            let config = format!(
                r#"{{"env": "Hopper", "reg": "{reg}", "lambda": {lambda}, "seed": {seed}, "eval_every": 1000}}"#
            );
            write_run(&dir, &config, early, last);
            std::fs::write(
                dir.join("metrics.csv"),
                "step,tag,value\n3000,perf/sps,200\n",
            )
            .unwrap();
        }
    }
    for (seed, early, last) in runs_of(&SB3) {
        // Extra keys, lambda as 0.10, no metrics.csv, no finished.json.
        let config = format!(
            r#"{{"env": "Hopper", "reg": "sb3-sac", "lambda": 0.10, "seed": {seed},
               "algo": "stable_baselines3.SAC", "ent_coef": 0.1, "device": "cpu"}}"#
        );
        write_run(&root.join(format!("sb3/s{seed}")), &config, early, last);
    }
}

fn write_run(dir: &Path, config: &str, early: f64, last: f64) {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("config.json"), config).unwrap();
    std::fs::write(
        dir.join("eval.csv"),
        format!("step,mean_return,std_return\n1000,0,1\n2000,{early},1\n3000,{last},1\n"),
    )
    .unwrap();
}

/// `rac-train plot ARGS`, which must succeed; its stderr.
fn plot(args: &[&str]) -> String {
    let out = rac(&[&["plot"], args].concat());
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "plot {args:?}: {err}");
    err
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn group<'a>(summary: &'a Value, reg: &str, lambda: &str) -> &'a Value {
    summary["groups"]
        .as_array()
        .unwrap()
        .iter()
        .find(|g| g["reg"] == reg && g["lambda"] == lambda)
        .unwrap_or_else(|| panic!("no group {reg} {lambda} in {summary}"))
}

fn comparison<'a>(summary: &'a Value, reg: &str) -> &'a Value {
    summary["comparisons"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["reg"] == reg)
        .unwrap_or_else(|| panic!("no comparison of {reg} in {summary}"))
}

#[test]
fn summary_json_agrees_with_scipy_and_compares_against_the_baseline() {
    // Fail early, before any work, where the reference is missing.
    reference_python();
    let root = fresh_dir("plot_stats");
    write_runs(&root);
    let dir = root.to_str().unwrap();
    let err = plot(&[dir]);
    assert!(err.contains("summary.json"), "{err}");
    let summary = read_json(&root.join("summary.json"));
    assert_eq!(summary["baseline"], "shannon");
    assert_eq!(summary["curve"], "eval");
    assert_eq!(
        summary["bootstrap"],
        serde_json::json!({"resamples": 10000, "seed": 0, "confidence": 0.95})
    );
    // The values are eval.csv's, in seed order; the SB3 runs' lambda 0.10 groups as 0.1.
    for setting @ (reg, lambda, _, _) in SETTINGS.iter().chain([&SB3]) {
        let runs: Vec<(u64, f64, f64)> = runs_of(setting).collect();
        let g = group(&summary, reg, lambda);
        let seeds: Vec<u64> = runs.iter().map(|r| r.0).collect();
        let finals: Vec<f64> = runs.iter().map(|r| r.2).collect();
        let aucs: Vec<f64> = runs.iter().map(|r| auc(r.1, r.2)).collect();
        assert_eq!(g["seeds"], serde_json::json!(seeds), "{reg} {lambda}");
        assert_eq!(g["n"], runs.len());
        assert_eq!(g["final"]["values"], serde_json::json!(finals));
        assert_eq!(g["auc"]["values"], serde_json::json!(aucs));
        assert_eq!(
            g["diverged"],
            serde_json::json!(vec![Value::Null; runs.len()])
        );
    }
    // Against shannon at lambda 0.1 only (tsallis at lambda 1 has no shannon beside it).
    let regs: Vec<&str> = summary["comparisons"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            assert_eq!(
                (c["baseline"].as_str(), c["lambda"].as_str()),
                (Some("shannon"), Some("0.1"))
            );
            c["reg"].as_str().unwrap()
        })
        .collect();
    assert_eq!(regs, ["cos", "exp", "sb3-sac", "tsallis"]);
    let tsallis = comparison(&summary, "tsallis");
    assert_eq!(
        (tsallis["n"].as_u64(), tsallis["n_baseline"].as_u64()),
        (Some(6), Some(6))
    );
    assert_eq!(tsallis["final"]["verdict"], "better");
    assert_eq!(tsallis["auc"]["verdict"], "better");
    assert_eq!(tsallis["final"]["p_improvement"], 1.0);
    assert_eq!(
        comparison(&summary, "exp")["final"]["verdict"],
        "no detectable difference (n = 5 vs 6)"
    );
    assert_eq!(
        comparison(&summary, "cos")["auc"]["verdict"],
        "no detectable difference (n = 1 vs 6)"
    );
    check_against_reference(&summary, &reference(&root.join("summary.json")));

    // The tables show the same numbers: shannon's final returns have mean 410.83, sample std
    // 123.14 (np.std(ddof=1)); IQM of 310, 350, 410, 480 = 387.5.
    let md = std::fs::read_to_string(root.join("summary.md")).unwrap();
    assert!(
        md.contains("| Hopper | shannon | 0.1 | 6 | 3000 | 410.8 ± 123.1 | ["),
        "{md}"
    );
    assert!(md.contains("| 387.5 |"), "{md}");
    assert!(
        md.contains("| Hopper | 0.1 | tsallis | shannon | final | 6 vs 6 | +619.2 ["),
        "{md}"
    );
    assert!(md.contains("| cos | shannon | AUC | 1 vs 6 | "), "{md}");
    // The SB3 runs logged no steps/s; one seed has no std.
    assert!(md.contains("| Hopper | sb3-sac | 0.1 | 4 | 3000 |"), "{md}");
    assert!(
        md.contains("| Hopper | cos | 0.1 | 1 | 3000 | 500.0 ± - | - | 500.0 |"),
        "{md}"
    );
    // The curves' band, named in the title.
    let svg = std::fs::read_to_string(root.join("curves.svg")).unwrap();
    assert!(
        svg.contains("95% t-interval of the mean"),
        "curves.svg title"
    );

    // The SB3 runs as the baseline.
    let out = root.join("vs-sb3");
    plot(&[
        dir,
        "--baseline",
        "sb3-sac",
        "--band",
        "std",
        "--out",
        out.to_str().unwrap(),
    ]);
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(summary["baseline"], "sb3-sac");
    let regs: Vec<&str> = summary["comparisons"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["reg"].as_str().unwrap())
        .collect();
    assert_eq!(regs, ["cos", "exp", "shannon", "tsallis"]);
    assert_eq!(
        comparison(&summary, "tsallis")["final"]["verdict"],
        "better"
    );
    check_against_reference(&summary, &reference(&out.join("summary.json")));
    let svg = std::fs::read_to_string(out.join("curves.svg")).unwrap();
    assert!(svg.contains("shaded: +- 1 sample std"), "curves.svg title");
    // The same runs give the same numbers.
    plot(&[dir, "--baseline", "sb3-sac", "--out", out.to_str().unwrap()]);
    assert_eq!(read_json(&out.join("summary.json")), summary);

    // A baseline named but absent is an error listing the regularizers present.
    assert_one_line_error(
        &[
            "plot",
            dir,
            "--baseline",
            "sac",
            "--out",
            out.to_str().unwrap(),
        ],
        "the regularizers present: cos, exp, sb3-sac, shannon, tsallis",
    );
    // The default baseline absent: a note, no comparisons.
    let only_sb3 = root.join("sb3");
    let err = plot(&[only_sb3.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(err.contains("no comparisons: no shannon runs"), "{err}");
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(summary["comparisons"], serde_json::json!([]));
}

/// Writes `numerics.json` into a run directory.
fn record_numerics(dir: &Path, numerics: &str) {
    std::fs::write(
        dir.join("numerics.json"),
        format!(r#"{{"numerics": "{numerics}", "commit": "0123456789ab", "dirty": false}}"#),
    )
    .unwrap();
}

#[test]
fn mixed_numerics_are_refused_naming_the_runs_unless_allowed_and_then_marked() {
    let root = fresh_dir("plot_numerics");
    write_runs(&root);
    let dir = root.to_str().unwrap();
    let runs: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("config.json").is_file())
        .collect();
    for r in &runs {
        record_numerics(r, "rac-1/flex-x86-64-v4");
    }
    // One numerics (and the SB3 runs, another program's, unrecorded): compared as before.
    plot(&[dir]);
    let summary = read_json(&root.join("summary.json"));
    assert_eq!(
        group(&summary, "tsallis", "0.1")["numerics"],
        "rac-1/flex-x86-64-v4"
    );
    assert_eq!(group(&summary, "sb3-sac", "0.1")["numerics"], "unrecorded");
    // One tsallis seed of another version: the tsallis group is mixed, and refused.
    let odd = root.join("tsallis-l0.1-x");
    record_numerics(&odd, "rac-0/flex-x86-64-v4");
    assert_one_line_error(&["plot", dir], "tsallis-l0.1-x (rac-0/flex-x86-64-v4)");
    assert_one_line_error(&["plot", dir], "--allow-mixed-numerics");
    // A whole group on other kernels against its baseline: refused too.
    for r in runs.iter().filter(|r| {
        r.file_name()
            .unwrap()
            .to_str()
            .unwrap()
            .starts_with("tsallis-l0.1")
    }) {
        record_numerics(r, "rac-1/flex-x86-64-v3");
    }
    assert_one_line_error(&["plot", dir], "tsallis runs (rac-1/flex-x86-64-v3");
    // Allowed: the rows say so.
    record_numerics(&odd, "rac-0/flex-x86-64-v4");
    let err = plot(&[dir, "--allow-mixed-numerics"]);
    assert!(err.contains("--allow-mixed-numerics"), "{err}");
    let summary = read_json(&root.join("summary.json"));
    let mixed = group(&summary, "tsallis", "0.1")["numerics"]
        .as_str()
        .unwrap()
        .to_string();
    assert!(
        mixed.starts_with("mixed: rac-0/flex-x86-64-v4 (1 run), rac-1/flex-x86-64-v3 (5 runs)"),
        "{mixed}"
    );
    assert!(comparison(&summary, "tsallis")["numerics"]
        .as_str()
        .unwrap()
        .contains(" vs "));
    let md = std::fs::read_to_string(root.join("summary.md")).unwrap();
    assert!(md.contains(&mixed), "{md}");
}

#[test]
fn claims_need_the_papers_curve() {
    let root = fresh_dir("plot_claims_curve");
    write_runs(&root);
    assert_one_line_error(
        &["plot", root.to_str().unwrap(), "--claims", "paper"],
        "add --curve paper",
    );
}

#[test]
fn a_run_that_diverged_before_min_steps_is_counted_not_left_out() {
    // tsallis lambda=0.1 seed 0 stops on a non-finite loss at step 2000 (its curve ends there),
    // the other five reach 3000: with --min-steps 3000 it is still one of tsallis's six seeds, marked
    // diverged, its final value its last point (leaving it out would hide the failure).
    let root = fresh_dir("plot_diverged");
    write_runs(&root);
    let dir = root.join("tsallis-l0.1-z");
    std::fs::write(
        dir.join("eval.csv"),
        "step,mean_return,std_return\n1000,0,1\n2000,-5,1\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("finished.json"),
        "{\"step\": 2000, \"reason\": \"non_finite\"}\n",
    )
    .unwrap();
    plot(&[root.to_str().unwrap(), "--min-steps", "3000"]);
    let summary = read_json(&root.join("summary.json"));
    let g = group(&summary, "tsallis", "0.1");
    assert_eq!(g["n"], 6, "{g}");
    assert_eq!(g["diverged"][0], 2000, "{g}");
    assert_eq!(g["final"]["values"][0], -5.0, "{g}");
    // A run merely cut short (no finished.json) is still left out.
    std::fs::remove_file(dir.join("finished.json")).unwrap();
    let err = plot(&[root.to_str().unwrap(), "--min-steps", "3000"]);
    assert!(err.contains("left out"), "{err}");
    let summary = read_json(&root.join("summary.json"));
    assert_eq!(group(&summary, "tsallis", "0.1")["n"], 5);
}

#[test]
fn a_smoothing_window_of_zero_evaluations_is_refused() {
    let root = fresh_dir("plot_smooth_zero");
    write_runs(&root);
    let dir = root.to_str().unwrap();
    assert_one_line_error(
        &["plot", dir, "--smooth", "0"],
        "want a whole number of at least 1",
    );
    assert!(!root.join("summary.json").exists(), "nothing written");
    plot(&[dir, "--smooth", "1"]);
    assert!(root.join("summary.json").is_file());
}

#[test]
fn runs_that_end_before_the_others_of_their_env_are_named_with_the_fix() {
    let root = fresh_dir("plot_behind");
    write_runs(&root);
    let dir = root.to_str().unwrap();
    // Every run at step 3000: nothing to say.
    let err = plot(&[dir]);
    assert!(!err.contains("end before step"), "{err}");
    // One run cut at step 2000, still unfinished (no finished.json); one diverged after step
    // 2000 (an outcome, not named); one finished at a smaller total_steps.
    let end_at_2000 = |name: &str, reason: Option<&str>| {
        let run = root.join(name);
        std::fs::write(
            run.join("eval.csv"),
            "step,mean_return,std_return\n1000,0,1\n2000,5,1\n",
        )
        .unwrap();
        if let Some(reason) = reason {
            let finished = format!(r#"{{"step": 2000, "reason": "{reason}"}}"#);
            std::fs::write(run.join("finished.json"), finished).unwrap();
        }
    };
    end_at_2000("tsallis-l0.1-z", None);
    end_at_2000("tsallis-l0.1-y", Some("non_finite"));
    end_at_2000("shannon-l0.1-z", Some("total_steps"));
    let err = plot(&[dir]);
    let note = err
        .lines()
        .find(|l| l.contains("end before step 3000"))
        .unwrap_or_else(|| panic!("{err}"));
    assert!(
        note.contains("2 Hopper runs")
            && note.contains("tsallis lambda=0.1 seed 0 at step 2000 (unfinished)")
            && note.contains("shannon lambda=0.1 seed 0 at step 2000 (finished)")
            && !note.contains("seed 1")
            && note.contains("--min-steps 3000"),
        "{note}"
    );
    let md = std::fs::read_to_string(root.join("summary.md")).unwrap();
    assert!(md.contains("end before step 3000"), "{md}");
    // Left out as the note says: nothing to say again.
    let err = plot(&[dir, "--min-steps", "3000"]);
    assert!(!err.contains("end before step"), "{err}");
}

#[test]
fn runs_of_different_settings_in_one_group_or_comparison_are_named_with_the_split_to_use() {
    let root = fresh_dir("plot_settings_mix");
    write_runs(&root);
    let dir = root.to_str().unwrap();
    let set = |name: &str, extra: &str| {
        let path = root.join(name).join("config.json");
        let text = std::fs::read_to_string(&path).unwrap();
        let text = text.replacen('{', &format!("{{{extra}, "), 1);
        std::fs::write(&path, text).unwrap();
    };
    // Settings every run records alike, and an auto-lambda key that a fixed lambda does not
    // use: nothing to say.
    for (reg, seeds) in [
        ("shannon", "zyxwvu"),
        ("tsallis", "zyxwvu"),
        ("exp", "zyxwvu"),
    ] {
        for s in seeds.chars() {
            let name = format!("{reg}-l0.1-{s}");
            if root.join(&name).is_dir() {
                set(&name, r#""lr": 0.0003, "target_kappa": 0.5"#);
            }
        }
    }
    let path = root.join("exp-l0.1-z/config.json");
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(
        &path,
        text.replace(r#""target_kappa": 0.5"#, r#""target_kappa": 0.9"#),
    )
    .unwrap();
    let err = plot(&[dir]);
    assert!(
        !err.contains("different settings") && !err.contains("differs from"),
        "{err}"
    );
    // One shannon seed with another lr: the group is named; tsallis's runs all with another
    // hidden than shannon's: the comparison is named.
    let path = root.join("shannon-l0.1-y/config.json");
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, text.replace(r#""lr": 0.0003"#, r#""lr": 0.001"#)).unwrap();
    for s in "zyxwvu".chars() {
        let name = format!("tsallis-l0.1-{s}");
        if root.join(&name).is_dir() {
            set(&name, r#""hidden": [64, 64]"#);
        }
    }
    for s in "zyxwvu".chars() {
        let name = format!("shannon-l0.1-{s}");
        if root.join(&name).is_dir() {
            set(&name, r#""hidden": [256, 256]"#);
        }
    }
    let err = plot(&[dir]);
    assert!(
        err.contains("Hopper shannon lambda=0.1 averages runs of different settings: lr (0.0003: 5 runs, 0.001: 1 runs); pass --split lr"),
        "{err}"
    );
    assert!(
        err.contains("Hopper lambda=0.1: tsallis differs from shannon in more than the regularizer: hidden ([64,64] against [256,256])"),
        "{err}"
    );
    assert!(!err.contains("exp differs from"), "{err}");
    let md = std::fs::read_to_string(root.join("summary.md")).unwrap();
    assert!(md.contains("averages runs of different settings"), "{md}");
}
