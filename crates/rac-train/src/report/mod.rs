//! `rac-train plot RUNS_DIR`: learning curves (the mean over seeds, with a 95% confidence band
//! of the mean or one standard deviation shaded), a lambda-sensitivity plot (final return vs
//! lambda per regularizer, when several lambdas were run), `summary.md` and `summary.json`:
//! per run setting the final return and the area under the curve (the mean return over
//! training) as mean, sample std, 95% t-interval and IQM; each regularizer against a baseline
//! (`--baseline`, default `shannon`) at the same env and lambda; and the best lambda per
//! regularizer. Read from the `config.json` and `eval.csv` of every run directory under
//! `RUNS_DIR` (`runs.rs` documents the minimal format, in which other programs' runs can be
//! written too);
//! with `--curve train` the same from the training episodes' returns (`metrics.csv`) into
//! `*-train.*` files. Statistics after Agarwal et al. 2021 (rliable) and Welch 1947; see
//! [`crate::stats`].

mod band;
mod budgets;
mod claims;
mod curves;
#[cfg(test)]
mod error_rate;
mod group;
mod lambda;
mod numerics;
mod runs;
mod settings_mix;
mod summary;
mod tables;

use crate::chart::draw;
use anyhow::{bail, Context, Result};
pub use band::Band;
pub use claims::ClaimSet;
use group::{group, Group};
pub use runs::Curve;
use std::path::{Path, PathBuf};
use summary::Summary;

/// The baseline regularizer when `--baseline` is not given: SAC's entropy.
pub const DEFAULT_BASELINE: &str = "shannon";

/// The options of `rac-train plot`.
#[derive(Debug, Clone, clap::Args)]
pub struct PlotArgs {
    /// A directory holding run directories (each with config.json and eval.csv).
    pub runs_dir: PathBuf,
    /// Where curves.png, curves.svg, summary.md and summary.json go (default: RUNS_DIR).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Trailing moving average over this many evaluations before averaging seeds (1: none).
    #[arg(long, default_value_t = 1, value_parser = crate::spec::positive_count)]
    pub smooth: usize,
    /// Leave out runs whose last evaluation is before this step (unfinished runs).
    #[arg(long, default_value_t = 0)]
    pub min_steps: usize,
    /// `eval`: the greedy evaluations (eval.csv); `train`: the training episodes' returns
    /// averaged per eval_every steps (metrics.csv), into curves-train.png, summary-train.md;
    /// `paper`: the paper's MuJoCo figures' curve (each episode's return, a 30-episode
    /// trailing mean, read every eval_every steps; with `--band std`, the paper's figure),
    /// into curves-paper.png, summary-paper.md.
    #[arg(long, value_enum, default_value_t = Curve::Eval)]
    pub curve: Curve,
    /// The regularizer every other one is compared with at the same env and lambda (a `reg`
    /// of the runs' config.json, e.g. `sb3-sac` for Stable-Baselines3 runs) (default: shannon).
    #[arg(long)]
    pub baseline: Option<String>,
    /// The shaded band of the curves: `ci`, the 95% Student-t interval of the mean;
    /// `std`, +- one sample standard deviation over seeds.
    #[arg(long, value_enum, default_value_t = Band::Ci)]
    pub band: Band,
    /// Split each regularizer's runs by the value of this setting of their config.json (e.g.
    /// `update_order`, `lr`): the groups are labelled `reg[KEY=VALUE]`, and `--baseline` takes
    /// such a label, e.g. `--split update_order --baseline 'shannon[update_order=side-by-side]'`.
    #[arg(long)]
    pub split: Option<String>,
    /// Average and compare runs whose numerics (`numerics.json`: the code version and kernels
    /// that computed them) differ, instead of refusing; every affected row says so.
    #[arg(long)]
    pub allow_mixed_numerics: bool,
    /// Also answer these claims from the runs, into summary-claims.json and summary-claims.md
    /// (`paper`: the paper's MuJoCo claims of Section 5.3 and Appendix H.3, on the paper's
    /// training curve; needs `--curve paper`).
    #[arg(long, value_enum)]
    pub claims: Option<ClaimSet>,
}

/// Writes `curves.png`, `curves.svg`, `summary.md` and `summary.json` into `--out` (default:
/// the runs directory) and prints the tables (`curves-train.png`, ... for [`Curve::Train`]).
/// Runs that reached no step at or after `--min-steps` ([`runs::Run::reached`]: unfinished ones) are
/// left out and named on stderr; a finished run counts at its last step even when its last
/// training episode ended before it (`--curve train`). A `--baseline` that no run has is an
/// error; the default one missing is a note on stderr (no comparisons).
pub fn plot(args: &PlotArgs) -> Result<()> {
    let (runs_dir, curve) = (args.runs_dir.as_path(), args.curve);
    if args.claims.is_some() && curve != Curve::Paper {
        bail!(
            "--claims answers the paper's claims on the paper's training curve: add --curve paper"
        );
    }
    let (runs, unfinished): (Vec<_>, Vec<_>) =
        runs::find_runs(runs_dir, curve, args.split.as_deref())?
            .into_iter()
            .partition(|r| counted(r, args.min_steps));
    for r in &unfinished {
        let why = if r.eval.is_empty() {
            match curve {
                runs::Curve::Eval => "no evaluation in its eval.csv yet".to_string(),
                _ => "no finished training episode in its metrics.csv yet".to_string(),
            }
        } else {
            format!(
                "run up to step {} < --min-steps {}",
                r.reached(),
                args.min_steps
            )
        };
        crate::note!(
            "left out ({why}): {} {} lambda={} seed {}",
            r.config.env,
            r.config.reg,
            r.lambda_label(),
            r.config.seed
        );
    }
    if runs.is_empty() {
        bail!(
            "no runs under {} (a run directory holds config.json and eval.csv; pass the --run-dir parent; {} left out, each named above)",
            runs_dir.display(),
            unfinished.len()
        );
    }
    let groups = group(&runs);
    check_duplicates(&groups)?;
    let baseline = args.baseline.as_deref().unwrap_or(DEFAULT_BASELINE);
    check_baseline(&groups, baseline, args.baseline.is_some(), runs_dir)?;
    numerics::check(&groups, baseline, args.allow_mixed_numerics)?;
    let out = args.out.as_deref().unwrap_or(runs_dir);
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let suffix = curve.file_suffix();
    let mut wrote = Vec::new();
    let title = format!("learning curves ({})", runs_dir.display());
    let (panels, cols) = curves::panels(&groups, args.smooth, curve, args.band);
    for ext in ["png", "svg"] {
        let name = format!("curves{suffix}.{ext}");
        draw(&out.join(&name), &title, &panels, cols)?;
        wrote.push(name);
    }
    if let Some(panels) = lambda::panels(&groups, curve.label(), args.band) {
        let title = format!("lambda sensitivity ({})", runs_dir.display());
        for ext in ["png", "svg"] {
            let name = format!("lambda{suffix}.{ext}");
            draw(&out.join(&name), &title, &panels, 2)?;
            wrote.push(name);
        }
    }
    let summary = Summary::of(&groups, baseline, curve);
    let mut text = format!(
        "{}\n{}\n{}",
        tables::groups_table(&summary, &groups, curve.label()),
        tables::comparisons_table(&summary),
        lambda::best_table(&groups)
    );
    let notes = budgets::behind(&runs)
        .into_iter()
        .chain(settings_mix::notes(
            &groups,
            baseline,
            args.split.as_deref(),
        ));
    for note in notes {
        crate::note!("note: {note}");
        text.push_str(&format!("\nNote: {note}\n"));
    }
    let md = format!("summary{suffix}.md");
    let json = format!("summary{suffix}.json");
    std::fs::write(out.join(&md), &text)?;
    std::fs::write(
        out.join(&json),
        serde_json::to_string_pretty(&summary)? + "\n",
    )?;
    crate::out::stdout(&text)?;
    if args.claims.is_some() {
        let eval = runs::find_runs(runs_dir, Curve::Eval, args.split.as_deref())?;
        let eval: Vec<_> = eval
            .into_iter()
            .filter(|r| counted(r, args.min_steps))
            .collect();
        let eval_groups = group(&eval);
        let claims =
            claims::Claims::paper(&groups, &Summary::of(&eval_groups, baseline, Curve::Eval));
        std::fs::write(out.join("summary-claims.md"), claims.markdown())?;
        std::fs::write(
            out.join("summary-claims.json"),
            serde_json::to_string_pretty(&claims)? + "\n",
        )?;
        wrote.push("summary-claims.md, summary-claims.json".into());
    }
    crate::note!(
        "wrote {}/{}, {md} and {json} ({} runs)",
        out.display(),
        wrote.join(", "),
        runs.len()
    );
    Ok(())
}

/// Whether a run takes part: it has a curve, and it reached `min_steps` or ended on a
/// non-finite loss before (a diverged run is a finished outcome of its setting, its value the
/// last point before the divergence, and leaving it out would hide the failures: a setting that
/// diverges in 2 of 5 seeds would be summarized by the 3 that did not).
fn counted(r: &runs::Run, min_steps: usize) -> bool {
    !r.eval.is_empty() && (r.reached() >= min_steps || r.diverged_after().is_some())
}

/// Refuses a group with two runs of one seed (copies of a run, or a run trained twice into two
/// folders): counted as two seeds they would shrink every interval of the group.
fn check_duplicates(groups: &[Group]) -> Result<()> {
    for g in groups {
        for w in g.runs.windows(2) {
            if w[0].config.seed == w[1].config.seed {
                bail!(
                    "{} {} lambda={} has two runs of seed {}: {} and {} (a copy of one run, or \
                     one setting trained twice); keep one of them, or plot the folders apart",
                    g.env,
                    g.reg,
                    g.lambda,
                    w[0].config.seed,
                    w[0].dir.display(),
                    w[1].dir.display()
                );
            }
        }
    }
    Ok(())
}

/// A baseline no group has: an error if the user named it, else a note on stderr.
fn check_baseline(groups: &[Group], baseline: &str, explicit: bool, dir: &Path) -> Result<()> {
    if groups.iter().any(|g| g.reg == baseline) {
        return Ok(());
    }
    let mut regs: Vec<&str> = groups.iter().map(|g| g.reg.as_str()).collect();
    regs.sort();
    regs.dedup();
    let regs = regs.join(", ");
    if explicit {
        bail!(
            "--baseline {baseline}: no run under {} has reg = \"{baseline}\"; the regularizers present: {regs}",
            dir.display()
        );
    }
    crate::note!(
        "no comparisons: no {baseline} runs (the default --baseline) under {}; pass --baseline with one of: {regs}",
        dir.display()
    );
    Ok(())
}
