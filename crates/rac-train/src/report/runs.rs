//! Finding finished (or running) training runs under a directory and reading their logs:
//! `config.json`, `eval.csv` (or the `rollout/ep_return` rows of `metrics.csv`) and the
//! `perf/sps` rows of `perf.csv` (of `metrics.csv` in runs written before `perf.csv` existed).
//!
//! A run directory need not come from rac: a script that writes another library's run (a
//! Stable-Baselines3 SAC, say, as `"reg": "sb3-sac"`) in this format is read the same way, and
//! compared with rac's runs at the same env and lambda. What the reader needs:
//!
//! - `config.json`: an object with `env` (string), `reg` (string), `lambda` (a number, or
//!   `"auto"`; a number written as a string is read as that number) and `seed` (an integer),
//!   e.g. `{"env": "Hopper", "reg": "sb3-sac", "lambda": 0.1, "seed": 0}`. Optional:
//!   `eval_every` (default 5000; only `--curve train` uses it). Every other key is ignored.
//! - `eval.csv`: a header line, then `step,mean_return[,...]` rows in increasing step order,
//!   each with the header's number of fields and its line end (a last row without one is being
//!   written, or was cut mid-write, and is left out with a note).
//! - Optional: `perf.csv` or `metrics.csv`, either also as a gzip-compressed `*.csv.gz`
//!   (`step,tag,value` rows: `perf/sps` gives steps/s,
//!   `rollout/ep_return` the `--curve train` curve) and `finished.json` (a run that stopped
//!   on a non-finite loss). Without them steps/s is `-` and the run counts as not diverged.
//! - Optional: `numerics.json`, `{"numerics": "PROGRAM-VERSION/KERNELS", ...}`: what computed
//!   the run's numbers (`crate::train::checkpoint::numerics`); without it the run's numerics are
//!   `unrecorded`.

use crate::train::{read_finished, Finished, Reason};
use anyhow::{Context, Result};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Which learning curve is read from a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Curve {
    /// The greedy evaluations of `eval.csv`.
    Eval,
    /// The training episodes' returns (`rollout/ep_return` in `metrics.csv`; whole games for
    /// Atari), averaged over windows of `eval_every` env steps: the paper's Atari figures plot
    /// this "score during training".
    Train,
    /// The paper's form of its MuJoCo figures (Figure 2 / Figure 5: "the total average return
    /// of rollouts during training ... smoothed with 30 windows", one standard deviation
    /// shaded): each training episode's return, a trailing moving average over
    /// [`PAPER_WINDOW`] episodes, read every `eval_every` env steps (the average as of the
    /// last episode ended by then). Drawn with `--band std`, it is the paper's figure.
    Paper,
}

/// The episodes of the moving average of [`Curve::Paper`] (the paper's "30 windows").
pub const PAPER_WINDOW: usize = 30;

impl Curve {
    /// What the curve's values are, for axes and tables.
    pub fn label(self) -> &'static str {
        match self {
            Curve::Eval => "greedy eval return",
            Curve::Train => "training episode return",
            Curve::Paper => "training return (30-episode average)",
        }
    }
    /// Appended to the output file names (`curves-train.png`, `summary-train.md`).
    pub fn file_suffix(self) -> &'static str {
        match self {
            Curve::Eval => "",
            Curve::Train => "-train",
            Curve::Paper => "-paper",
        }
    }
}

/// What a report reads of a run's `config.json` (see the module doc); unknown keys ignored.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct RunInfo {
    pub env: String,
    pub reg: String,
    /// A number, `"auto"`, or a number as a string.
    pub lambda: serde_json::Value,
    pub seed: u64,
    /// Env steps per window of the `--curve train` curve.
    #[serde(default = "default_eval_every")]
    pub eval_every: usize,
}

fn default_eval_every() -> usize {
    5000
}

impl RunInfo {
    /// Reads `DIR/config.json`.
    pub fn from_run_dir(dir: &Path) -> Result<Self> {
        let path = dir.join("config.json");
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        serde_json::from_str(&text).with_context(|| {
            format!(
                "{} is not a run config (want at least {{\"env\": \"Hopper\", \"reg\": \"shannon\", \"lambda\": 0.1, \"seed\": 0}})",
                path.display()
            )
        })
    }
}

/// One run: its config and its learning curve.
pub struct Run {
    pub config: RunInfo,
    /// `(step, mean_return)`: the rows of `eval.csv`, or the training returns by window.
    pub eval: Vec<(usize, f64)>,
    /// The last `perf/sps` of `perf.csv` or `metrics.csv` (the loop's steps/s), if logged.
    pub sps: Option<f64>,
    /// The run's `finished.json`, if it has one (a run still under way has none).
    pub finished: Option<Finished>,
    /// The `numerics` of its `numerics.json` (`crate::train::checkpoint::numerics`), if it has one.
    pub numerics: Option<String>,
    /// The settings that define the run (`fixed_on_resume` in the settings table) other than
    /// env, reg, lambda and seed, as its `config.json` records them (a key it lacks is not
    /// here): what two runs of one comparison must share ([`super::settings_mix`]).
    pub settings: std::collections::BTreeMap<String, String>,
    /// Its directory.
    pub dir: PathBuf,
}

impl Run {
    /// The lambda as the shortest decimal that reads back as the same f64 (`0.1`, `1` for
    /// `1.0`, so that a run written by another program with `"lambda": 1.0` or `"1"` groups
    /// with rac's `1`), `auto` for `"auto"`, or any other string as written.
    pub fn lambda_label(&self) -> String {
        lambda_label(&self.config.lambda)
    }

    /// The last step the run is known to have reached: its curve's last point, or the step of
    /// its `finished.json` where that is later. The two differ on `--curve train` when the last
    /// training episode was still playing at the end (a MinAtar Seaquest policy that stays at
    /// the surface plays episodes of 20k+ steps): the run finished, its curve ends earlier.
    pub fn reached(&self) -> usize {
        let last = self.eval.last().map_or(0, |e| e.0);
        last.max(self.finished.map_or(0, |f| f.step))
    }

    /// `Some(step)` if `finished.json` says the run stopped on a non-finite loss after `step`.
    pub fn diverged_after(&self) -> Option<usize> {
        self.finished
            .filter(|f| f.reason == Reason::NonFinite)
            .map(|f| f.step)
    }
}

/// See [`Run::lambda_label`].
fn lambda_label(lambda: &serde_json::Value) -> String {
    let number = match lambda {
        serde_json::Value::Number(n) => n.as_f64(),
        serde_json::Value::String(s) => s.trim().parse::<f64>().ok(),
        _ => None,
    };
    match (number, lambda) {
        (Some(v), _) => format!("{v}"),
        (None, serde_json::Value::String(s)) => s.trim().to_string(),
        (None, other) => other.to_string(),
    }
}

/// Every run directory (one with `config.json` and `eval.csv`) under `root`, sorted by path,
/// with the `curve` asked for. With `split = Some(KEY)` each run's `reg` is labelled with its
/// value of the setting KEY, `reg[KEY=VALUE]`, so that runs of one regularizer that differ in
/// KEY form groups of their own (a run whose config.json lacks KEY has rac's default for it).
pub fn find_runs(root: &Path, curve: Curve, split: Option<&str>) -> Result<Vec<Run>> {
    let mut dirs = Vec::new();
    collect(root, &mut dirs, &mut std::collections::HashSet::new())
        .with_context(|| format!("cannot read the runs directory {}", root.display()))?;
    dirs.sort();
    dirs.into_iter()
        .map(|d| {
            let mut run = read_run(&d, curve)?;
            if let Some(key) = split {
                let value = setting_of(&d, key)?;
                run.config.reg = format!("{}[{key}={value}]", run.config.reg);
            }
            Ok(run)
        })
        .collect()
}

/// The value of setting `key` in `DIR/config.json` (rac's default where the file lacks it; an
/// error for a key that is neither there nor a rac setting), as the label shows it.
fn setting_of(dir: &Path, key: &str) -> Result<String> {
    let (path, saved) = saved_config(dir)?;
    let format = match saved.as_object() {
        Some(map) => {
            crate::train::saved_config_format(map).with_context(|| format!("{}", path.display()))?
        }
        None => 1,
    };
    let value = match saved.get(key) {
        Some(v) => v.clone(),
        None => match crate::train::absent_config_value(format, key) {
            Some(v) => v,
            None => serde_json::to_value(crate::train::RunConfig::default())?
                .get(key)
                .cloned()
                .with_context(|| {
                    format!(
                        "--split {key}: {} has no `{key}` and it is not a rac setting",
                        path.display()
                    )
                })?,
        },
    };
    Ok(label(value))
}

/// A setting's value as a label shows it: a string bare, anything else as JSON.
fn label(value: serde_json::Value) -> String {
    match value {
        serde_json::Value::String(s) => s,
        other => other.to_string(),
    }
}

/// `DIR/config.json`'s path and its JSON.
fn saved_config(dir: &Path) -> Result<(PathBuf, serde_json::Value)> {
    let path = dir.join("config.json");
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    let saved =
        serde_json::from_str(&text).with_context(|| format!("{} is not JSON", path.display()))?;
    Ok((path, saved))
}

/// The settings of the automatic lambda, which a run of a fixed lambda records but does not use.
const AUTO_LAMBDA_ONLY: [&str; 3] = ["lambda_init", "lambda_target", "target_kappa"];

/// [`Run::settings`] of the run in `dir` (the automatic lambda's only where lambda is `auto`).
fn defining_settings(dir: &Path) -> Result<std::collections::BTreeMap<String, String>> {
    let (_, saved) = saved_config(dir)?;
    let auto = saved.get("lambda").and_then(|l| l.as_str()) == Some("auto");
    Ok(crate::train::SETTINGS
        .iter()
        .filter(|s| s.fixed_on_resume && !["env", "reg", "lambda", "seed"].contains(&s.key))
        .filter(|s| auto || !AUTO_LAMBDA_ONLY.contains(&s.key))
        .filter_map(|s| Some((s.key.to_string(), label(saved.get(s.key)?.clone()))))
        .collect())
}

/// The run directories under `dir`, depth first in name order. Symlinks are followed (committed
/// studies link runs of other studies), each real directory once, so a symlink loop ends.
fn collect(
    dir: &Path,
    out: &mut Vec<PathBuf>,
    seen: &mut std::collections::HashSet<PathBuf>,
) -> std::io::Result<()> {
    if !seen.insert(dir.canonicalize()?) {
        return Ok(());
    }
    if dir.join("config.json").is_file() && dir.join("eval.csv").is_file() {
        out.push(dir.to_path_buf());
        return Ok(());
    }
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)?
        .map(|e| e.map(|e| e.path()))
        .collect::<std::io::Result<_>>()?;
    entries.sort();
    for path in entries {
        if path.is_dir() {
            collect(&path, out, seen)?;
        }
    }
    Ok(())
}

fn read_run(dir: &Path, curve: Curve) -> Result<Run> {
    let config = RunInfo::from_run_dir(dir)?;
    let metrics_path = dir.join("metrics.csv");
    let metrics = read_log(&metrics_path)?;
    let eval = match (curve, &metrics) {
        (Curve::Eval, _) => read_eval(&dir.join("eval.csv"))?,
        (Curve::Train, Some(text)) => read_train(text, &metrics_path, config.eval_every)?,
        (Curve::Paper, Some(text)) => read_paper(text, &metrics_path, config.eval_every)?,
        (Curve::Train | Curve::Paper, None) => anyhow::bail!(
            "cannot read {} (--curve train reads the training episodes from it)",
            metrics_path.display()
        ),
    };
    // perf.csv since the wall-clock rows left metrics.csv; metrics.csv in older runs.
    let perf = read_log(&dir.join("perf.csv"))?;
    let sps = [perf.as_deref(), metrics.as_deref()]
        .into_iter()
        .flatten()
        .find_map(|m| {
            m.lines()
                .rev()
                .filter_map(|l| l.split_once(",perf/sps,"))
                .find_map(|(_, v)| v.parse::<f64>().ok())
        });
    Ok(Run {
        config,
        eval,
        sps,
        finished: read_finished(dir),
        numerics: crate::train::checkpoint::numerics::read(dir)?.map(|p| p.numerics),
        settings: defining_settings(dir)?,
        dir: dir.to_path_buf(),
    })
}

/// A run's log `path` (`metrics.csv`, `perf.csv`), or its gzip-compressed `path.gz` (the form
/// committed studies keep, see `scripts/commit_results.py`) where `path` is absent; `None`
/// where neither is there, an error naming the file where one cannot be read.
fn read_log(path: &Path) -> Result<Option<String>> {
    if path.exists() {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        return Ok(Some(whole_rows(text, path)));
    }
    let gz = path.with_extension("csv.gz");
    if !gz.exists() {
        return Ok(None);
    }
    let file = std::fs::File::open(&gz).with_context(|| format!("cannot read {}", gz.display()))?;
    let mut text = String::new();
    std::io::Read::read_to_string(&mut flate2::read::GzDecoder::new(file), &mut text)
        .with_context(|| format!("cannot read {} (not gzip-compressed text?)", gz.display()))?;
    Ok(Some(whole_rows(text, &gz)))
}

/// `text` without a last row that lacks its line end: the run is writing it, or was cut while
/// writing it (a full disk, a kill), so that its numbers may be cut short; it is left out with a
/// note, never read as a value.
fn whole_rows(mut text: String, path: &Path) -> String {
    if text.is_empty() || text.ends_with('\n') {
        return text;
    }
    let end = text.rfind('\n').map_or(0, |e| e + 1);
    crate::note!(
        "{}: its last row `{}` has no line end (being written, or cut mid-write): left out",
        path.display(),
        &text[end..]
    );
    text.truncate(end);
    text
}

/// The `(step, mean_return)` rows of an `eval.csv`.
fn read_eval(path: &Path) -> Result<Vec<(usize, f64)>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let text = whole_rows(text, path);
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default();
    let fields = header.split(',').count();
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|line| {
            if line.split(',').count() != fields {
                anyhow::bail!(
                    "{}: row `{line}` has {} fields, its header `{header}` {fields}: the file \
                     is damaged; mend or delete that row",
                    path.display(),
                    line.split(',').count()
                );
            }
            let mut f = line.split(',');
            let step = f.next().and_then(|s| s.parse().ok());
            let ret = f.next().and_then(|s| s.parse().ok());
            step.zip(ret).with_context(|| {
                format!(
                    "{}: bad row `{line}` (want step,mean_return,std_return)",
                    path.display()
                )
            })
        })
        .collect()
}

/// The training episodes' returns of a `metrics.csv` (`step,rollout/ep_return,value` rows),
/// averaged over the windows `(k w - w, k w]` of `w = window` env steps and placed at `k w`;
/// windows without a finished episode are left out. `text` is the file's contents, `path` names
/// it in errors.
fn read_train(text: &str, path: &Path, window: usize) -> Result<Vec<(usize, f64)>> {
    let window = window.max(1);
    let mut sums: std::collections::BTreeMap<usize, (f64, usize)> = Default::default();
    for (step, value) in episodes(text, path)? {
        let end = step.div_ceil(window).max(1) * window;
        let entry = sums.entry(end).or_default();
        entry.0 += value;
        entry.1 += 1;
    }
    Ok(sums
        .into_iter()
        .map(|(end, (sum, n))| (end, sum / n as f64))
        .collect())
}

/// The `(step, return)` of every `rollout/ep_return` row of a `metrics.csv`, in file order.
fn episodes(text: &str, path: &Path) -> Result<Vec<(usize, f64)>> {
    text.lines()
        .filter_map(|line| line.split_once(",rollout/ep_return,").map(|p| (line, p)))
        .map(
            |(line, (step, value))| match (step.parse::<usize>(), value.parse::<f64>()) {
                (Ok(step), Ok(value)) => Ok((step, value)),
                _ => anyhow::bail!(
                    "{}: bad row `{line}` (want step,rollout/ep_return,value)",
                    path.display()
                ),
            },
        )
        .collect()
}

/// [`Curve::Paper`]: the trailing mean of the last [`PAPER_WINDOW`] training episodes (fewer at
/// the start), read at `k w` (`w = window` env steps) as of the last episode that ended at or
/// before it; window ends before the first episode are left out.
fn read_paper(text: &str, path: &Path, window: usize) -> Result<Vec<(usize, f64)>> {
    let window = window.max(1);
    let episodes = episodes(text, path)?;
    let mut out: Vec<(usize, f64)> = Vec::new();
    for (i, &(step, _)) in episodes.iter().enumerate() {
        let recent = &episodes[i + 1 - (i + 1).min(PAPER_WINDOW)..=i];
        let mean = recent.iter().map(|e| e.1).sum::<f64>() / recent.len() as f64;
        let end = step.div_ceil(window).max(1) * window;
        // Later episodes ending in the same window overwrite the earlier ones' reading.
        match out.last_mut() {
            Some(last) if last.0 == end => last.1 = mean,
            _ => out.push((end, mean)),
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_curve_is_a_thirty_episode_trailing_mean_read_per_window() {
        // 40 episodes ending at steps 10, 20, .., 400 with returns 1..=40; windows of 100.
        let mut text = String::from("step,tag,value\n");
        for k in 1..=40 {
            text.push_str(&format!(
                "{},rollout/ep_return,{k}\n{},rollout/ep_length,10\n",
                10 * k,
                10 * k
            ));
        }
        let got = read_paper(&text, Path::new("m.csv"), 100).unwrap();
        // At 100: episodes 1..10, mean 5.5; at 200: 1..20, 10.5; at 300: 1..30, 15.5; at 400:
        // the last 30 (11..40), 25.5.
        assert_eq!(got, vec![(100, 5.5), (200, 10.5), (300, 15.5), (400, 25.5)]);
        // A window with no episode ending in it has no point (the first episode ends at 250).
        let got = read_paper("250,rollout/ep_return,4\n", Path::new("m.csv"), 100).unwrap();
        assert_eq!(got, vec![(300, 4.0)]);
    }

    #[test]
    fn a_run_of_another_program_needs_env_reg_lambda_and_seed_only() {
        let dir = crate::scratch::Scratch::new("report-runs-sb3");
        std::fs::write(
            dir.join("config.json"),
            r#"{"env": "Hopper", "reg": "sb3-sac", "lambda": 0.1, "seed": 3,
                "algo": "stable_baselines3.SAC", "ent_coef": 0.1, "device": "cuda"}"#,
        )
        .unwrap();
        std::fs::write(
            dir.join("eval.csv"),
            "step,mean_return\n5000,12.5\n10000,30\n",
        )
        .unwrap();
        let run = read_run(&dir, Curve::Eval).unwrap();
        // A row of fewer fields than the header is an error naming it; a last row without its
        // line end (cut mid-write) is left out.
        std::fs::write(dir.join("eval.csv"), "step,mean_return\n5000,12.5\n10000\n").unwrap();
        let err = format!("{:#}", read_run(&dir, Curve::Eval).err().unwrap());
        assert!(err.contains("row `10000` has 1 fields"), "{err}");
        std::fs::write(dir.join("eval.csv"), "step,mean_return\n5000,12.5\n10000,3").unwrap();
        assert_eq!(
            read_run(&dir, Curve::Eval).unwrap().eval,
            vec![(5000, 12.5)]
        );
        std::fs::write(
            dir.join("metrics.csv"),
            "step,tag,value\n10,rollout/ep_return,4\n90,rollout/ep_return,1",
        )
        .unwrap();
        assert_eq!(
            read_run(&dir, Curve::Train).unwrap().eval,
            vec![(5000, 4.0)]
        );
        std::fs::remove_file(dir.join("metrics.csv")).unwrap();
        std::fs::write(
            dir.join("eval.csv"),
            "step,mean_return\n5000,12.5\n10000,30\n",
        )
        .unwrap();
        let split = find_runs(&dir, Curve::Eval, Some("update_order")).unwrap();
        assert_eq!(
            split[0].config.reg,
            format!("{}[update_order=side-by-side]", run.config.reg)
        );
        assert!(find_runs(&dir, Curve::Eval, Some("colour")).is_err());
        assert_eq!((run.config.env.as_str(), run.config.seed), ("Hopper", 3));
        assert_eq!(run.lambda_label(), "0.1");
        assert_eq!(run.eval, vec![(5000, 12.5), (10000, 30.0)]);
        assert_eq!((run.sps, run.diverged_after()), (None, None));
        assert_eq!((run.finished, run.reached()), (None, 10000));
        // A key the reader needs is named in the error.
        std::fs::write(
            dir.join("config.json"),
            r#"{"env": "Hopper", "reg": "x", "seed": 0}"#,
        )
        .unwrap();
        let err = format!("{:#}", read_run(&dir, Curve::Eval).err().unwrap());
        assert!(err.contains("missing field `lambda`"), "{err}");
    }

    #[test]
    fn lambda_labels_agree_across_writers() {
        let label = |text: &str| lambda_label(&serde_json::from_str(text).unwrap());
        assert_eq!([label("0.1"), label("\"0.1\""), label("0.10")], ["0.1"; 3]);
        assert_eq!([label("1.0"), label("1"), label("\"1\"")], ["1"; 3]);
        assert_eq!([label("0.01"), label("1e-2")], ["0.01"; 2]);
        assert_eq!(label("\"auto\""), "auto");
    }

    #[test]
    fn a_finished_run_reaches_its_last_step_when_its_last_episode_ended_before() {
        let dir = crate::scratch::Scratch::new("report-runs-reached");
        std::fs::write(
            dir.join("config.json"),
            r#"{"env": "MinAtar/Seaquest", "reg": "cos", "lambda": 0.01, "seed": 3,
                "eval_every": 100}"#,
        )
        .unwrap();
        std::fs::write(dir.join("eval.csv"), "step,mean_return\n100,0\n500,0\n").unwrap();
        // The last training episode ended at 301; the one after it was still playing at 500.
        std::fs::write(
            dir.join("metrics.csv"),
            "step,tag,value\n150,rollout/ep_return,1\n301,rollout/ep_return,2\n",
        )
        .unwrap();
        let train = read_run(&dir, Curve::Train).unwrap();
        assert_eq!(train.eval, vec![(200, 1.0), (400, 2.0)]);
        assert_eq!((train.finished, train.reached()), (None, 400));
        std::fs::write(
            dir.join("finished.json"),
            r#"{"step":500,"reason":"total_steps"}"#,
        )
        .unwrap();
        let train = read_run(&dir, Curve::Train).unwrap();
        assert_eq!(train.reached(), 500);
        assert_eq!(train.diverged_after(), None);
        assert_eq!(read_run(&dir, Curve::Eval).unwrap().reached(), 500);
    }

    #[test]
    fn training_returns_are_averaged_per_window_ending_at_its_last_step() {
        let path = Path::new("run/metrics.csv");
        let text = "step,tag,value\n16,rollout/ep_return,1\n16,rollout/ep_length,16\n\
             100,rollout/ep_return,3\n101,rollout/ep_return,10\n250,train/q_mean,7\n\
             350,rollout/ep_return,-4\n";
        // Windows of 100: (0, 100] holds 1 and 3, (100, 200] holds 10, (300, 400] holds -4.
        assert_eq!(
            read_train(text, path, 100).unwrap(),
            vec![(100, 2.0), (200, 10.0), (400, -4.0)]
        );
        let bad = "step,tag,value\n5,rollout/ep_return,oops\n";
        let err = read_train(bad, path, 100).unwrap_err().to_string();
        assert!(
            err.contains("run/metrics.csv: bad row `5,rollout/ep_return,oops`"),
            "{err}"
        );
    }
}
