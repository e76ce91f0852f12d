//! Run checkpoints: `RUN_DIR/checkpoint/` holds the learner (networks, target networks,
//! optimizer states, lambda; see `rac_agent::learner::checkpoint`), `state.json` (the step and update
//! counters, the loop's random generator, the env's identity and its episode as an
//! [`EpisodeLog`]) and, when `save_buffer` says so, the replay buffer (`buffer.json` +
//! `buffer.bin`, its raw bytes). Together they are everything the run's future depends on, so a
//! resumed run continues bit for bit. Written atomically: into `checkpoint.tmp/`, then swapped
//! in by renames, so a crash mid-write leaves the previous checkpoint intact.

pub(crate) mod lock;
pub mod numerics;
pub mod run_dir;

use crate::train::session::episode_log::EpisodeLog;
use anyhow::{Context, Result};
use rac_agent::learner::agent::Agent;
use rac_agent::replay::ReplayBuffer;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The format of the checkpoints this binary writes, `state.json`'s `format`; it decides how a
/// checkpoint is read ([`LoopState::from_json`]):
/// - 1 (no `format` key): every checkpoint before the key existed. Fields added over time
///   (`identity`, `episode`, `settings`, `updates`) may be absent and read as their defaults
///   (no identity or settings check, a new episode, 0 updates); `temperature.json` is not
///   JSON (it is not read: lambda comes from `log_lambda.bpk` or the config).
/// - 2: `format` recorded; every field is present (a checkpoint lacking one is refused);
///   `temperature.json` is JSON.
pub const CHECKPOINT_FORMAT: u32 = 2;

fn format_1() -> u32 {
    1
}

/// The loop's counters and generator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LoopState {
    /// The checkpoint's format ([`CHECKPOINT_FORMAT`]).
    #[serde(default = "format_1")]
    pub format: u32,
    /// The last completed env step.
    pub step: usize,
    /// Gradient steps done (schedules the target updates).
    #[serde(default)]
    pub updates: u64,
    /// The loop generator (sampling, exploration): seed, stream and word position.
    pub rng_seed: [u8; 32],
    /// The generator's stream.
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
    /// The settings that define the run as it was saved ([`crate::train::checkpoint::run_dir::defining_settings`]);
    /// absent in checkpoints saved before it existed (then only `config.json` is checked).
    #[serde(default)]
    pub settings: Option<serde_json::Map<String, serde_json::Value>>,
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
    /// The loop state of a run at env step `step`, in the current format.
    pub fn capture(
        step: usize,
        learner: &dyn Agent,
        rng: &ChaCha8Rng,
        identity: &RunIdentity,
        episode: &EpisodeLog,
        eval_due: bool,
        settings: serde_json::Map<String, serde_json::Value>,
    ) -> Self {
        LoopState {
            format: CHECKPOINT_FORMAT,
            settings: Some(settings),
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

    /// Reads `state.json`'s text by its format: a newer format than this binary's is refused,
    /// and a format-2 state must have every field (`updates`, `identity`, `episode`,
    /// `settings`), which format 1 may lack.
    pub fn from_json(text: &str) -> Result<Self> {
        let value: serde_json::Value = serde_json::from_str(text)?;
        let state: LoopState = serde_json::from_value(value.clone())?;
        if state.format > CHECKPOINT_FORMAT {
            anyhow::bail!(
                "the checkpoint has format {}, newer than this binary's ({CHECKPOINT_FORMAT}): resume it with the rac-train that wrote it, or a newer one",
                state.format
            );
        }
        if state.format >= 2 {
            let missing: Vec<&str> = ["updates", "identity", "episode", "settings"]
                .into_iter()
                .filter(|k| value.get(k).is_none_or(serde_json::Value::is_null))
                .collect();
            if !missing.is_empty() {
                anyhow::bail!(
                    "the checkpoint (format {}) lacks {}: it is damaged; restore it from a copy, or start the run afresh with --overwrite",
                    state.format,
                    missing.join(", ")
                );
            }
        }
        Ok(state)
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

    /// The loop generator, at the position it was saved at.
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
    let cannot = || {
        format!(
            "cannot write the checkpoint into {} (is the disk full?)",
            tmp.display()
        )
    };
    learner.save(&tmp).with_context(cannot)?;
    if let Some(buffer) = buffer {
        buffer.save(&tmp).with_context(cannot)?;
    }
    let state_path = tmp.join("state.json");
    std::fs::write(&state_path, serde_json::to_string_pretty(state)?)
        .with_context(|| format!("cannot write {}", state_path.display()))?;
    write_manifest(&tmp)?;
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
    for p in [&tmp, &old, &dst] {
        if p.exists() && !p.is_dir() {
            anyhow::bail!(
                "{} is not a checkpoint directory (a file is in its place): move it away, then \
                 resume again",
                p.display()
            );
        }
    }
    if old.join("state.json").is_file() && !dst.join("state.json").is_file() {
        if dst.exists() {
            std::fs::remove_dir_all(&dst)?;
        }
        std::fs::rename(&old, &dst)
            .with_context(|| format!("cannot move {} back", old.display()))?;
        crate::note!(
            "note: a checkpoint save was interrupted; recovered the previous checkpoint from {}",
            old.display()
        );
    } else if old.exists() {
        std::fs::remove_dir_all(&old)?;
        crate::note!("note: removed {}, left by a completed save", old.display());
    }
    if tmp.exists() {
        std::fs::remove_dir_all(&tmp)?;
        crate::note!(
            "note: removed {}, an unfinished checkpoint save",
            tmp.display()
        );
    }
    Ok(())
}

/// The file of a checkpoint that lists its other files with their sizes and hashes.
const MANIFEST: &str = "manifest.json";

/// One file of a checkpoint as [`MANIFEST`] records it at save time.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
struct FileRecord {
    bytes: u64,
    /// FNV-1a 64 of its contents, in hex.
    fnv1a: String,
}

/// The size and hash of `path`, read in bounded chunks.
fn record_of(path: &Path) -> Result<FileRecord> {
    use std::io::Read;
    let mut file =
        std::fs::File::open(path).with_context(|| format!("cannot read {}", path.display()))?;
    let (mut hash, mut bytes, mut chunk) = (0xcbf2_9ce4_8422_2325u64, 0u64, vec![0u8; 1 << 20]);
    loop {
        let n = file
            .read(&mut chunk)
            .with_context(|| format!("cannot read {}", path.display()))?;
        if n == 0 {
            break;
        }
        bytes += n as u64;
        for &b in &chunk[..n] {
            hash = (hash ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    Ok(FileRecord {
        bytes,
        fnv1a: format!("{hash:016x}"),
    })
}

/// Writes `DIR/manifest.json`: every other file of the checkpoint with its size and hash.
fn write_manifest(dir: &Path) -> Result<()> {
    let mut files = std::collections::BTreeMap::new();
    for entry in std::fs::read_dir(dir).with_context(|| format!("cannot list {}", dir.display()))? {
        let path = entry?.path();
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default()
            .to_string();
        if path.is_file() && name != MANIFEST {
            files.insert(name, record_of(&path)?);
        }
    }
    let path = dir.join(MANIFEST);
    std::fs::write(&path, serde_json::to_string_pretty(&files)?)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Checks every file [`MANIFEST`] lists against its recorded size and hash: a file missing,
/// cut, edited or overwritten is named as corrupt before anything is loaded from it. A format-1
/// checkpoint may predate manifests and is not checked when it has none; every format-2 save
/// wrote one (manifests came first), so a format-2 checkpoint without its manifest is refused.
fn check_manifest(dir: &Path) -> Result<()> {
    let path = dir.join(MANIFEST);
    if !path.exists() {
        if saved_format(dir) >= 2 {
            anyhow::bail!(
                "the checkpoint in {} is corrupt: {MANIFEST} is missing (every save of its format writes one): restore the checkpoint from a copy, or start the run afresh with --overwrite",
                dir.display()
            );
        }
        return Ok(());
    }
    let text = read_bounded(&path, 1 << 20)?;
    let files: std::collections::BTreeMap<String, FileRecord> = serde_json::from_str(&text)
        .with_context(|| format!("{} is corrupt (not a checkpoint manifest): restore the checkpoint from a copy, or start the run afresh with --overwrite", path.display()))?;
    for (name, want) in &files {
        let file = dir.join(name);
        if !file.is_file() {
            anyhow::bail!(
                "the checkpoint in {} is corrupt: {name} is missing (the save wrote it): restore the checkpoint from a copy, or start the run afresh with --overwrite",
                dir.display()
            );
        }
        let got = record_of(&file)?;
        if &got != want {
            anyhow::bail!(
                "the checkpoint in {} is corrupt: {name} is not what the save wrote ({} bytes, FNV-1a {}; saved {} bytes, {}): restore the checkpoint from a copy, or start the run afresh with --overwrite",
                dir.display(),
                got.bytes,
                got.fnv1a,
                want.bytes,
                want.fnv1a
            );
        }
    }
    Ok(())
}

/// The `format` that `DIR/state.json` records, 1 where it records none or cannot be read (the
/// loader then names what is wrong with it).
fn saved_format(dir: &Path) -> u32 {
    #[derive(Deserialize)]
    struct Format {
        #[serde(default = "format_1")]
        format: u32,
    }
    read_bounded(&dir.join("state.json"), 64 << 20)
        .ok()
        .and_then(|text| serde_json::from_str::<Format>(&text).ok())
        .map_or(1, |f| f.format)
}

/// The text of a small file, refused where it is not a regular file or larger than `limit`
/// bytes (a symlink to a device, a directory put in its place).
pub fn read_bounded(path: &Path, limit: u64) -> Result<String> {
    use std::io::Read;
    let meta =
        std::fs::metadata(path).with_context(|| format!("cannot read {}", path.display()))?;
    if !meta.is_file() {
        anyhow::bail!(
            "{} is not a regular file: a run's files must be plain files; move it away",
            path.display()
        );
    }
    let mut text = String::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(limit + 1).read_to_string(&mut text))
        .with_context(|| format!("cannot read {}", path.display()))?;
    if text.len() as u64 > limit {
        anyhow::bail!(
            "{} is larger than the {limit} bytes it can be: it is not a rac file",
            path.display()
        );
    }
    Ok(text)
}

/// Loads `RUN_DIR/checkpoint/` into `learner` (built with the run's config), its files checked
/// against the manifest, `state.json` read by its format ([`LoopState::from_json`]).
pub fn load(run_dir: &Path, learner: Box<dyn Agent>) -> Result<(Box<dyn Agent>, LoopState)> {
    let dir = checkpoint_dir(run_dir);
    check_manifest(&dir)?;
    let state_path = dir.join("state.json");
    if !state_path.exists() {
        anyhow::bail!(
            "no checkpoint in {} (missing {}): the run stopped before its first checkpoint (or this is not its --run-dir); start it afresh with --overwrite",
            run_dir.display(),
            state_path.display()
        );
    }
    let text = read_bounded(&state_path, 64 << 20)?;
    let state = LoopState::from_json(&text)
        .with_context(|| format!("{} is not a rac checkpoint state", state_path.display()))?;
    let learner = learner.load(&dir)?;
    if !learner.params_finite() {
        anyhow::bail!(
            "the checkpoint in {} is corrupt: a network weight is not finite (a save writes only finite weights): restore the checkpoint from a copy, or start the run afresh with --overwrite",
            dir.display()
        );
    }
    Ok((learner, state))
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A format-2 state as this binary writes it, as JSON.
    fn written() -> serde_json::Value {
        let state = LoopState {
            format: CHECKPOINT_FORMAT,
            step: 7,
            updates: 3,
            rng_seed: [1; 32],
            rng_stream: 0,
            rng_word_pos: "12".into(),
            identity: Some(RunIdentity {
                env_id: "Pendulum-v1".into(),
                observation_space: "o".into(),
                action_space: "a".into(),
            }),
            episode: Some(EpisodeLog::new(5)),
            eval_due: false,
            settings: Some(serde_json::Map::new()),
        };
        serde_json::to_value(state).unwrap()
    }

    fn read(v: &serde_json::Value) -> Result<LoopState> {
        LoopState::from_json(&v.to_string())
    }

    #[test]
    fn the_format_decides_which_fields_a_checkpoint_must_have() {
        let full = written();
        assert_eq!(read(&full).unwrap().format, CHECKPOINT_FORMAT);
        for key in ["updates", "identity", "episode", "settings"] {
            let mut v = full.clone();
            v.as_object_mut().unwrap().remove(key);
            let msg = format!("{:#}", read(&v).unwrap_err());
            assert!(msg.contains(key) && msg.contains("damaged"), "{msg}");
            // The same state of format 1 (no `format`) may lack it.
            v.as_object_mut().unwrap().remove("format");
            let old = read(&v).unwrap();
            assert_eq!(old.format, 1);
        }
        let mut newer = full.clone();
        newer["format"] = (CHECKPOINT_FORMAT + 1).into();
        let msg = format!("{:#}", read(&newer).unwrap_err());
        assert!(msg.contains("newer than this binary's"), "{msg}");
    }
}
