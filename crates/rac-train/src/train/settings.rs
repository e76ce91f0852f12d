//! Every setting of a training run, defined once: name, type, default, the default as the docs
//! show it, and its doc line. From this one table come the [`RunConfig`] struct (TOML keys,
//! `config.json`, unknown keys rejected), its `Default`, the training flags of the command line
//! ([`SettingFlags`]: `--KEY` with the doc line as its help and the default in brackets), the
//! `--set KEY=VALUE` overrides, which settings `--resume` may change, and the table of configs/README.md ([`markdown_table`], checked
//! by a test). The learner's part is handed to the agent as `rac_agent::config::RacConfig`
//! ([`RunConfig::rac_config`]; a test checks that the two defaults agree).

use super::device::DeviceArg;
use super::lambda_arg::LambdaArg;
use super::placement_arg::PlacementArg;
use super::save_buffer::SaveBuffer;
use anyhow::{bail, Result};
use rac_agent::config::UpdateOrder;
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

macro_rules! settings {
    ($(
        $(#[doc = $doc:literal])+
        $(#[arg($($arg:tt)*)])?
        $name:ident: $ty:ty = $default:expr, $shown:literal, $resume:ident;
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
            }, )*
        ];
    };
}

settings! {
    /// Environment name (`rac-train envs` lists them), e.g. Hopper, Pendulum, CartPole.
    env: String = String::new(), "(required)", fixed;
    /// Regularizer spec, e.g. shannon (= SAC), tsallis, cos, exp, `0.5*tsallis + shannon`.
    reg: String = "shannon".into(), "shannon", fixed;
    /// Regularization coefficient lambda > 0 (SAC's temperature alpha for shannon), or `auto`
    /// to learn it (SAC's automatic temperature, generalized).
    #[arg(allow_negative_numbers = true, value_parser = LambdaArg::parse)]
    lambda: LambdaArg = LambdaArg::Value(0.2), "0.2", fixed;
    /// With lambda auto: the initial lambda.
    lambda_init: f64 = 1.0, "1.0", fixed;
    /// With lambda auto: the target of E[phi(pi)]; by default SAC's -dim(A) carried to phi
    /// (continuous actions) or `target_kappa * phi(1/|A|)` (discrete; docs/regularizers.md).
    #[arg(allow_negative_numbers = true)]
    lambda_target: Option<f64> = None, "(per action space)", fixed;
    /// With lambda auto and discrete actions: the target as a fraction of the uniform policy's
    /// `phi(1/|A|)`.
    target_kappa: f64 = 0.5, "0.5", fixed;
    /// Continuous actions: phi on densities above 1, `tangent` (the C^1 extension that keeps
    /// Assumption 1 on all densities; shannon is unchanged) or `raw` (the paper's functions as
    /// they are). A saved config.json without this key was written before the extension
    /// existed and reads as `raw`.
    density_extension: DensityExtension = DensityExtension::Tangent, "tangent", fixed;
    /// Environment steps.
    total_steps: usize = 1_000_000, "1000000", may_change;
    /// Seed of the env, the networks and the sampling.
    seed: u64 = 0, "0", fixed;
    /// Where everything of the run goes.
    run_dir: Option<PathBuf> = None, "runs/<env>-<reg>-s<seed>", may_change;
    /// Evaluate the greedy policy every N steps (and at the last step).
    eval_every: usize = 5000, "5000", may_change;
    /// Evaluation episodes played side by side, one batched forward pass per step for all
    /// of them: faster where greedy episodes are long (MinAtar, Atari). 1 plays them one after
    /// another; with more, an action can differ in the last bit from the one-by-one evaluation
    /// on layers wider than 256 (docs/design.md), so keep one value within a comparison.
    eval_batch: usize = 1, "1", may_change;
    /// Episodes per evaluation.
    eval_episodes: usize = 10, "10", may_change;
    /// Save RUN_DIR/checkpoint/ every N steps (also at the end, on Ctrl-C and on a NaN).
    checkpoint_every: usize = 50_000, "50000", may_change;
    /// Uniform-random steps before learning starts.
    learning_starts: usize = 5000, "5000", fixed;
    /// Minibatch size.
    batch_size: usize = 256, "256", fixed;
    /// Replay buffer capacity (transitions).
    buffer_size: usize = 1_000_000, "1000000", fixed;
    /// Discount gamma.
    gamma: f64 = 0.99, "0.99", fixed;
    /// Polyak coefficient tau of the target critics.
    tau: f64 = 0.005, "0.005", fixed;
    /// Adam learning rate of actor and critics.
    lr: f64 = 3e-4, "3e-4", fixed;
    /// Hidden layer sizes of actor and critics (comma separated on the command line).
    #[arg(value_parser = parse_hidden)]
    hidden: Vec<usize> = vec![256, 256], "256,256", fixed;
    /// Adam's epsilon (PyTorch's and SAC's; the paper's Atari runs: 1.5e-3).
    adam_eps: f64 = 1e-8, "1e-8", fixed;
    /// Update the target critics (with tau) every N gradient steps (the paper's Atari runs:
    /// tau = 1 every 10000).
    target_update_interval: u64 = 1, "1", fixed;
    /// Discrete sparse head only: the weight c of `c E_s[mean_a z_1(s, a)^2]`, a decay of the
    /// softmax branch's logits added to the policy loss, so that a saturated softmax cannot
    /// freeze the policy (0 turns it off; see `rac_agent::discrete::actor`). A saved
    /// config.json without this key was written before it existed and reads as 0.
    logit_decay: f64 = 0.01, "0.01", fixed;
    /// Env steps between rounds of updates (SB3's train_freq; the paper's Atari runs: 4).
    train_freq: usize = 1, "1", fixed;
    /// Gradient steps per round.
    gradient_steps: usize = 1, "1", fixed;
    /// The order of an update's halves: side-by-side (the actor on the critics before their
    /// step; both halves at once on two threads) or critic-first (the actor on the stepped
    /// critics, as SB3 and CleanRL do).
    update_order: UpdateOrder = UpdateOrder::SideBySide, "side-by-side", fixed;
    /// Put the replay buffer in checkpoints, so that --resume continues the run bit for bit:
    /// auto (when its storage is at most 2 GB: ~108 MB for a full 1e6 Hopper buffer), always
    /// or never (--resume then refills it).
    #[arg(num_args = 0..=1, default_missing_value = "always")]
    save_buffer: SaveBuffer = SaveBuffer::Auto, "auto", may_change;
    /// Burn backend: flex (CPU), ndarray, wgpu or cuda (cuda:N for GPU N); each of the last
    /// three needs the cargo feature of its name.
    device: DeviceArg = DeviceArg::Flex, "flex", may_change;
    /// Where the update's Adam, Polyak and lambda steps run: auto (host on the CPU backends,
    /// device on wgpu and cuda), host (the fused host Adam; every update's losses read back and
    /// checked) or device (tensor ops on the device; nothing read back inside an update, a
    /// divergence check every sync_every updates). The same numbers either way on flex.
    optimizer: PlacementArg = PlacementArg::Auto, "auto", may_change;
    /// With the device optimizer: updates between divergence checks (one read each); a failed
    /// check puts the learner back to its state at the last good one.
    sync_every: u64 = 100, "100", may_change;
    /// Where minibatches are drawn: auto (host on every backend, as measured so far), host (a
    /// sample of the host buffer, uploaded with the update's noise) or device (a copy of the
    /// buffer on the learner's device, all f32, one gather per minibatch: on the CPU backends
    /// a second buffer in memory, 4x for byte observations). The same draws and the same
    /// numbers either way.
    replay: PlacementArg = PlacementArg::Auto, "auto", may_change;
    /// Stop once a greedy evaluation's mean return reaches this (a checkpoint is saved).
    #[arg(allow_negative_numbers = true)]
    stop_return: Option<f64> = None, "never", may_change;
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
        for text in overrides {
            let (key, value) = parse_override(text)?;
            if !SETTINGS.iter().any(|s| s.key == key) {
                let keys: Vec<_> = SETTINGS.iter().map(|s| s.key).collect();
                bail!(
                    "--set {text}: `{key}` is not a setting (the settings: {})",
                    keys.join(", ")
                );
            }
            table.insert(key, value);
        }
        *self = toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| anyhow::anyhow!("--set: {}", e.message()))?;
        Ok(())
    }
}

/// The settings table of configs/README.md, generated from [`SETTINGS`].
pub fn markdown_table() -> String {
    let mut out = String::from("| key | default | on `--resume` | meaning |\n|---|---|---|---|\n");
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
        out.push_str(&format!(
            "| `{}` | `{}` | {resume} | {doc} |\n",
            s.key, s.default
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_agent_defaults_are_the_run_defaults() {
        assert_eq!(
            RunConfig::default().rac_config(),
            rac_agent::config::RacConfig::default()
        );
    }

    #[test]
    fn every_field_has_one_row_and_the_table_lists_it() {
        let json = serde_json::to_value(RunConfig::default()).unwrap();
        let fields: Vec<&String> = json.as_object().unwrap().keys().collect();
        assert_eq!(fields.len(), SETTINGS.len());
        let table = markdown_table();
        for s in SETTINGS {
            assert!(table.contains(&format!("| `{}` |", s.key)), "{}", s.key);
            assert!(!s.doc.trim().is_empty(), "{} has no doc line", s.key);
        }
    }

    #[test]
    fn overrides_set_values_and_name_bad_keys() {
        let mut c = RunConfig::default();
        c.apply_overrides(&[
            "total_steps=20000".into(),
            "reg=tsallis".into(),
            "lambda=auto".into(),
            "hidden=[64, 64]".into(),
            "stop_return=-150.5".into(),
        ])
        .unwrap();
        assert_eq!(c.total_steps, 20000);
        assert_eq!(c.reg, "tsallis");
        assert_eq!(c.lambda.fixed().unwrap(), None);
        assert_eq!(c.hidden, vec![64, 64]);
        assert_eq!(c.stop_return, Some(-150.5));
        let msg = format!(
            "{:#}",
            c.apply_overrides(&["lamda=0.1".into()]).unwrap_err()
        );
        assert!(
            msg.contains("`lamda` is not a setting") && msg.contains("lambda"),
            "{msg}"
        );
        let msg = format!(
            "{:#}",
            c.apply_overrides(&["total_steps=lots".into()]).unwrap_err()
        );
        assert!(msg.contains("--set"), "{msg}");
        let msg = format!(
            "{:#}",
            c.apply_overrides(&["total_steps".into()]).unwrap_err()
        );
        assert!(msg.contains("want KEY=VALUE"), "{msg}");
    }
}
