//! The run configuration: defaults (SAC's published settings), then a TOML file (`--config`,
//! unknown keys rejected), then command-line flags; the resolved config is saved in the run
//! directory as `config.json`.

use super::device::DeviceArg;
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Lambda as given: a number (fixed, as in the paper) or `"auto"` (learned, see
/// `rac_agent::temperature`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum LambdaArg {
    Value(f64),
    Word(String),
}

impl LambdaArg {
    /// Parses `--lambda`: a number or `auto`.
    pub fn parse(text: &str) -> Result<Self, String> {
        match text.trim() {
            "auto" => Ok(LambdaArg::Word("auto".into())),
            t => t
                .parse::<f64>()
                .map(LambdaArg::Value)
                .map_err(|_| format!("'{t}' is neither a number nor `auto`")),
        }
    }

    /// `Some(value)` for a fixed lambda, `None` for `auto`; any other word is an error.
    pub fn fixed(&self) -> Result<Option<f64>> {
        match self {
            LambdaArg::Value(v) => Ok(Some(*v)),
            LambdaArg::Word(w) if w == "auto" => Ok(None),
            LambdaArg::Word(w) => {
                anyhow::bail!("lambda = \"{w}\" is neither a number nor \"auto\"")
            }
        }
    }
}

/// Every setting of a training run. In a TOML file every key is optional.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunConfig {
    /// Environment name (`rac-train envs` lists them).
    pub env: String,
    /// Regularizer spec, e.g. `shannon` (= SAC), `tsallis`, `cos`, `exp`, `0.5*tsallis + shannon`.
    pub reg: String,
    /// Regularization coefficient lambda > 0 (SAC's temperature alpha for shannon), or `"auto"`.
    pub lambda: LambdaArg,
    /// With `lambda = "auto"`: the initial lambda.
    pub lambda_init: f64,
    /// With `lambda = "auto"`: the target of E[phi(pi)]; default: `rac_agent::temperature`'s
    /// (SAC's -dim(A) carried to phi for continuous actions, `target_kappa * phi(1/|A|)` for
    /// discrete ones).
    pub lambda_target: Option<f64>,
    /// With `lambda = "auto"` and discrete actions: the fraction of the uniform policy's H_phi.
    pub target_kappa: f64,
    /// Continuous actions: how phi is evaluated on densities above 1 (`tangent`, the C^1
    /// extension of `rac_core::regularizer::density`, or `raw`, the paper's functions). A saved
    /// config.json without this key was written before the extension existed: it reads as `raw`.
    pub density_extension: rac_core::DensityExtension,
    pub total_steps: usize,
    pub seed: u64,
    /// Where everything of the run goes; default `runs/<env>-<reg>-s<seed>`.
    pub run_dir: Option<PathBuf>,
    pub eval_every: usize,
    pub eval_episodes: usize,
    /// Save `RUN_DIR/checkpoint/` every N steps (and at the end, on Ctrl-C and on a NaN).
    pub checkpoint_every: usize,
    /// Uniform-random steps before learning starts.
    pub learning_starts: usize,
    pub batch_size: usize,
    pub buffer_size: usize,
    /// Discount.
    pub gamma: f64,
    /// Polyak coefficient of the target critics.
    pub tau: f64,
    /// Adam learning rate of actor and critics.
    pub lr: f64,
    /// Hidden layer sizes of actor and critics.
    pub hidden: Vec<usize>,
    /// Adam's epsilon (1e-8 as in PyTorch and SAC; the paper's Atari runs: 1.5e-3).
    pub adam_eps: f64,
    /// Update the target critics every this many gradient steps (with `tau`; the paper's Atari
    /// runs: `tau = 1` every 10000 steps).
    pub target_update_interval: u64,
    /// Env steps between rounds of updates (SB3's `train_freq`; the paper's Atari runs: 4).
    pub train_freq: usize,
    /// Gradient steps per round.
    pub gradient_steps: usize,
    /// Save the replay buffer in checkpoints too (its raw bytes: ~108 MB for a full 1e6 Hopper
    /// buffer), so that `--resume` continues with it instead of refilling.
    pub save_buffer: bool,
    /// The Burn backend (`flex`, `ndarray`, `wgpu`).
    pub device: DeviceArg,
    /// Stop as soon as a greedy evaluation's mean return reaches this (SB3's
    /// `StopTrainingOnRewardThreshold`); a checkpoint is saved.
    pub stop_return: Option<f64>,
}

impl Default for RunConfig {
    fn default() -> Self {
        RunConfig {
            env: String::new(),
            reg: "shannon".into(),
            lambda: LambdaArg::Value(0.2),
            lambda_init: 1.0,
            lambda_target: None,
            target_kappa: 0.5,
            density_extension: rac_core::DensityExtension::Tangent,
            total_steps: 1_000_000,
            seed: 0,
            run_dir: None,
            eval_every: 5000,
            eval_episodes: 10,
            checkpoint_every: 50_000,
            learning_starts: 5000,
            batch_size: 256,
            buffer_size: 1_000_000,
            gamma: 0.99,
            tau: 0.005,
            lr: 3e-4,
            hidden: vec![256, 256],
            adam_eps: 1e-8,
            target_update_interval: 1,
            train_freq: 1,
            gradient_steps: 1,
            stop_return: None,
            device: DeviceArg::Flex,
            save_buffer: false,
        }
    }
}

impl RunConfig {
    /// The learner's part of the config.
    pub fn rac_config(&self) -> rac_agent::continuous::RacConfig {
        rac_agent::continuous::RacConfig {
            gamma: self.gamma,
            tau: self.tau,
            lr: self.lr,
            hidden: self.hidden.clone(),
            adam_eps: self.adam_eps,
            target_update_interval: self.target_update_interval,
            density_extension: self.density_extension,
        }
    }

    /// Reads a TOML file; a misspelled key is an error that lists the valid ones.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read the config file {}", path.display()))?;
        toml::from_str(&text)
            .map_err(|e| anyhow::anyhow!("config file {}: {}", path.display(), e.message()))
            .with_context(|| {
                "fix the key or value named above (every key is listed in configs/README.md)"
                    .to_string()
            })
    }

    /// The saved config of a run (`RUN_DIR/config.json`), to resume or evaluate it.
    pub fn from_run_dir(run_dir: &Path) -> Result<Self> {
        let path = run_dir.join("config.json");
        let text = std::fs::read_to_string(&path).with_context(|| {
            format!(
                "{} is not a rac run directory (no config.json)",
                run_dir.display()
            )
        })?;
        let mut c: RunConfig = serde_json::from_str(&text)
            .with_context(|| format!("{} is not a rac run config", path.display()))?;
        if !text.contains("\"density_extension\"") {
            // Written before the continuous face was extended: the run used the raw face.
            c.density_extension = rac_core::DensityExtension::Raw;
        }
        c.run_dir = Some(run_dir.to_path_buf());
        Ok(c)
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

    #[test]
    fn a_saved_config_without_density_extension_reads_as_raw() {
        let dir = crate::scratch::Scratch::new("config_density");
        let mut saved = serde_json::to_value(RunConfig {
            env: "Hopper".into(),
            ..RunConfig::default()
        })
        .unwrap();
        assert_eq!(saved["density_extension"], "tangent", "new runs record it");
        std::fs::write(dir.join("config.json"), saved.to_string()).unwrap();
        let now = RunConfig::from_run_dir(&dir).unwrap();
        assert_eq!(now.density_extension, rac_core::DensityExtension::Tangent);
        saved.as_object_mut().unwrap().remove("density_extension");
        std::fs::write(dir.join("config.json"), saved.to_string()).unwrap();
        let old = RunConfig::from_run_dir(&dir).unwrap();
        assert_eq!(old.density_extension, rac_core::DensityExtension::Raw);
    }
}
