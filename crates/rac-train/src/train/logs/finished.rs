//! `RUN_DIR/finished.json`: a run is over. `{"step": N, "reason": "total_steps" | "stop_return"
//! | "non_finite"}`; written by the training loop, read by sweeps (to skip the run) and by
//! `rac-train plot` (to name the runs that diverged).

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reason {
    /// It ran its `total_steps`.
    TotalSteps,
    /// An evaluation reached `stop_return`.
    StopReturn,
    /// A loss came out NaN or infinite; the last good state is in the checkpoint.
    NonFinite,
}

/// The contents of `finished.json`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Finished {
    /// The last step the run completed.
    pub step: usize,
    /// Why it ended.
    pub reason: Reason,
}

const FILE: &str = "finished.json";

/// Writes `RUN_DIR/finished.json`.
pub fn write_finished(run_dir: &Path, step: usize, reason: Reason) -> Result<()> {
    let path = run_dir.join(FILE);
    let text = serde_json::to_string(&Finished { step, reason })? + "\n";
    std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))
}

/// Reads `RUN_DIR/finished.json`: `None` if the run is not over (no file, or one this version
/// cannot read, which a sweep then treats as not finished and resumes).
pub fn read_finished(run_dir: &Path) -> Option<Finished> {
    let text = std::fs::read_to_string(run_dir.join(FILE)).ok()?;
    serde_json::from_str(&text).ok()
}

/// Removes `RUN_DIR/finished.json` (a resumed run is not over until it ends again).
pub fn clear_finished(run_dir: &Path) {
    let _ = std::fs::remove_file(run_dir.join(FILE));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scratch::Scratch;

    #[test]
    fn round_trips_and_reads_the_files_older_runs_wrote() {
        let dir = Scratch::new("finished");
        assert_eq!(read_finished(&dir), None);
        write_finished(&dir, 12543, Reason::NonFinite).unwrap();
        let want = Finished {
            step: 12543,
            reason: Reason::NonFinite,
        };
        assert_eq!(read_finished(&dir), Some(want));
        // The hand-written format of earlier versions (committed under results/).
        std::fs::write(
            dir.join(FILE),
            "{\"step\": 100000, \"reason\": \"total_steps\"}\n",
        )
        .unwrap();
        assert_eq!(
            read_finished(&dir).map(|f| (f.step, f.reason)),
            Some((100000, Reason::TotalSteps))
        );
        std::fs::write(dir.join(FILE), "{\"step\": 7, \"reason\": \"bored\"}").unwrap();
        assert_eq!(
            read_finished(&dir),
            None,
            "an unknown reason is not finished"
        );
        clear_finished(&dir);
        assert_eq!(read_finished(&dir), None);
    }
}
