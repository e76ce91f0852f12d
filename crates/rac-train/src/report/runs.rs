//! Finding finished (or running) training runs under a directory and reading their logs:
//! `config.json`, `eval.csv` and the `perf/sps` rows of `metrics.csv`.

use crate::train::RunConfig;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// One run: its config and its evaluation curve.
pub struct Run {
    pub config: RunConfig,
    /// `(step, mean_return)` rows of `eval.csv`.
    pub eval: Vec<(usize, f64)>,
    /// The last `perf/sps` of `metrics.csv` (the loop's steps/s), if logged.
    pub sps: Option<f64>,
}

impl Run {
    /// The lambda as written in the config (`0.1`, `auto`).
    pub fn lambda_label(&self) -> String {
        match self.config.lambda.fixed() {
            Ok(Some(v)) => format!("{v}"),
            _ => "auto".into(),
        }
    }
}

/// Every run directory (one with `config.json` and `eval.csv`) under `root`, sorted by path.
pub fn find_runs(root: &Path) -> Result<Vec<Run>> {
    let mut dirs = Vec::new();
    collect(root, &mut dirs)
        .with_context(|| format!("cannot read the runs directory {}", root.display()))?;
    dirs.sort();
    dirs.into_iter().map(|d| read_run(&d)).collect()
}

fn collect(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    if dir.join("config.json").is_file() && dir.join("eval.csv").is_file() {
        out.push(dir.to_path_buf());
        return Ok(());
    }
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            collect(&path, out)?;
        }
    }
    Ok(())
}

fn read_run(dir: &Path) -> Result<Run> {
    let config = RunConfig::from_run_dir(dir)?;
    let eval_path = dir.join("eval.csv");
    let text = std::fs::read_to_string(&eval_path)
        .with_context(|| format!("cannot read {}", eval_path.display()))?;
    let eval = text
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|line| {
            let mut f = line.split(',');
            let step = f.next().and_then(|s| s.parse().ok());
            let ret = f.next().and_then(|s| s.parse().ok());
            step.zip(ret).with_context(|| {
                format!(
                    "{}: bad row `{line}` (want step,mean_return,std_return)",
                    eval_path.display()
                )
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let sps = std::fs::read_to_string(dir.join("metrics.csv"))
        .ok()
        .and_then(|m| {
            m.lines()
                .rev()
                .filter_map(|l| l.split_once(",perf/sps,"))
                .find_map(|(_, v)| v.parse::<f64>().ok())
        });
    Ok(Run { config, eval, sps })
}
