//! Run checkpoints: `RUN_DIR/checkpoint/` holds the learner (networks, target networks,
//! optimizer states, lambda; see `rac_agent::checkpoint`), `state.json` (the step and update
//! counters, the loop's random generator, the env's identity and its episode as an
//! [`EpisodeLog`]) and, when `save_buffer` says so, the replay buffer (`buffer.json` +
//! `buffer.bin`, its raw bytes). Together they are everything the run's future depends on, so a
//! resumed run continues bit for bit. Written atomically: into `checkpoint.tmp/`, then swapped
//! in by renames, so a crash mid-write leaves the previous checkpoint intact.

use super::buffer::ReplayBuffer;
use super::episode_log::EpisodeLog;
use anyhow::{Context, Result};
use rac_agent::agent::Agent;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The loop's counters and generator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LoopState {
    /// The last completed env step.
    pub step: usize,
    /// Gradient steps done (schedules the target updates).
    #[serde(default)]
    pub updates: u64,
    /// The loop generator (sampling, exploration): seed, stream and word position.
    pub rng_seed: [u8; 32],
    pub rng_stream: u64,
    /// `u128` as a decimal string (JSON numbers cannot hold it exactly).
    pub rng_word_pos: String,
    /// The env and its spaces (absent in checkpoints written before they were recorded).
    #[serde(default)]
    pub identity: Option<RunIdentity>,
    /// The training env's state, as the calls that rebuild it (absent in checkpoints written
    /// before it was saved: those resume with a new episode).
    #[serde(default)]
    pub episode: Option<EpisodeLog>,
    /// The evaluation of `step` was cut short by the signal that stopped the run, and not
    /// written: the resumed run does it before its first step.
    #[serde(default)]
    pub eval_due: bool,
}

/// What a checkpoint's networks were built for: the env id and its spaces. A resume into another
/// env is refused even where the network shapes agree (two Atari games with 18 actions).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RunIdentity {
    /// The env's versioned id, e.g. `Hopper-v5`.
    pub env_id: String,
    /// The observation space, as `Debug` prints it.
    pub observation_space: String,
    /// The action space, as `Debug` prints it.
    pub action_space: String,
}

impl RunIdentity {
    /// The identity of a run on `env_id` with these spaces.
    pub fn of(env_id: &str, observation: &rac_envs::Space, action: &rac_envs::Space) -> Self {
        RunIdentity {
            env_id: env_id.to_string(),
            observation_space: format!("{observation:?}"),
            action_space: format!("{action:?}"),
        }
    }
}

impl LoopState {
    pub fn capture(
        step: usize,
        learner: &dyn Agent,
        rng: &ChaCha8Rng,
        identity: &RunIdentity,
        episode: &EpisodeLog,
        eval_due: bool,
    ) -> Self {
        LoopState {
            identity: Some(identity.clone()),
            episode: Some(episode.clone()),
            eval_due,
            step,
            updates: learner.updates(),
            rng_seed: rng.get_seed(),
            rng_stream: rng.get_stream(),
            rng_word_pos: rng.get_word_pos().to_string(),
        }
    }

    /// Refuses a checkpoint made for another env or other spaces, naming both.
    pub fn check_identity(&self, now: &RunIdentity) -> Result<()> {
        let Some(saved) = &self.identity else {
            return Ok(());
        };
        for (what, a, b) in [
            ("env", &saved.env_id, &now.env_id),
            (
                "observation space",
                &saved.observation_space,
                &now.observation_space,
            ),
            ("action space", &saved.action_space, &now.action_space),
        ] {
            if a != b {
                anyhow::bail!(
                    "the checkpoint was made for another {what} ({a}) than this run's ({b}): \
                     resume it with the settings it was made with"
                );
            }
        }
        Ok(())
    }

    pub fn rng(&self) -> Result<ChaCha8Rng> {
        let mut rng = ChaCha8Rng::from_seed(self.rng_seed);
        rng.set_stream(self.rng_stream);
        rng.set_word_pos(
            self.rng_word_pos
                .parse()
                .context("state.json: rng_word_pos is not an integer")?,
        );
        Ok(rng)
    }
}

/// The checkpoint directory of a run.
pub fn checkpoint_dir(run_dir: &Path) -> PathBuf {
    run_dir.join("checkpoint")
}

/// Writes the learner and `state` atomically into `RUN_DIR/checkpoint/`: into
/// `checkpoint.tmp/`, every file and the directory fsynced, then `checkpoint/` moved to
/// `checkpoint.old/`, `checkpoint.tmp/` renamed to `checkpoint/`, the run directory fsynced and
/// `checkpoint.old/` removed. A crash at any point leaves a complete checkpoint in `checkpoint/`
/// or `checkpoint.old/`, which [`recover`] puts back.
pub fn save(
    run_dir: &Path,
    learner: &dyn Agent,
    state: &LoopState,
    buffer: Option<&ReplayBuffer>,
) -> Result<()> {
    let tmp = run_dir.join("checkpoint.tmp");
    let old = run_dir.join("checkpoint.old");
    let dst = checkpoint_dir(run_dir);
    if tmp.exists() {
        std::fs::remove_dir_all(&tmp).with_context(|| format!("cannot clear {}", tmp.display()))?;
    }
    std::fs::create_dir_all(&tmp).with_context(|| format!("cannot create {}", tmp.display()))?;
    learner.save(&tmp)?;
    if let Some(buffer) = buffer {
        buffer.save(&tmp)?;
    }
    let state_path = tmp.join("state.json");
    std::fs::write(&state_path, serde_json::to_string_pretty(state)?)
        .with_context(|| format!("cannot write {}", state_path.display()))?;
    sync_tree(&tmp)?;
    if dst.exists() {
        if old.exists() {
            std::fs::remove_dir_all(&old)?;
        }
        std::fs::rename(&dst, &old)
            .with_context(|| format!("cannot move {} aside", dst.display()))?;
    }
    std::fs::rename(&tmp, &dst)
        .with_context(|| format!("cannot move the new checkpoint to {}", dst.display()))?;
    sync_dir(run_dir)?;
    if old.exists() {
        std::fs::remove_dir_all(&old)?;
    }
    Ok(())
}

/// fsyncs every file in `dir`, then `dir` itself.
fn sync_tree(dir: &Path) -> Result<()> {
    for entry in std::fs::read_dir(dir).with_context(|| format!("cannot list {}", dir.display()))? {
        let path = entry?.path();
        if path.is_file() {
            std::fs::File::open(&path)
                .and_then(|f| f.sync_all())
                .with_context(|| format!("cannot sync {}", path.display()))?;
        }
    }
    sync_dir(dir)
}

/// fsyncs a directory (its entries: the renames in it).
fn sync_dir(dir: &Path) -> Result<()> {
    std::fs::File::open(dir)
        .and_then(|f| f.sync_all())
        .with_context(|| format!("cannot sync {}", dir.display()))
}

/// Puts back what an interrupted [`save`] left, with a message for each: `checkpoint.old/`
/// becomes `checkpoint/` again where the new one never arrived; a `checkpoint.old/` beside a
/// complete `checkpoint/` and an unfinished `checkpoint.tmp/` are removed.
pub fn recover(run_dir: &Path) -> Result<()> {
    let tmp = run_dir.join("checkpoint.tmp");
    let old = run_dir.join("checkpoint.old");
    let dst = checkpoint_dir(run_dir);
    if old.join("state.json").is_file() && !dst.join("state.json").is_file() {
        if dst.exists() {
            std::fs::remove_dir_all(&dst)?;
        }
        std::fs::rename(&old, &dst)
            .with_context(|| format!("cannot move {} back", old.display()))?;
        eprintln!(
            "note: a checkpoint save was interrupted; recovered the previous checkpoint from {}",
            old.display()
        );
    } else if old.exists() {
        std::fs::remove_dir_all(&old)?;
        eprintln!("note: removed {}, left by a completed save", old.display());
    }
    if tmp.exists() {
        std::fs::remove_dir_all(&tmp)?;
        eprintln!(
            "note: removed {}, an unfinished checkpoint save",
            tmp.display()
        );
    }
    Ok(())
}

/// Loads `RUN_DIR/checkpoint/` into `learner` (built with the run's config).
pub fn load(run_dir: &Path, learner: Box<dyn Agent>) -> Result<(Box<dyn Agent>, LoopState)> {
    let dir = checkpoint_dir(run_dir);
    let state_path = dir.join("state.json");
    let text = std::fs::read_to_string(&state_path).with_context(|| {
        format!(
            "no checkpoint in {} (missing {}): was the run started with this --run-dir?",
            run_dir.display(),
            state_path.display()
        )
    })?;
    let state: LoopState = serde_json::from_str(&text)
        .with_context(|| format!("{} is not a rac checkpoint state", state_path.display()))?;
    Ok((learner.load(&dir)?, state))
}

/// Fills `buffer` from the checkpoint if it holds one; returns whether it did.
pub fn load_buffer(run_dir: &Path, buffer: &mut ReplayBuffer) -> Result<bool> {
    let dir = checkpoint_dir(run_dir);
    if !dir.join("buffer.json").is_file() {
        return Ok(false);
    }
    buffer.load(&dir)?;
    Ok(true)
}
