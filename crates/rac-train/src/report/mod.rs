//! `rac-train plot RUNS_DIR`: learning curves (mean over seeds, one standard deviation shaded)
//! per env, a lambda-sensitivity plot (final return vs lambda per regularizer, when several
//! lambdas were run), and markdown tables: per run setting (final return, area under the curve
//! as the mean return over training, steps/s) and the best lambda per regularizer; from the
//! `config.json` and `eval.csv` of every run directory under `RUNS_DIR`.

mod group;
mod lambda;
mod runs;

use crate::chart::{draw, Panel, Series};
use crate::stats::mean_std;
use anyhow::{bail, Context, Result};
use group::{group, Group};
use std::fmt::Write as _;
use std::path::Path;

/// Writes `curves.png`, `curves.svg` and `summary.md` into `out` (default: `runs_dir`) and prints
/// the table. Runs whose last evaluation is before `min_steps` (unfinished ones) are left out
/// and named on stderr.
pub fn plot(runs_dir: &Path, out: Option<&Path>, smooth: usize, min_steps: usize) -> Result<()> {
    let (runs, unfinished): (Vec<_>, Vec<_>) = runs::find_runs(runs_dir)?
        .into_iter()
        .partition(|r| r.eval.last().is_some_and(|e| e.0 >= min_steps));
    for r in &unfinished {
        eprintln!(
            "left out (evaluated up to step {} < --min-steps {min_steps}): {} {} lambda={} seed {}",
            r.eval.last().map_or(0, |e| e.0),
            r.config.env,
            r.config.reg,
            r.lambda_label(),
            r.config.seed
        );
    }
    if runs.is_empty() {
        bail!(
            "no runs under {} (a run directory holds config.json and eval.csv; pass the --run-dir parent; {} left out by --min-steps)",
            runs_dir.display(),
            unfinished.len()
        );
    }
    let out = out.unwrap_or(runs_dir);
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let groups = group(&runs);
    let mut envs: Vec<&str> = groups.iter().map(|g| g.env.as_str()).collect();
    envs.dedup();
    let panels: Vec<Panel> = envs
        .iter()
        .map(|env| Panel {
            title: format!("{env} (mean +- std over seeds)"),
            x_label: "env steps".into(),
            y_label: "greedy eval return".into(),
            x_log: false,
            y_log: false,
            series: groups
                .iter()
                .filter(|g| g.env == *env)
                .map(|g| {
                    let curve = g.curve(smooth);
                    Series {
                        name: format!("{} lambda={} ({} seeds)", g.reg, g.lambda, g.runs.len()),
                        points: curve.iter().map(|&(s, m, _)| (s, m)).collect(),
                        dashed: false,
                        band: curve.iter().map(|&(s, m, d)| (s, m - d, m + d)).collect(),
                    }
                })
                .collect(),
        })
        .collect();
    let title = format!("learning curves ({})", runs_dir.display());
    for ext in ["png", "svg"] {
        draw(&out.join(format!("curves.{ext}")), &title, &panels, 2)?;
    }
    let mut wrote = vec!["curves.png", "curves.svg"];
    if let Some(panels) = lambda::panels(&groups) {
        let title = format!("lambda sensitivity ({})", runs_dir.display());
        for ext in ["png", "svg"] {
            draw(&out.join(format!("lambda.{ext}")), &title, &panels, 2)?;
        }
        wrote.extend(["lambda.png", "lambda.svg"]);
    }
    let table = format!("{}\n{}", table(&groups), lambda::best_table(&groups));
    std::fs::write(out.join("summary.md"), &table)?;
    print!("{table}");
    eprintln!(
        "wrote {}/{} and summary.md ({} runs)",
        out.display(),
        wrote.join(", "),
        runs.len()
    );
    Ok(())
}

/// `mean +- std` of `xs` (`-` for none).
fn pm(xs: &[f64], digits: usize) -> String {
    if xs.is_empty() {
        return "-".into();
    }
    let (m, s) = mean_std(xs);
    format!("{m:.digits$} ± {s:.digits$}")
}

/// The markdown table, one row per (env, reg, lambda).
fn table(groups: &[Group]) -> String {
    let mut t = String::from(
        "| env | regularizer | lambda | seeds | steps | final eval return | mean eval return over training (area under the curve / steps) | steps/s |\n|---|---|---|---|---|---|---|---|\n",
    );
    for g in groups {
        let steps = g
            .runs
            .iter()
            .filter_map(|r| r.eval.last().map(|e| e.0))
            .min()
            .unwrap_or(0);
        let _ = writeln!(
            t,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            g.env,
            g.reg,
            g.lambda,
            g.runs.len(),
            steps,
            pm(&g.finals(), 1),
            pm(&g.mean_over_training(), 1),
            pm(&g.sps(), 0)
        );
    }
    t
}
