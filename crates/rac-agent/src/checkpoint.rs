//! Saving and loading the learners' state: networks, target networks, optimizer states and the
//! temperature, one burnpack file each in a checkpoint directory. Module records keep their
//! `ParamId`s, so the Adam states (keyed by id) apply to the loaded networks.

use burn::module::Module;
use burn::optim::{AdamConfig, ModuleOptimizer, OptimizerRecord};
use std::path::Path;

/// A checkpoint file that could not be written or read.
#[derive(Debug, thiserror::Error)]
#[error("checkpoint file {path}: {reason}")]
pub struct CheckpointError {
    pub path: String,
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

/// Writes an optimizer's state to `dir/name.bpk`.
pub fn save_optimizer(
    opt: &ModuleOptimizer,
    dir: &Path,
    name: &str,
) -> Result<(), CheckpointError> {
    let path = dir.join(format!("{name}.bpk"));
    opt.to_record().save(&path).map_err(|e| err(&path, e))
}

/// Loads `dir/name.bpk` into `opt`.
pub fn load_optimizer(
    opt: &mut ModuleOptimizer,
    dir: &Path,
    name: &str,
) -> Result<(), CheckpointError> {
    let path = dir.join(format!("{name}.bpk"));
    let record = OptimizerRecord::load(&path).map_err(|e| err(&path, e))?;
    let current = std::mem::replace(opt, AdamConfig::new().init());
    *opt = current.load_record(record);
    Ok(())
}

/// Implements `save(&self, dir)` and `load(self, dir)` for a learner with the fields `actor`,
/// `critic`, `critic_target`, `actor_opt`, `critic_opt` and `temperature` (both learners).
macro_rules! impl_learner_checkpoint {
    ($learner:ty) => {
        impl $learner {
            /// Writes networks, target critics, optimizer states and the temperature into `dir`.
            pub fn save(
                &self,
                dir: &std::path::Path,
            ) -> Result<(), $crate::checkpoint::CheckpointError> {
                use $crate::checkpoint::{save_module, save_optimizer};
                save_module(&self.actor, dir, "actor")?;
                save_module(&self.critic, dir, "critic")?;
                save_module(&self.critic_target, dir, "critic_target")?;
                save_optimizer(&self.actor_opt, dir, "actor_opt")?;
                save_optimizer(&self.critic_opt, dir, "critic_opt")?;
                self.temperature.save(dir)
            }

            /// Loads what `save` wrote (the learner must have the same architecture).
            pub fn load(
                mut self,
                dir: &std::path::Path,
            ) -> Result<Self, $crate::checkpoint::CheckpointError> {
                use $crate::checkpoint::{load_module, load_optimizer};
                self.actor = load_module(self.actor, dir, "actor")?;
                self.critic = load_module(self.critic, dir, "critic")?;
                self.critic_target = load_module(self.critic_target, dir, "critic_target")?;
                load_optimizer(&mut self.actor_opt, dir, "actor_opt")?;
                load_optimizer(&mut self.critic_opt, dir, "critic_opt")?;
                self.temperature = self.temperature.load(dir)?;
                Ok(self)
            }
        }
    };
}
pub(crate) use impl_learner_checkpoint;
