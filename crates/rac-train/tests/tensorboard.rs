//! A short real training run writes a TensorBoard event file that TensorBoard itself reads back
//! with the same scalars as the run's CSV files.
//!
//! The run is the real binary (`rac-train` is a binary crate, so its `Logger` cannot be imported
//! here). The event file is read with TensorBoard's `EventAccumulator` from the reference venv
//! (`tests/reference/read_tensorboard.py`, which prints `{tag: [[step, value], ...]}`); without
//! the venv that part fails with the setup command (`RAC_SKIP_REFERENCE=1` skips it, saying so).

#[path = "../../../tests/support/reference_python.rs"]
mod reference_python;

use reference_python::{python_or_skip, repo_root};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// `{tag: [(step, value)]}`; a value is `None` where it is not finite.
type Scalars = BTreeMap<String, Vec<(usize, Option<f64>)>>;

/// `metrics.csv` and `perf.csv` (`step,tag,value`) as `Scalars`, in file order.
fn metrics_csv(dir: &Path) -> Scalars {
    let mut out = Scalars::new();
    for file in ["metrics.csv", "perf.csv"] {
        let text = std::fs::read_to_string(dir.join(file)).expect("the CSV was written");
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("step,tag,value"));
        read_rows(lines, &mut out);
    }
    out
}

/// Adds `step,tag,value` rows to `out`.
fn read_rows<'a>(lines: impl Iterator<Item = &'a str>, out: &mut Scalars) {
    for line in lines {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields.len(), 3, "metrics.csv: {line}");
        let value: f64 = fields[2]
            .parse()
            .unwrap_or_else(|e| panic!("metrics.csv: {line}: {e}"));
        out.entry(fields[1].to_string()).or_default().push((
            fields[0].parse().unwrap(),
            value.is_finite().then_some(value),
        ));
    }
}

/// `eval.csv` (`step,mean_return,std_return`) as `(step, mean_return)` rows.
fn eval_csv(dir: &Path) -> Vec<(usize, f64)> {
    let text = std::fs::read_to_string(dir.join("eval.csv")).expect("eval.csv was written");
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("step,mean_return,std_return"));
    lines
        .map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            (fields[0].parse().unwrap(), fields[1].parse().unwrap())
        })
        .collect()
}

fn event_files(dir: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("events.out.tfevents.")
        })
        .collect()
}

/// Both values as the f32 TensorBoard stores (`None` for a non-finite value on either side).
fn same_f32(tb: Option<f64>, csv: Option<f64>) -> bool {
    match (tb, csv) {
        (Some(a), Some(b)) => a as f32 == b as f32,
        // A finite f64 beyond f32::MAX is ±inf in TensorBoard.
        (None, Some(b)) => !(b as f32).is_finite(),
        (None, None) => true,
        (Some(_), None) => false,
    }
}

#[test]
fn a_training_run_writes_tensorboard_scalars_equal_to_its_csv_files() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("tb_run");
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_rac-train"))
        .args([
            "--env",
            "Pendulum",
            "--reg",
            "tsallis",
            "--lambda",
            "0.1",
            "--total-steps",
            "1200",
            "--learning-starts",
            "200",
            "--eval-every",
            "600",
            "--eval-episodes",
            "2",
            "--batch-size",
            "64",
            "--run-dir",
        ])
        .arg(&dir)
        .output()
        .expect("rac-train runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let files = event_files(&dir);
    assert_eq!(
        files.len(),
        1,
        "expected one TensorBoard event file in {}: {files:?}",
        dir.display()
    );

    let Some(python) = python_or_skip("tensorboard test (reading the event file back)") else {
        return;
    };
    let read = Command::new(python)
        .arg(repo_root().join("tests/reference/read_tensorboard.py"))
        .arg(&files[0])
        .output()
        .expect("the reference Python runs");
    assert!(
        read.status.success(),
        "read_tensorboard.py failed: {}",
        String::from_utf8_lossy(&read.stderr)
    );
    let tb: Scalars = serde_json::from_slice(&read.stdout)
        .expect("read_tensorboard.py prints {tag: [[step, value], ...]}");

    for tag in [
        "train/critic_loss",
        "eval/return",
        "rollout/ep_return",
        "perf/sps",
    ] {
        assert!(
            tb.get(tag).is_some_and(|v| !v.is_empty()),
            "{tag} missing from the event file; its tags: {:?}",
            tb.keys()
        );
    }

    // eval/return is eval.csv's mean_return, to f32 precision.
    let eval = eval_csv(&dir);
    let tb_eval = &tb["eval/return"];
    assert_eq!(
        tb_eval.len(),
        eval.len(),
        "eval/return: {tb_eval:?} vs eval.csv {eval:?}"
    );
    for (&(tb_step, tb_value), &(step, mean_return)) in tb_eval.iter().zip(&eval) {
        assert_eq!(
            tb_step, step,
            "eval/return steps: {tb_eval:?} vs eval.csv {eval:?}"
        );
        let tb_value =
            tb_value.unwrap_or_else(|| panic!("eval/return at step {step} is not finite"));
        let diff = (tb_value - mean_return).abs();
        assert!(diff <= 1e-3 * mean_return.abs(), "eval/return at step {step}: TensorBoard {tb_value} vs eval.csv {mean_return} (|diff| {diff:e}, relative tolerance 1e-3)");
    }

    // Every row of metrics.csv and perf.csv is in the event file, same tag, step and f32 value, in order.
    let csv = metrics_csv(&dir);
    assert_eq!(
        tb.keys().collect::<Vec<_>>(),
        csv.keys().collect::<Vec<_>>(),
        "tags: TensorBoard vs metrics.csv"
    );
    for (tag, rows) in &csv {
        let tb_rows = &tb[tag];
        assert_eq!(
            tb_rows.len(),
            rows.len(),
            "{tag}: {} events vs {} rows of metrics.csv",
            tb_rows.len(),
            rows.len()
        );
        for (&(tb_step, tb_value), &(step, value)) in tb_rows.iter().zip(rows) {
            assert!(
                tb_step == step && same_f32(tb_value, value),
                "{tag}: TensorBoard ({tb_step}, {tb_value:?}) vs metrics.csv ({step}, {value:?})"
            );
        }
    }
}
