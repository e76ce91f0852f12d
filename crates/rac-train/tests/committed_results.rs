//! `results/` is an index, not a heap: every committed study is an entry of
//! `results/index.toml` whose facts (envs, regularizers, lambdas, seeds, steps, numerics, run
//! count) are those of its runs, no study links into another, the tracked tree stays under
//! 24 MiB, and every committed `summary*.json` is re-made byte for byte by the `rac-train plot`
//! command its entry names, from the committed files (the slim `metrics.csv.gz` included).

#[path = "../../../tests/support/reference_python.rs"]
mod reference_python;

use reference_python::repo_root;
use serde::Deserialize;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Index {
    study: Vec<Study>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Study {
    dir: String,
    question: String,
    envs: Vec<String>,
    regularizers: Vec<String>,
    lambdas: Vec<String>,
    seeds: Vec<u64>,
    steps: Vec<u64>,
    runs: usize,
    numerics: Vec<String>,
    made_by: String,
    #[serde(default)]
    copied_runs: Vec<Copied>,
    #[serde(default)]
    summary: Vec<SummaryEntry>,
    #[serde(default)]
    notes: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Copied {
    run: String,
    from: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SummaryEntry {
    file: String,
    /// The `rac-train plot` arguments that make it (re-made and compared by this test).
    #[serde(default)]
    plot: Vec<String>,
    /// Or the command that made a summary `plot` does not make (tabular figures: their
    /// `seconds` are wall-clock, so they are not re-made here).
    #[serde(default)]
    command: String,
}

fn index() -> Index {
    let path = repo_root().join("results/index.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The run directories (config.json and eval.csv) under `dir`, and whether any path under it
/// is a symlink.
fn runs_under(dir: &Path, out: &mut Vec<PathBuf>, links: &mut Vec<PathBuf>) {
    if dir.join("config.json").is_file() && dir.join("eval.csv").is_file() {
        out.push(dir.to_path_buf());
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_symlink() {
            links.push(p);
        } else if p.is_dir() {
            runs_under(&p, out, links);
        }
    }
}

fn lambda_label(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Number(n) => format!("{}", n.as_f64().unwrap()),
        serde_json::Value::String(s) => s
            .parse::<f64>()
            .map(|x| format!("{x}"))
            .unwrap_or(s.clone()),
        other => other.to_string(),
    }
}

fn sorted<T: Ord + Clone>(v: &[T]) -> Vec<T> {
    v.iter()
        .cloned()
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect()
}

#[test]
fn every_study_is_indexed_with_the_facts_of_its_runs_and_no_links() {
    let root = repo_root().join("results");
    let index = index();
    let listed: BTreeSet<&str> = index.study.iter().map(|s| s.dir.as_str()).collect();
    let mut folders: Vec<String> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.path().is_dir())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .collect();
    folders.sort();
    for f in &folders {
        assert!(
            listed.contains(f.as_str()),
            "results/{f} is not in results/index.toml"
        );
    }
    for s in &index.study {
        let dir = root.join(&s.dir);
        assert!(
            dir.is_dir(),
            "results/index.toml names results/{}, which is not there",
            s.dir
        );
        assert!(
            !s.question.is_empty() && !s.made_by.is_empty(),
            "{}: question and made_by",
            s.dir
        );
        // A study whose runs did not record their numerics says what made them.
        assert!(
            !s.numerics.iter().any(|n| n == "unrecorded") || !s.notes.is_empty(),
            "{}: unrecorded numerics and no notes on which binaries made the runs",
            s.dir
        );
        assert!(
            !s.dir.chars().any(|c| c == '#') && !s.dir.contains("issue"),
            "{}: a folder name says what is in it, not a work item",
            s.dir
        );
        let (mut runs, mut links) = (Vec::new(), Vec::new());
        runs_under(&dir, &mut runs, &mut links);
        assert!(
            links.is_empty(),
            "{}: symlinks {links:?} (copy the runs, name them in copied_runs)",
            s.dir
        );
        let (mut envs, mut regs, mut lambdas, mut seeds, mut steps, mut numerics) =
            (vec![], vec![], vec![], vec![], vec![], vec![]);
        for r in &runs {
            let c: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(r.join("config.json")).unwrap())
                    .unwrap();
            envs.push(c["env"].as_str().unwrap().to_string());
            regs.push(c["reg"].as_str().unwrap().to_string());
            lambdas.push(lambda_label(&c["lambda"]));
            seeds.push(c["seed"].as_u64().unwrap());
            if let Some(t) = c["total_steps"].as_u64() {
                steps.push(t);
            }
            numerics.push(match std::fs::read_to_string(r.join("numerics.json")) {
                Ok(t) => serde_json::from_str::<serde_json::Value>(&t).unwrap()["numerics"]
                    .as_str()
                    .unwrap()
                    .to_string(),
                Err(_) => "unrecorded".into(),
            });
        }
        let what = format!("results/index.toml, study {}", s.dir);
        assert_eq!(s.runs, runs.len(), "{what}: runs");
        assert_eq!(sorted(&s.envs), sorted(&envs), "{what}: envs");
        assert_eq!(
            sorted(&s.regularizers),
            sorted(&regs),
            "{what}: regularizers"
        );
        assert_eq!(sorted(&s.lambdas), sorted(&lambdas), "{what}: lambdas");
        assert_eq!(sorted(&s.seeds), sorted(&seeds), "{what}: seeds");
        assert_eq!(sorted(&s.steps), sorted(&steps), "{what}: steps");
        assert_eq!(sorted(&s.numerics), sorted(&numerics), "{what}: numerics");
        for c in &s.copied_runs {
            let (copy, from) = (dir.join(&c.run), root.join(&c.from));
            for f in ["config.json", "eval.csv"] {
                assert_eq!(
                    std::fs::read(copy.join(f)).unwrap(),
                    std::fs::read(from.join(f)).unwrap(),
                    "{what}: {} is not a copy of {}",
                    c.run,
                    c.from
                );
            }
        }
        // Every summary in the study is one the index can re-make.
        let mut files = Vec::new();
        find_summaries(&dir, &dir, &mut files);
        let named: BTreeSet<String> = s.summary.iter().map(|e| e.file.clone()).collect();
        for e in &s.summary {
            assert!(
                !e.plot.is_empty() || !e.command.is_empty(),
                "{what}: {} has neither plot nor command",
                e.file
            );
        }
        for f in files {
            assert!(
                named.contains(&f),
                "{what}: results/{}/{f} has no plot command in the index",
                s.dir
            );
        }
    }
}

fn find_summaries(root: &Path, dir: &Path, out: &mut Vec<String>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() && !p.join("config.json").is_file() {
            find_summaries(root, &p, out);
        } else if p
            .file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| n.starts_with("summary") && n.ends_with(".json"))
        {
            out.push(p.strip_prefix(root).unwrap().to_string_lossy().to_string());
        }
    }
}

#[test]
fn every_committed_summary_is_remade_byte_for_byte() {
    let repo = repo_root();
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR")).join("committed_results");
    let _ = std::fs::remove_dir_all(&tmp);
    let mut checked = 0;
    for s in &index().study {
        for (i, e) in s
            .summary
            .iter()
            .enumerate()
            .filter(|(_, e)| !e.plot.is_empty())
        {
            let out = tmp.join(format!("{}-{i}", s.dir));
            // The index's arguments as written (paths relative to the repository root).
            let out_s = out.to_string_lossy().to_string();
            let mut argv: Vec<&str> = vec!["plot"];
            argv.extend(e.plot.iter().map(String::as_str));
            argv.extend(["--out", out_s.as_str()]);
            let run = std::process::Command::new(env!("CARGO_BIN_EXE_rac-train"))
                .args(&argv)
                .current_dir(&repo)
                .output()
                .unwrap();
            assert!(
                run.status.success(),
                "{}: plot {:?}: {}",
                s.dir,
                e.plot,
                String::from_utf8_lossy(&run.stderr)
            );
            let name = Path::new(&e.file).file_name().unwrap();
            let committed = repo.join("results").join(&s.dir).join(&e.file);
            assert!(
                std::fs::read(out.join(name)).unwrap() == std::fs::read(&committed).unwrap(),
                "results/{}/{} differs from what `rac-train plot {}` makes now: re-plot the study \
                 (results/index.toml has the command) and commit it",
                s.dir,
                e.file,
                e.plot.join(" ")
            );
            checked += 1;
        }
    }
    assert!(checked > 0, "no summary re-made");
}

#[test]
fn the_tracked_tree_fits_a_gpu_machine_beside_its_kit() {
    let out = std::process::Command::new("git")
        .args(["ls-files", "-z"])
        .current_dir(repo_root())
        .output()
        .expect("git runs (the tests run in a git checkout)");
    assert!(
        out.status.success(),
        "git ls-files: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes: u64 = out
        .stdout
        .split(|b| *b == 0)
        .filter(|p| !p.is_empty())
        .filter_map(|p| {
            std::fs::symlink_metadata(repo_root().join(String::from_utf8_lossy(p).as_ref())).ok()
        })
        .map(|m| m.len())
        .sum();
    let mib = bytes as f64 / (1024.0 * 1024.0);
    assert!(
        mib <= 24.0,
        "the tracked tree is {mib:.1} MiB, over 24 MiB (results/ is the usual cause)"
    );
}
