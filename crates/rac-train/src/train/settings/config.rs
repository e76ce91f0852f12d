//! The run configuration: defaults (SAC's published settings), then a TOML file (`--config`,
//! unknown keys rejected), then `--set KEY=VALUE`, then command-line flags; the resolved config
//! is saved in the run directory as `config.json`. The settings themselves are defined once, in
//! [`crate::train::settings`].

pub use crate::train::settings::RunConfig;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// The format of the `config.json` this binary writes, in its `format` key:
/// - 1 (no `format` key): every file before the key existed. A setting it lacks was added
///   later, and reads as the value the run had before the setting existed ([`absent_value`]);
/// - 2: every setting is recorded; a file that lacks one was edited and is refused.
pub const CONFIG_FORMAT: u64 = 2;

/// The key of `config.json` that holds its format.
pub const FORMAT_KEY: &str = "format";

/// The format of a saved config (1 where it has no `format` key); a format newer than this
/// binary's is refused.
pub fn saved_format(saved: &serde_json::Map<String, serde_json::Value>) -> Result<u64> {
    let Some(v) = saved.get(FORMAT_KEY) else {
        return Ok(1);
    };
    match v.as_u64() {
        Some(f @ 1..=CONFIG_FORMAT) => Ok(f),
        _ => anyhow::bail!(
            "config.json has format {v}, which this binary (format {CONFIG_FORMAT}) cannot read: use the rac-train that wrote it, or a newer one"
        ),
    }
}

/// The value of `key` in a config of `format` that lacks it, where the format says what the run
/// had (format 1): `density_extension` is `raw` (written before the continuous face was
/// extended) and `logit_decay` is 0 (before the sparse head's logit decay existed). `None`: the
/// default applies (format 1) or the key must be there (format 2).
pub fn absent_value(format: u64, key: &str) -> Option<serde_json::Value> {
    match (format, key) {
        (1, "density_extension") => Some("raw".into()),
        (1, "logit_decay") => Some(0.0.into()),
        _ => None,
    }
}

/// A TOML error of `text` as one line: where in the file (`line N`, and the text there when
/// it is short, where the error has a place) and what, e.g. ``line 2 at `env`: duplicate key``
/// (toml's own message names neither).
pub(crate) fn toml_message(text: &str, e: &toml::de::Error) -> String {
    let Some(span) = e.span() else {
        return e.message().to_string();
    };
    let line = text
        .get(..span.start)
        .map_or(1, |head| head.matches('\n').count() + 1);
    match text.get(span).map(str::trim) {
        Some(at) if !at.is_empty() && at.len() <= 40 && !at.contains('\n') => {
            format!("line {line} at `{at}`: {}", e.message())
        }
        _ => format!("line {line}: {}", e.message()),
    }
}

impl RunConfig {
    /// Reads a TOML file; a misspelled key is an error that lists the valid ones.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read the config file {}", path.display()))?;
        toml::from_str(&text)
            .map_err(|e| {
                anyhow::anyhow!(
                    "config file {}: {}",
                    path.display(),
                    toml_message(&text, &e)
                )
            })
            .with_context(|| {
                "fix the key or value named above (every key is listed in configs/README.md)"
                    .to_string()
            })
    }

    /// The saved config of a run (`RUN_DIR/config.json`), to resume or evaluate it, read by
    /// its format ([`saved_format`], [`absent_value`]).
    pub fn from_run_dir(run_dir: &Path) -> Result<Self> {
        let path = run_dir.join("config.json");
        let text = std::fs::read_to_string(&path).with_context(|| {
            format!(
                "{} is not a rac run directory (no config.json)",
                run_dir.display()
            )
        })?;
        let not_config = || format!("{} is not a rac run config", path.display());
        let serde_json::Value::Object(mut saved) =
            serde_json::from_str(&text).with_context(not_config)?
        else {
            anyhow::bail!("{}: want a JSON object", not_config());
        };
        let format = saved_format(&saved).with_context(not_config)?;
        saved.remove(FORMAT_KEY);
        for key in crate::train::settings::SETTINGS.iter().map(|s| s.key) {
            if !saved.contains_key(key) {
                if let Some(v) = absent_value(format, key) {
                    saved.insert(key.to_string(), v);
                } else if format >= 2 {
                    anyhow::bail!(
                        "{} (format {format}) has no `{key}`: every setting is recorded there, so the file was edited; put the key back",
                        path.display()
                    );
                }
            }
        }
        let mut c: RunConfig =
            serde_json::from_value(serde_json::Value::Object(saved)).with_context(not_config)?;
        c.run_dir = Some(run_dir.to_path_buf());
        Ok(c)
    }

    /// `config.json`'s text: every setting and the format ([`CONFIG_FORMAT`]).
    pub fn saved_json(&self) -> Result<String> {
        let mut v = serde_json::to_value(self)?;
        if let serde_json::Value::Object(m) = &mut v {
            m.insert(FORMAT_KEY.to_string(), CONFIG_FORMAT.into());
        }
        Ok(serde_json::to_string_pretty(&v)?)
    }

    /// The transitions the buffer must hold before updates start: the smaller of
    /// `batch_size` and `learning_starts` (at least 1).
    pub fn min_fill(&self) -> usize {
        self.batch_size.min(self.learning_starts).max(1)
    }

    /// Whether step `t`'s updates log their losses (one step in every 1000).
    pub fn logged_update(&self, t: usize) -> bool {
        t % 1000 < self.train_freq
    }

    /// Whether step `t` evaluates: every `eval_every` steps and at the last.
    pub fn evaluation_due(&self, t: usize) -> bool {
        t.is_multiple_of(self.eval_every) || t == self.total_steps
    }

    /// Whether step `t` saves a checkpoint: every `checkpoint_every` steps and at the last.
    pub fn checkpoint_due(&self, t: usize) -> bool {
        t.is_multiple_of(self.checkpoint_every) || t == self.total_steps
    }

    /// The transitions the replay buffer holds: `buffer_size`, but no more than the run has
    /// steps (a buffer larger than the run would never fill), at least 1.
    pub fn buffer_capacity(&self) -> usize {
        self.buffer_size.min(self.total_steps).max(1)
    }

    /// The run directory: the configured one or `runs/<env>-<reg>-s<seed>`.
    pub fn resolved_run_dir(&self) -> PathBuf {
        self.run_dir.clone().unwrap_or_else(|| {
            let reg: String = self
                .reg
                .chars()
                .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
                .collect();
            PathBuf::from(format!("runs/{}-{reg}-s{}", self.env, self.seed))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::train::LambdaArg;

    #[test]
    fn files_override_defaults_and_unknown_keys_are_rejected() {
        let dir = crate::scratch::Scratch::new("config");
        let good = dir.join("good.toml");
        std::fs::write(
            &good,
            "env = \"Hopper\"\nreg = \"tsallis\"\nlambda = 0.1\nhidden = [64, 64]\n",
        )
        .unwrap();
        let c = RunConfig::from_file(&good).unwrap();
        assert_eq!(
            (
                c.env.as_str(),
                c.reg.as_str(),
                c.lambda.clone(),
                c.hidden.clone()
            ),
            ("Hopper", "tsallis", LambdaArg::Value(0.1), vec![64, 64])
        );
        assert_eq!(c.batch_size, 256, "unset keys keep their defaults");
        let bad = dir.join("bad.toml");
        std::fs::write(&bad, "lamda = 0.1\n").unwrap();
        let msg = format!("{:#}", RunConfig::from_file(&bad).unwrap_err());
        assert!(
            msg.contains("unknown field `lamda`") && msg.contains("lambda"),
            "{msg}"
        );
        let auto = dir.join("auto.toml");
        std::fs::write(&auto, "lambda = \"auto\"\n").unwrap();
        assert_eq!(
            RunConfig::from_file(&auto).unwrap().lambda.fixed().unwrap(),
            None
        );
    }

    /// `config.json` of `c` as this binary writes it, as a JSON map.
    fn saved_map(c: &RunConfig) -> serde_json::Map<String, serde_json::Value> {
        serde_json::from_str(&c.saved_json().unwrap()).unwrap()
    }

    fn read(dir: &Path, saved: &serde_json::Map<String, serde_json::Value>) -> Result<RunConfig> {
        std::fs::write(
            dir.join("config.json"),
            serde_json::to_string(saved).unwrap(),
        )
        .unwrap();
        RunConfig::from_run_dir(dir)
    }

    #[test]
    fn the_format_decides_what_a_missing_setting_means() {
        let dir = crate::scratch::Scratch::new("config_format");
        let c = RunConfig {
            env: "CartPole".into(),
            ..RunConfig::default()
        };
        let mut saved = saved_map(&c);
        assert_eq!(
            saved[FORMAT_KEY], CONFIG_FORMAT,
            "new runs record the format"
        );
        assert_eq!(saved["logit_decay"], 0.01, "and every setting");
        let back = read(&dir, &saved).unwrap();
        assert_eq!(
            back,
            RunConfig {
                run_dir: back.run_dir.clone(),
                ..c.clone()
            }
        );
        // Format 2 without a setting: edited, refused with the key named.
        saved.remove("logit_decay");
        let msg = format!("{:#}", read(&dir, &saved).unwrap_err());
        assert!(
            msg.contains("has no `logit_decay`") && msg.contains("format 2"),
            "{msg}"
        );
        // Format 1 (no `format` key): the settings added since read as the runs had them.
        saved.remove(FORMAT_KEY);
        saved.remove("density_extension");
        let old = read(&dir, &saved).unwrap();
        assert_eq!(old.logit_decay, 0.0, "before the logit decay existed");
        assert_eq!(old.density_extension, rac_core::DensityExtension::Raw);
        // A setting a format-1 file has is read as it is.
        saved.insert("logit_decay".into(), 0.5.into());
        assert_eq!(read(&dir, &saved).unwrap().logit_decay, 0.5);
        // A newer format is refused with the fix.
        let mut newer = saved_map(&c);
        newer.insert(FORMAT_KEY.into(), (CONFIG_FORMAT + 1).into());
        let msg = format!("{:#}", read(&dir, &newer).unwrap_err());
        assert!(
            msg.contains("cannot read") && msg.contains("newer"),
            "{msg}"
        );
    }
}
