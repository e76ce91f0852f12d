//! What a checkpoint of a [`Session`] holds, borrowed from it in one place
//! ([`Session::snapshot`]), and the checkpoint's size on disk.

use crate::train::checkpoint::{self, LoopState, RunIdentity};
use crate::train::session::episode_log::EpisodeLog;
use crate::train::session::Session;
use crate::train::settings::config::RunConfig;
use anyhow::Result;
use rac_agent::learner::agent::Agent;
use rac_agent::replay::ReplayBuffer;
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;

/// The bytes of the files in `dir` (not recursive: a checkpoint is flat).
pub(super) fn dir_bytes(dir: &std::path::Path) -> u64 {
    std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .flatten()
                .filter_map(|e| e.metadata().ok())
                .filter(|m| m.is_file())
                .map(|m| m.len())
                .sum()
        })
        .unwrap_or(0)
}

impl Session<'_> {
    /// What a checkpoint of this session holds, borrowed.
    pub(super) fn snapshot(&self) -> Snapshot<'_> {
        Snapshot {
            opts: self.opts,
            identity: &self.parts.identity,
            run_dir: &self.run_dir,
            learner: self.learner.as_ref(),
            buffer: self.parts.replay.host(),
            rng: &self.rng,
            episode: &self.episode,
            eval_due: self.eval_due,
        }
    }
}

/// What a checkpoint holds, borrowed from a [`Session`] ([`Session::snapshot`]).
pub(super) struct Snapshot<'s> {
    opts: &'s RunConfig,
    identity: &'s RunIdentity,
    run_dir: &'s PathBuf,
    learner: &'s dyn Agent,
    buffer: &'s ReplayBuffer,
    rng: &'s ChaCha8Rng,
    episode: &'s EpisodeLog,
    eval_due: bool,
}

impl Snapshot<'_> {
    /// Writes `RUN_DIR/checkpoint/` as of step `t` (the buffer too with `save_buffer`).
    pub(super) fn save(&self, t: usize) -> Result<()> {
        let state = LoopState::capture(
            t,
            self.learner,
            self.rng,
            self.identity,
            self.episode,
            self.eval_due,
            crate::train::checkpoint::run_dir::defining_settings(self.opts),
        );
        checkpoint::save(
            self.run_dir,
            self.learner,
            &state,
            self.opts
                .save_buffer
                .saves(self.buffer.bytes())
                .then_some(self.buffer),
        )
    }
}
