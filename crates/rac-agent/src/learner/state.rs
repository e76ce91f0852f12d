//! A learner's training state, in one struct: everything an update changes and a checkpoint
//! holds (the networks, the target critics, the optimizers' moments, lambda and the update
//! counter). The single learner ([`crate::learner::rac::Rac`]) and the stacked population
//! ([`crate::batched::StackedRac`]) hold one each; the divergence guard ([`crate::learner::guard`])
//! keeps a clone of it as the last good state and puts it back.
//!
//! The loop's own part of a run's state (its generator, the env step, the episode) is
//! rac-train's `LoopState`, saved beside this one in the same checkpoint, whose format version
//! decides how both are read.

use crate::learner::checkpoint::{load_module, save_module, CheckpointError};
use crate::learner::temperature::Temperature;
use crate::learner::update::UpdateCounter;
use crate::optim::optimizer::Optimizer;
use burn::module::Module;
use std::path::Path;

/// The training state of a learner with actor `A`, twin critics `C` and lambda `T`
/// ([`Temperature`]; `()` for the stacked population, whose fixed lambdas are part of its
/// regularizers, `crate::batched::phi`).
#[derive(Clone)]
pub struct LearnerState<A, C, T = Temperature> {
    /// The policy network `pi`.
    pub actor: A,
    /// The twin critics `Q_1`, `Q_2`.
    pub critic: C,
    /// The target critics `Qbar_1`, `Qbar_2` (Polyak averages of `critic`).
    pub critic_target: C,
    /// The actor's Adam state.
    pub actor_opt: Optimizer,
    /// The critics' Adam state.
    pub critic_opt: Optimizer,
    /// lambda, fixed or learned (with its own Adam state).
    pub temperature: T,
    /// Updates done (schedules the target updates; restored from the loop state on resume).
    pub updates: UpdateCounter,
}

impl<A: Module, C: Module> LearnerState<A, C> {
    /// Writes the networks, target critics, optimizer states and lambda into `dir`, one file
    /// each (`actor.bpk`, `critic.bpk`, `critic_target.bpk`, `actor_opt.bpk`,
    /// `critic_opt.bpk`, `temperature.json` and, for a learned lambda, `log_lambda.bpk` and
    /// `lambda_opt.bpk`). The update counter is the loop state's (`state.json`).
    pub fn save(&self, dir: &Path) -> Result<(), CheckpointError> {
        save_module(&self.actor, dir, "actor")?;
        save_module(&self.critic, dir, "critic")?;
        save_module(&self.critic_target, dir, "critic_target")?;
        self.actor_opt.save(dir, "actor_opt")?;
        self.critic_opt.save(dir, "critic_opt")?;
        self.temperature.save(dir)
    }

    /// Loads what [`Self::save`] wrote into this state (same architecture).
    pub fn load(mut self, dir: &Path) -> Result<Self, CheckpointError> {
        self.actor = load_module(self.actor, dir, "actor")?;
        self.critic = load_module(self.critic, dir, "critic")?;
        self.critic_target = load_module(self.critic_target, dir, "critic_target")?;
        self.actor_opt.load(dir, "actor_opt")?;
        self.critic_opt.load(dir, "critic_opt")?;
        self.temperature = self.temperature.load(dir)?;
        Ok(self)
    }
}
