//! Saving and loading the learners' state: networks, target networks, optimizer states and the
//! temperature, one burnpack file each in a checkpoint directory (the Adam moments of
//! [`crate::adam::FusedAdam`] in parameter order, so they apply to the loaded networks).

use burn::module::Module;
use std::path::Path;

/// A checkpoint file that could not be written or read.
#[derive(Debug, thiserror::Error)]
#[error("checkpoint file {path}: {reason}")]
pub struct CheckpointError {
    /// The file.
    pub path: String,
    /// Why it failed.
    pub reason: String,
}

fn err(path: &Path, e: impl std::fmt::Display) -> CheckpointError {
    CheckpointError {
        path: path.display().to_string(),
        reason: e.to_string(),
    }
}

/// Writes `module` to `dir/name.bpk`.
pub fn save_module<M: Module>(module: &M, dir: &Path, name: &str) -> Result<(), CheckpointError> {
    let path = dir.join(format!("{name}.bpk"));
    module.clone().save_file(&path).map_err(|e| err(&path, e))
}

/// Loads `dir/name.bpk` into `module` (same architecture).
pub fn load_module<M: Module>(module: M, dir: &Path, name: &str) -> Result<M, CheckpointError> {
    let path = dir.join(format!("{name}.bpk"));
    module.try_load_file(&path).map_err(|e| err(&path, e))
}
