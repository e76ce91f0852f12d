//! Every setting of a training run, defined once: name, type, default, the default as the docs
//! show it, and its doc line. From this one table come the [`RunConfig`] struct (TOML keys,
//! `config.json`, unknown keys rejected), its `Default`, the training flags of the command line
//! ([`SettingFlags`]: `--KEY` with the doc line as its help and the default in brackets), the
//! `--set KEY=VALUE` overrides, which settings `--resume` may change, each setting's validation
//! (a [`Rule`] per row, [`RunConfig::check_rows`]) and the table of configs/README.md
//! ([`markdown_table`], checked by a test). The rows marked `learner` are the learner's
//! settings: their defaults are `rac_agent::learner::config::RacConfig`'s own, and
//! [`RunConfig::rac_config`] hands them to the agent (generated from the rows; a test checks
//! that they are exactly RacConfig's fields).

use crate::train::settings::device::DeviceArg;
use crate::train::settings::lambda_arg::LambdaArg;
use crate::train::settings::placement_arg::PlacementArg;
use crate::train::settings::save_buffer::SaveBuffer;
use anyhow::{bail, Result};
use rac_agent::learner::config::{RacConfig, UpdateOrder};
pub use rules::{Checked, Rule};

pub(crate) mod config;
pub(crate) mod device;
pub(crate) mod lambda_arg;
pub(crate) mod placement_arg;
mod rules;
pub(crate) mod save_buffer;
use rac_core::DensityExtension;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// A setting's type and the type its flag parses: the same, except that an optional setting
/// (`Option<T>`, unset by default) takes a plain `T` on the command line.
pub trait Setting {
    /// What `--KEY VALUE` parses.
    type Flag;
    /// The setting given by a flag.
    fn from_flag(flag: Self::Flag) -> Self;
}

macro_rules! plain_settings {
    ($($t:ty),*) => {$(
        impl Setting for $t {
            type Flag = $t;
            fn from_flag(flag: $t) -> $t {
                flag
            }
        }
    )*};
}
plain_settings!(
    String,
    f64,
    usize,
    u64,
    bool,
    Vec<usize>,
    LambdaArg,
    DensityExtension,
    DeviceArg,
    SaveBuffer,
    UpdateOrder,
    PlacementArg
);

impl<T> Setting for Option<T> {
    type Flag = T;
    fn from_flag(flag: T) -> Option<T> {
        Some(flag)
    }
}

/// One row of the settings table, for documentation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SettingDoc {
    /// What its value must be (checked by [`RunConfig::check_rows`]).
    pub rule: Rule,
    /// Whether the learner takes it (`rac_agent::learner::config::RacConfig` has a field of its name,
    /// whose default is the row's).
    pub learner: bool,
    /// The TOML key (the flag is `--` with dashes for underscores).
    pub key: &'static str,
    /// The default as the docs show it.
    pub default: &'static str,
    /// The doc line.
    pub doc: &'static str,
    /// Whether the setting defines the run, so that `--resume` refuses to change it (the others,
    /// e.g. total_steps or eval_every, may change).
    pub fixed_on_resume: bool,
}

/// A row's last word: `fixed` (defines the run; `--resume` cannot change it) or `may_change`.
macro_rules! on_resume {
    (fixed) => {
        true
    };
    (may_change) => {
        false
    };
}

/// A row of the learner (its last word `learner`): `config.KEY` set from `run.KEY`; other rows:
/// nothing.
macro_rules! learner_row {
    ($run:ident, $config:ident, $name:ident) => {};
    ($run:ident, $config:ident, $name:ident, learner) => {
        $config.$name = ToLearner::to_learner(&$run.$name, $run);
    };
}

macro_rules! settings {
    ($(
        $(#[doc = $doc:literal])+
        $(#[arg($($arg:tt)*)])?
        $name:ident: $ty:ty = $default:expr, $shown:literal, $resume:ident, $rule:ident $(, $learner:ident)?;
    )*) => {
        /// Every setting of a training run (see [`SETTINGS`] for the table). In a TOML file every
        /// key is optional; an unknown key is an error.
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields, default)]
        pub struct RunConfig {
            $( $(#[doc = $doc])+ pub $name: $ty, )*
        }

        impl Default for RunConfig {
            fn default() -> Self {
                RunConfig { $( $name: $default, )* }
            }
        }

        impl RunConfig {
            /// Every row's rule ([`Rule`]): the first setting whose value breaks it, as an error
            /// that names the key, the value and the flag.
            pub fn check_rows(&self) -> Result<()> {
                $( check_row(stringify!($name), $shown, &self.$name, Rule::$rule)?; )*
                Ok(())
            }

            /// The learner's part of the settings, its rows (those marked `learner`) as the
            /// agent takes them.
            pub fn rac_config(&self) -> RacConfig {
                let run = self;
                let mut config = RacConfig::default();
                $( learner_row!(run, config, $name $(, $learner)?); )*
                config
            }
        }

        /// The training flags, one per setting: `--KEY VALUE` (underscores as dashes); a flag
        /// left out keeps the value of the config file or the default.
        #[derive(Debug, Default, clap::Args)]
        #[allow(missing_docs)] // each field's doc is its help line, from the table
        pub struct SettingFlags {
            $(
                #[arg(long, help = concat!($($doc,)+ " [", $shown, "]").trim_start() $(, $($arg)*)?)]
                pub $name: Option<<$ty as Setting>::Flag>,
            )*
        }

        impl SettingFlags {
            /// Sets every setting whose flag was given.
            pub fn apply(self, config: &mut RunConfig) {
                $( if let Some(v) = self.$name { config.$name = Setting::from_flag(v); } )*
            }
        }

        /// The settings table: key, default and doc line of every setting, in order.
        pub const SETTINGS: &[SettingDoc] = &[
            $( SettingDoc {
                key: stringify!($name),
                default: $shown,
                doc: concat!($($doc),+),
                fixed_on_resume: on_resume!($resume),
                rule: Rule::$rule,
                learner: is_learner!($($learner)?),
            }, )*
        ];
    };
}

/// Whether a row's optional last word is `learner`.
macro_rules! is_learner {
    () => {
        false
    };
    (learner) => {
        true
    };
}

/// `value` of setting `key` against its row's `rule`: an error naming the key, what it must be,
/// the value and the flag (with the default, `shown`).
fn check_row<T: Checked + std::fmt::Debug>(
    key: &str,
    shown: &str,
    value: &T,
    rule: Rule,
) -> Result<()> {
    match value.keeps(rule) {
        Some(true) => Ok(()),
        Some(false) => bail!(
            "{key} must be {} (got {value:?}): set --{} (the default is {shown})",
            rule.text(),
            key.replace('_', "-")
        ),
        None => bail!("the settings table gives {key} a rule its type cannot keep ({rule:?})"),
    }
}

/// A learner row's value as `RacConfig` takes it: the same, except the optimizer's placement,
/// resolved for the run's device.
trait ToLearner {
    type Learner;
    fn to_learner(&self, run: &RunConfig) -> Self::Learner;
}

macro_rules! same_for_learner {
    ($($t:ty),*) => {$(
        impl ToLearner for $t {
            type Learner = $t;
            fn to_learner(&self, _: &RunConfig) -> $t {
                self.clone()
            }
        }
    )*};
}
same_for_learner!(f64, u64, Vec<usize>, DensityExtension, UpdateOrder);

impl ToLearner for PlacementArg {
    type Learner = rac_agent::learner::config::Placement;
    fn to_learner(&self, run: &RunConfig) -> Self::Learner {
        self.optimizer(run.device)
    }
}

// The table. A row: its doc lines (the help, the docs), optional clap arguments, then
// `key: type = default, "default as shown", on resume (fixed | may_change), rule[, learner]`.
settings! {
    /// Environment name (`rac-train envs` lists them), e.g. Hopper, Pendulum, CartPole.
    env: String = String::new(), "(required)", fixed, Any;
    /// Regularizer spec, e.g. shannon (= SAC), tsallis, cos, exp, `0.5*tsallis + shannon`.
    reg: String = "shannon".into(), "shannon", fixed, Any;
    /// Regularization coefficient lambda > 0 (SAC's temperature alpha for shannon), or `auto`
    /// to learn it (SAC's automatic temperature, generalized).
    #[arg(allow_negative_numbers = true, value_parser = LambdaArg::parse)]
    lambda: LambdaArg = LambdaArg::Value(0.2), "0.2", fixed, Any;
    /// With lambda auto: the initial lambda.
    lambda_init: f64 = 1.0, "1.0", fixed, Positive;
    /// With lambda auto: the target of E[phi(pi)]; by default SAC's -dim(A) carried to phi
    /// (continuous actions) or `target_kappa * phi(1/|A|)` (discrete; docs/regularizers.md).
    #[arg(allow_negative_numbers = true)]
    lambda_target: Option<f64> = None, "(per action space)", fixed, Finite;
    /// With lambda auto and discrete actions: the target as a fraction of the uniform policy's
    /// `phi(1/|A|)`.
    target_kappa: f64 = 0.5, "0.5", fixed, Positive;
    /// Continuous actions: phi on densities above 1, `tangent` (the C^1 extension that keeps
    /// Assumption 1 on all densities; shannon is unchanged) or `raw` (the paper's functions as
    /// they are). A saved config.json without this key was written before the extension
    /// existed and reads as `raw`.
    density_extension: DensityExtension = RacConfig::default().density_extension, "tangent", fixed, Any, learner;
    /// Environment steps.
    total_steps: usize = 1_000_000, "1000000", may_change, AtLeast1;
    /// Seed of the env, the networks and the sampling.
    seed: u64 = 0, "0", fixed, Any;
    /// Where everything of the run goes.
    run_dir: Option<PathBuf> = None, "runs/<env>-<reg>-s<seed>", may_change, Any;
    /// Evaluate the greedy policy every N steps (and at the last step).
    eval_every: usize = 5000, "5000", may_change, AtLeast1;
    /// Evaluation episodes played side by side, one batched forward pass per step for all
    /// of them: faster where greedy episodes are long (MinAtar, Atari). 1 plays them one after
    /// another; with more, an action can differ in the last bit from the one-by-one evaluation
    /// on layers wider than 256 (docs/design.md), so keep one value within a comparison.
    eval_batch: usize = 1, "1", may_change, AtLeast1;
    /// Episodes per evaluation.
    eval_episodes: usize = 10, "10", may_change, AtLeast1;
    /// Save RUN_DIR/checkpoint/ every N steps (also at the end, on Ctrl-C and on a NaN).
    checkpoint_every: usize = 50_000, "50000", may_change, AtLeast1;
    /// Uniform-random steps before learning starts.
    learning_starts: usize = 5000, "5000", fixed, Any;
    /// Minibatch size.
    batch_size: usize = 256, "256", fixed, AtLeast1;
    /// Replay buffer capacity (transitions).
    buffer_size: usize = 1_000_000, "1000000", fixed, AtLeast1;
    /// Discount gamma.
    gamma: f64 = RacConfig::default().gamma, "0.99", fixed, Unit, learner;
    /// Polyak coefficient tau of the target critics.
    tau: f64 = RacConfig::default().tau, "0.005", fixed, OpenUnit, learner;
    /// Adam learning rate of actor and critics.
    lr: f64 = RacConfig::default().lr, "3e-4", fixed, Positive, learner;
    /// Hidden layer sizes of actor and critics (comma separated on the command line).
    #[arg(value_parser = parse_hidden)]
    hidden: Vec<usize> = RacConfig::default().hidden, "256,256", fixed, Layers, learner;
    /// Adam's epsilon (PyTorch's and SAC's; the paper's Atari runs: 1.5e-3).
    adam_eps: f64 = RacConfig::default().adam_eps, "1e-8", fixed, Positive, learner;
    /// Update the target critics (with tau) every N gradient steps (the paper's Atari runs:
    /// tau = 1 every 10000).
    target_update_interval: u64 = RacConfig::default().target_update_interval, "1", fixed, AtLeast1, learner;
    /// Discrete sparse head only: the weight c of `c E_s[mean_a z_1(s, a)^2]`, a decay of the
    /// softmax branch's logits added to the policy loss, so that a saturated softmax cannot
    /// freeze the policy (0 turns it off; see `rac_agent::discrete::actor`). A saved
    /// config.json without this key was written before it existed and reads as 0.
    logit_decay: f64 = RacConfig::default().logit_decay, "0.01", fixed, NonNegative, learner;
    /// Env steps between rounds of updates (SB3's train_freq; the paper's Atari runs: 4).
    train_freq: usize = 1, "1", fixed, AtLeast1;
    /// Gradient steps per round.
    gradient_steps: usize = 1, "1", fixed, AtLeast1;
    /// The order of an update's halves: side-by-side (the actor on the critics before their
    /// step; both halves at once on two threads) or critic-first (the actor on the stepped
    /// critics, as SB3 and CleanRL do).
    update_order: UpdateOrder = RacConfig::default().update_order, "side-by-side", fixed, Any, learner;
    /// Put the replay buffer in checkpoints, so that --resume continues the run bit for bit:
    /// auto (when its storage is at most 2 GB: ~108 MB for a full 1e6 Hopper buffer), always
    /// or never (--resume then refills it).
    #[arg(num_args = 0..=1, default_missing_value = "always")]
    save_buffer: SaveBuffer = SaveBuffer::Auto, "auto", may_change, Any;
    /// Burn backend: flex (CPU), ndarray, wgpu or cuda (cuda:N for GPU N); each of the last
    /// three needs the cargo feature of its name.
    device: DeviceArg = DeviceArg::Flex, "flex", may_change, Any;
    /// Where the update's Adam, Polyak and lambda steps run: auto (host on the CPU backends,
    /// device on wgpu and cuda), host (the fused host Adam; every update's losses read back and
    /// checked) or device (tensor ops on the device; nothing read back inside an update, a
    /// divergence check every sync_every updates). The same numbers either way on flex.
    optimizer: PlacementArg = PlacementArg::Auto, "auto", may_change, Any, learner;
    /// With the device optimizer: updates between divergence checks (one read each); a failed
    /// check puts the learner back to its state at the last good one.
    sync_every: u64 = RacConfig::default().sync_every, "100", may_change, AtLeast1, learner;
    /// Where minibatches are drawn: auto (host on every backend, as measured so far), host (a
    /// sample of the host buffer, uploaded with the update's noise) or device (a copy of the
    /// buffer on the learner's device, all f32, one gather per minibatch: on the CPU backends
    /// a second buffer in memory, 4x for byte observations). The same draws and the same
    /// numbers either way.
    replay: PlacementArg = PlacementArg::Auto, "auto", may_change, Any;
    /// Stop once a greedy evaluation's mean return reaches this (a checkpoint is saved).
    #[arg(allow_negative_numbers = true)]
    stop_return: Option<f64> = None, "never", may_change, NotNan;
}

/// `--hidden 256,256`.
fn parse_hidden(text: &str) -> Result<Vec<usize>, String> {
    text.split(',')
        .map(|s| {
            s.trim().parse::<usize>().map_err(|_| {
                format!("'{text}' is not a comma-separated list of sizes, e.g. 256,256")
            })
        })
        .collect()
}

/// `KEY=VALUE` as a TOML key and value (a bare word is a string), as `--set` takes it.
pub fn parse_override(text: &str) -> Result<(String, toml::Value)> {
    let Some((key, value)) = text.split_once('=') else {
        bail!("--set {text}: want KEY=VALUE, e.g. --set total_steps=20000");
    };
    let (key, value) = (key.trim(), value.trim());
    let parsed = toml::from_str::<toml::Table>(&format!("v = {value}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(value.to_string()));
    Ok((key.to_string(), parsed))
}

impl RunConfig {
    /// Applies `--set KEY=VALUE` overrides (TOML values; a bare word is a string), checked as a
    /// config file's keys are: an unknown key or a bad value is an error naming it.
    pub fn apply_overrides(&mut self, overrides: &[String]) -> Result<()> {
        if overrides.is_empty() {
            return Ok(());
        }
        let mut table = match toml::Value::try_from(&*self)? {
            toml::Value::Table(t) => t,
            _ => unreachable!("a struct serializes to a table"),
        };
        let mut read = self.clone();
        for text in overrides {
            let (key, value) = parse_override(text)?;
            let Some(setting) = SETTINGS.iter().find(|s| s.key == key) else {
                let keys: Vec<_> = SETTINGS.iter().map(|s| s.key).collect();
                bail!(
                    "--set {text}: `{key}` is not a setting (the settings: {})",
                    keys.join(", ")
                );
            };
            table.insert(key, value);
            // Each override is read on its own, so that a bad value's error names it.
            read = toml::Value::Table(table.clone())
                .try_into()
                .map_err(|e: toml::de::Error| {
                    anyhow::anyhow!(
                        "--set {text}: {} (`{}` takes a value like its default, {})",
                        e.message(),
                        setting.key,
                        setting.default
                    )
                })?;
        }
        *self = read;
        Ok(())
    }
}

/// The settings table of configs/README.md, generated from [`SETTINGS`].
pub fn markdown_table() -> String {
    let mut out = String::from(
        "| key | default | valid | on `--resume` | meaning |\n|---|---|---|---|---|\n",
    );
    for s in SETTINGS {
        let doc = s
            .doc
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
            .replace('|', "\\|");
        let resume = if s.fixed_on_resume {
            "fixed"
        } else {
            "may change"
        };
        let valid = match s.rule {
            Rule::Any => "any",
            rule => rule.text(),
        };
        out.push_str(&format!(
            "| `{}` | `{}` | {valid} | {resume} | {doc} |\n",
            s.key, s.default
        ));
    }
    out
}

#[cfg(test)]
mod tests;
