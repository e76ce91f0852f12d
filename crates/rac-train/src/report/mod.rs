//! `rac-train plot RUNS_DIR`: learning curves (mean over seeds, one standard deviation shaded)
//! per env, a lambda-sensitivity plot (final return vs lambda per regularizer, when several
//! lambdas were run), and markdown tables: per run setting (final return, area under the curve
//! as the mean return over training, steps/s) and the best lambda per regularizer; from the
//! `config.json` and `eval.csv` of every run directory under `RUNS_DIR`; with `--curve train`
//! the same from the training episodes' returns (`metrics.csv`) into `*-train.*` files.

mod group;
mod lambda;
mod runs;

use crate::chart::{draw, Panel, Series};
use crate::stats::mean_std;
use anyhow::{bail, Context, Result};
use group::{group, Group};
pub use runs::Curve;
use std::fmt::Write as _;
use std::path::Path;

/// Writes `curves.png`, `curves.svg` and `summary.md` into `out` (default: `runs_dir`) and prints
/// the table (`curves-train.png`, ... for [`Curve::Train`]). Runs whose last point is before
/// `min_steps` (unfinished ones) are left out and named on stderr.
pub fn plot(
    runs_dir: &Path,
    out: Option<&Path>,
    smooth: usize,
    min_steps: usize,
    curve: Curve,
) -> Result<()> {
    let (runs, unfinished): (Vec<_>, Vec<_>) = runs::find_runs(runs_dir, curve)?
        .into_iter()
        .partition(|r| r.eval.last().is_some_and(|e| e.0 >= min_steps));
    for r in &unfinished {
        eprintln!(
            "left out (curve up to step {} < --min-steps {min_steps}): {} {} lambda={} seed {}",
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
            y_label: curve.label().into(),
            x_log: false,
            y_log: false,
            series: groups
                .iter()
                .filter(|g| g.env == *env)
                .map(|g| {
                    let curve = g.curve(smooth);
                    Series {
                        name: format!("{} lambda={} ({})", g.reg, g.lambda, seeds(g.runs.len())),
                        points: curve.iter().map(|&(s, m, _)| (s, m)).collect(),
                        dashed: false,
                        band: curve.iter().map(|&(s, m, d)| (s, m - d, m + d)).collect(),
                    }
                })
                .collect(),
        })
        .collect();
    let title = format!("learning curves ({})", runs_dir.display());
    let suffix = curve.file_suffix();
    let mut wrote = Vec::new();
    for ext in ["png", "svg"] {
        let name = format!("curves{suffix}.{ext}");
        draw(&out.join(&name), &title, &panels, 2)?;
        wrote.push(name);
    }
    if let Some(panels) = lambda::panels(&groups, curve.label()) {
        let title = format!("lambda sensitivity ({})", runs_dir.display());
        for ext in ["png", "svg"] {
            let name = format!("lambda{suffix}.{ext}");
            draw(&out.join(&name), &title, &panels, 2)?;
            wrote.push(name);
        }
    }
    let table = format!(
        "{}\n{}",
        table(&groups, curve.label()),
        lambda::best_table(&groups)
    );
    let summary = format!("summary{suffix}.md");
    std::fs::write(out.join(&summary), &table)?;
    print!("{table}");
    eprintln!(
        "wrote {}/{} and {summary} ({} runs)",
        out.display(),
        wrote.join(", "),
        runs.len()
    );
    Ok(())
}

/// "1 seed", "2 seeds".
fn seeds(n: usize) -> String {
    match n {
        1 => "1 seed".into(),
        n => format!("{n} seeds"),
    }
}

/// `mean +- std` of `xs` (`-` for none).
fn pm(xs: &[f64], digits: usize) -> String {
    if xs.is_empty() {
        return "-".into();
    }
    let (m, s) = mean_std(xs);
    format!("{m:.digits$} ± {s:.digits$}")
}

/// Decimals for a return of this size: 1 from 10 up, 2 from 1, 3 below (MinAtar's returns
/// are fractions of a point early in training).
fn return_digits(x: f64) -> usize {
    match x.abs() {
        a if a >= 10.0 => 1,
        a if a >= 1.0 => 2,
        _ => 3,
    }
}

/// [`pm`] of returns, with [`return_digits`] of the mean.
fn pm_return(xs: &[f64]) -> String {
    let digits = if xs.is_empty() {
        1
    } else {
        return_digits(mean_std(xs).0)
    };
    pm(xs, digits)
}

/// The markdown table, one row per (env, reg, lambda); `label` names the curve's values. The
/// final return of a run that diverged is its last evaluation before the loss went non-finite
/// (`steps` shows how far the shortest run got; the last column says which diverged).
fn table(groups: &[Group], label: &str) -> String {
    let mut t = format!(
        "| env | regularizer | lambda | seeds | steps | final {label} | mean {label} over training (area under the curve / steps) | steps/s | diverged (non-finite loss) |\n|---|---|---|---|---|---|---|---|---|\n",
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
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            g.env,
            g.reg,
            g.lambda,
            g.runs.len(),
            steps,
            pm_return(&g.finals()),
            pm_return(&g.mean_over_training()),
            pm(&g.sps(), 0),
            g.diverged_label()
        );
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_returns_get_more_decimals() {
        assert_eq!(pm_return(&[150.0, 250.0]), "200.0 ± 50.0");
        assert_eq!(pm_return(&[-12.0, -8.0]), "-10.0 ± 2.0");
        assert_eq!(pm_return(&[2.0, 3.0]), "2.50 ± 0.50");
        assert_eq!(pm_return(&[0.372]), "0.372 ± 0.000");
        assert_eq!(pm_return(&[]), "-");
    }

    #[test]
    fn legend_counts_seeds_in_english() {
        assert_eq!([seeds(1), seeds(2)], ["1 seed", "2 seeds"]);
    }
}
