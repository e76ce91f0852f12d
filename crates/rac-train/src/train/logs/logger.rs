//! The run logger: every scalar of a run goes to two sinks in the run directory, a CSV
//! (`step,tag,value`, one row per scalar: `metrics.csv`, or `perf.csv` for the wall-clock
//! `perf/` tags) and a TensorBoard event file (`events.out.tfevents.<secs>.<host>.<pid>.<n>`,
//! written by [`crate::train::logs::events`]), so that `tensorboard --logdir runs/` shows each run directory
//! as one run.
//!
//! Tags follow the workspace's metric names: `rollout/ep_return`, `rollout/ep_length`,
//! `eval/return`, `train/critic_loss`, `train/actor_loss`, `train/lambda`, `train/q_mean`,
//! `train/policy_sparsity`, `perf/sps`.
//!
//! Values:
//! - `metrics.csv` keeps the `f64` exactly (Rust's shortest round-trip formatting; `NaN`, `inf`,
//!   `-inf` for non-finite values, which pandas and numpy read back).
//! - TensorBoard stores `f32` only (`Summary.Value.simple_value`): the value is rounded to the
//!   nearest `f32`, and a finite value beyond `f32::MAX` becomes `±inf`. Non-finite values are
//!   written, not skipped: TensorBoard draws NaN and ±inf as triangle markers
//!   (tensorflow/tensorboard#4461), which is how a diverging run should look there. Skipping them
//!   would show a healthy curve that just stops.
//!
//! Both sinks are buffered; `flush()` writes them out (the loop flushes after every evaluation),
//! and every write error (a full disk, a removed directory) is an error naming the file, never a
//! panic.

use crate::train::logs::event_files::event_files;
use crate::train::logs::events::{EventWriter, EVENT_FILE_PREFIX};
use anyhow::{bail, Context, Result};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Writes each scalar to `RUN_DIR/metrics.csv` (or `perf.csv`) and to a TensorBoard event file
/// in `RUN_DIR`.
pub struct Logger {
    metrics: Rows,
    perf: Rows,
    tb: EventWriter<BufWriter<File>>,
    tb_path: PathBuf,
}

/// Tags under this prefix are wall-clock measurements (`perf/sps`: env steps per second since the
/// process started or resumed, random steps included, as SB3's `time/fps`;
/// `perf/checkpoint_seconds`):
/// they go to `perf.csv`, so that `metrics.csv` holds only what the seed decides and two runs of
/// one seed (or a run and its resumed copy) give equal files.
const PERF_PREFIX: &str = "perf/";

/// One `step,tag,value` CSV file of the run directory, buffered.
struct Rows {
    path: PathBuf,
    w: BufWriter<File>,
}

impl Rows {
    /// Creates `path` with its header, or with `append` continues it (a header if it is new).
    fn open(path: PathBuf, append: bool) -> Result<Self> {
        let fresh = !(append && path.exists());
        let file = std::fs::OpenOptions::new()
            .create(true)
            .write(true)
            .append(append)
            .truncate(!append)
            .open(&path)
            .with_context(|| format!("cannot open {}", path.display()))?;
        let mut rows = Rows {
            w: BufWriter::new(file),
            path,
        };
        if fresh {
            writeln!(rows.w, "step,tag,value").with_context(|| rows.cannot())?;
        }
        Ok(rows)
    }

    fn cannot(&self) -> String {
        format!("cannot write {}", self.path.display())
    }

    fn row(&mut self, step: usize, tag: &str, value: f64) -> Result<()> {
        writeln!(self.w, "{step},{tag},{value}").with_context(|| self.cannot())
    }

    fn flush(&mut self) -> Result<()> {
        self.w.flush().with_context(|| self.cannot())
    }
}

/// Creates a new event file in `run_dir` (a name no other file has) and its writer.
fn new_event_file(run_dir: &Path) -> Result<(EventWriter<BufWriter<File>>, PathBuf)> {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .map(|h| h.trim().replace(['/', '\\'], "_"))
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "localhost".into());
    for n in 0.. {
        let path = run_dir.join(format!(
            "{EVENT_FILE_PREFIX}{secs}.{host}.{}.{n}",
            std::process::id()
        ));
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
        {
            Ok(file) => {
                let writer = EventWriter::new(BufWriter::new(file))
                    .with_context(|| format!("cannot write {}", path.display()))?;
                return Ok((writer, path));
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e).with_context(|| format!("cannot create {}", path.display())),
        }
    }
    unreachable!("some event file name is free")
}

impl Logger {
    /// Creates `run_dir` if needed, `metrics.csv` and `perf.csv` (truncated, header
    /// `step,tag,value`) and a new event file. A `Logger` starts a fresh run: like the CSVs,
    /// which it truncates, it removes the event files an earlier run left directly in `run_dir`,
    /// so that TensorBoard does not draw two runs' curves on top of each other.
    pub fn new(run_dir: &Path) -> Result<Self> {
        std::fs::create_dir_all(run_dir)
            .with_context(|| format!("cannot create the run directory {}", run_dir.display()))?;
        remove_event_files(run_dir)?;
        Self::open(run_dir, false)
    }

    /// Continues a resumed run: appends to `metrics.csv` and `perf.csv` (each created with its
    /// header if missing) and adds a new event file beside the earlier ones (TensorBoard reads
    /// them as one run; the caller has cut them back to the checkpoint with
    /// [`crate::train::logs::event_files::cut_event_files`]).
    pub fn resume(run_dir: &Path) -> Result<Self> {
        Self::open(run_dir, true)
    }

    fn open(run_dir: &Path, append: bool) -> Result<Self> {
        let metrics = Rows::open(run_dir.join("metrics.csv"), append)?;
        let perf = Rows::open(run_dir.join("perf.csv"), append)?;
        let (tb, tb_path) = new_event_file(run_dir)?;
        Ok(Logger {
            metrics,
            perf,
            tb,
            tb_path,
        })
    }

    /// Logs `value` under `tag` at env step `step`: one row of `metrics.csv` (`perf.csv` for a
    /// `perf/` tag), one `f32` event in TensorBoard (see the module doc for the conversion and
    /// for non-finite values). A tag must be non-empty and hold no comma, quote or line break
    /// (it is a CSV field).
    pub fn scalar(&mut self, tag: &str, step: usize, value: f64) -> Result<()> {
        check_tag(tag)?;
        let rows = if tag.starts_with(PERF_PREFIX) {
            &mut self.perf
        } else {
            &mut self.metrics
        };
        rows.row(step, tag, value)?;
        self.tb
            .scalar(tag, step as u64, value as f32)
            .with_context(|| format!("cannot write {}", self.tb_path.display()))
    }

    /// Writes the buffered rows of the CSVs and the buffered events to disk.
    pub fn flush(&mut self) -> Result<()> {
        self.metrics.flush()?;
        self.perf.flush()?;
        self.tb
            .flush()
            .with_context(|| format!("cannot write {}", self.tb_path.display()))
    }
}

impl Drop for Logger {
    /// Flushes the CSVs and the event file (an error can only be reported, not returned: call
    /// `flush` first to handle it).
    fn drop(&mut self) {
        for rows in [&mut self.metrics, &mut self.perf] {
            if let Err(err) = rows.flush() {
                crate::note!("warning: {err:#}");
            }
        }
        if let Err(err) = self.tb.flush() {
            crate::note!("warning: cannot write {}: {err}", self.tb_path.display());
        }
    }
}

/// A tag is one CSV field without quoting: non-empty, no `,`, `"` or line break.
fn check_tag(tag: &str) -> Result<()> {
    if tag.is_empty() || tag.contains([',', '"', '\n', '\r']) {
        bail!("metric tag {tag:?} cannot be logged: a tag must be non-empty and hold no comma, quote or line break (tags look like train/critic_loss)");
    }
    Ok(())
}

/// Removes the files named `events.out.tfevents.*` directly in `dir`.
fn remove_event_files(dir: &Path) -> Result<()> {
    for path in event_files(dir)? {
        std::fs::remove_file(&path)
            .with_context(|| format!("cannot remove the old event file {}", path.display()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh, empty scratch directory for one test.
    fn scratch_dir(name: &str) -> crate::scratch::Scratch {
        crate::scratch::Scratch::new(&format!("logger-{name}"))
    }

    fn event_files(dir: &Path) -> Vec<PathBuf> {
        let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| {
                p.file_name()
                    .unwrap()
                    .to_str()
                    .unwrap()
                    .starts_with(EVENT_FILE_PREFIX)
            })
            .collect();
        files.sort();
        files
    }

    /// The payloads of a TFRecord file (`u64 len, u32 masked_crc(len), data, u32 masked_crc(data)`,
    /// little-endian), with both checksums checked.
    /// The data of every record, checking that the file is whole (every byte in a record
    /// whose two CRCs match).
    fn records(bytes: &[u8]) -> Vec<&[u8]> {
        let all = crate::train::logs::event_files::records(bytes);
        let whole: usize = all.iter().map(|r| r.len()).sum();
        assert_eq!(whole, bytes.len(), "a truncated or corrupt record");
        all.iter().map(|r| &r[12..r.len() - 4]).collect()
    }

    fn contains(haystack: &[u8], needle: &[u8]) -> bool {
        haystack.windows(needle.len()).any(|w| w == needle)
    }

    #[test]
    fn metrics_csv_holds_one_exact_row_per_scalar() {
        let dir = scratch_dir("csv");
        let mut log = Logger::new(&dir).unwrap();
        log.scalar("rollout/ep_return", 200, -1234.5).unwrap();
        log.scalar("rollout/ep_length", 200, 200.0).unwrap();
        log.scalar("train/critic_loss", 1000, 0.1).unwrap();
        log.scalar("train/lambda", 1000, 1e-7).unwrap();
        log.scalar("train/actor_loss", 1000, f64::NAN).unwrap();
        log.scalar("train/q_mean", 1000, f64::NEG_INFINITY).unwrap();
        log.scalar("perf/sps", 1000, 512.25).unwrap();
        log.flush().unwrap();
        let expected = "step,tag,value\n\
                        200,rollout/ep_return,-1234.5\n\
                        200,rollout/ep_length,200\n\
                        1000,train/critic_loss,0.1\n\
                        1000,train/lambda,0.0000001\n\
                        1000,train/actor_loss,NaN\n\
                        1000,train/q_mean,-inf\n";
        assert_eq!(
            std::fs::read_to_string(dir.join("metrics.csv")).unwrap(),
            expected
        );
        // Wall-clock measurements go to perf.csv.
        assert_eq!(
            std::fs::read_to_string(dir.join("perf.csv")).unwrap(),
            "step,tag,value\n1000,perf/sps,512.25\n"
        );
        // Rows written after the last flush reach the file when the logger is dropped.
        log.scalar("eval/return", 1200, -150.0).unwrap();
        drop(log);
        assert_eq!(
            std::fs::read_to_string(dir.join("metrics.csv")).unwrap(),
            format!("{expected}1200,eval/return,-150\n")
        );
    }

    #[test]
    fn the_event_file_holds_one_valid_record_per_scalar() {
        let dir = scratch_dir("events");
        let logged: [(&str, usize, f64); 3] = [
            ("eval/return", 600, -812.375),
            ("perf/sps", 1000, 431.7),
            ("train/actor_loss", 1000, f64::NAN),
        ];
        {
            let mut log = Logger::new(&dir).unwrap();
            for (tag, step, value) in logged {
                log.scalar(tag, step, value).unwrap();
            }
        } // The drop flushes the event file.
        let files = event_files(&dir);
        assert_eq!(files.len(), 1, "{files:?}");
        let bytes = std::fs::read(&files[0]).unwrap();
        let recs = records(&bytes);
        // The first record is the header event (`file_version: "brain.Event:2"`).
        assert_eq!(recs.len(), 1 + logged.len());
        assert!(contains(recs[0], b"brain.Event:2"));
        for ((tag, _, value), rec) in logged.iter().zip(&recs[1..]) {
            assert!(
                contains(rec, tag.as_bytes()),
                "{tag} missing from its record"
            );
            // `simple_value` is field 2 of `Summary.Value`, a fixed32: key byte 0x15, then the f32.
            let simple_value: Vec<u8> = std::iter::once(0x15)
                .chain((*value as f32).to_le_bytes())
                .collect();
            assert!(
                contains(rec, &simple_value),
                "{tag}: the f32 {value} is missing from its record"
            );
        }
    }

    #[test]
    fn a_new_logger_replaces_the_event_files_of_an_earlier_run() {
        let dir = scratch_dir("stale");
        std::fs::write(dir.join("events.out.tfevents.1.oldhost.1.0"), b"old").unwrap();
        std::fs::create_dir(dir.join("events.out.tfevents.subdir")).unwrap();
        std::fs::write(dir.join("eval.csv"), b"kept").unwrap();
        drop(Logger::new(&dir).unwrap());
        let files = event_files(&dir);
        assert_eq!(files.len(), 2, "{files:?}"); // the new file and the (untouched) directory
        assert!(files
            .iter()
            .all(|f| !f.ends_with("events.out.tfevents.1.oldhost.1.0")));
        assert!(dir.join("events.out.tfevents.subdir").is_dir());
        assert_eq!(
            std::fs::read_to_string(dir.join("eval.csv")).unwrap(),
            "kept"
        );
    }

    #[test]
    fn a_tag_that_would_break_the_csv_is_an_error() {
        let dir = scratch_dir("tags");
        let mut log = Logger::new(&dir).unwrap();
        for tag in ["", "a,b", "say \"hi\"", "two\nlines"] {
            let err = log.scalar(tag, 1, 1.0).unwrap_err().to_string();
            assert!(err.contains("comma, quote or line break"), "{tag:?}: {err}");
        }
        log.flush().unwrap();
        assert_eq!(
            std::fs::read_to_string(dir.join("metrics.csv")).unwrap(),
            "step,tag,value\n"
        );
        drop(log);
    }

    #[test]
    fn an_unwritable_run_directory_is_an_error_not_a_panic() {
        let dir = scratch_dir("unwritable");
        let file = dir.join("a_file");
        std::fs::write(&file, b"").unwrap();
        let err = Logger::new(&file.join("run"))
            .err()
            .expect("a run directory under a file cannot be created");
        assert!(
            err.to_string().contains("cannot create the run directory"),
            "{err}"
        );
    }
}
