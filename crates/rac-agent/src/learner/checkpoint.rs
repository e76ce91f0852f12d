//! Saving and loading the learners' state: networks, target networks, optimizer states and the
//! temperature, one burnpack file each in a checkpoint directory (the Adam moments of
//! [`crate::optim::adam::FusedAdam`] in parameter order, so they apply to the loaded networks).

use burn::module::Module;
use burn::store::ModuleRecord;
use burn::tensor::Bytes;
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
///
/// The file is read into memory whole first. Burn's own `try_load_file` leaves each tensor's
/// bytes in the file, read at the tensor's first use, so a learner loaded that way panics (or,
/// were the file replaced, reads other bytes) once its checkpoint directory is swapped or
/// removed before every parameter was used: the next checkpoint of a resumed run, or a training
/// run replacing the checkpoint that `eval` had just loaded.
pub fn load_module<M: Module>(module: M, dir: &Path, name: &str) -> Result<M, CheckpointError> {
    let path = dir.join(format!("{name}.bpk"));
    let bytes = std::fs::read(&path).map_err(|e| err(&path, e))?;
    let record =
        ModuleRecord::from_bytes(Bytes::from_bytes_vec(bytes)).map_err(|e| err(&path, e))?;
    module.try_load_record(record).map_err(|e| err(&path, e))
}
