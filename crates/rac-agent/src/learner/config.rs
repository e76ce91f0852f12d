//! The learner's hyperparameters, shared by the continuous and the discrete learner.

use rac_core::DensityExtension;
use serde::{Deserialize, Serialize};

/// Hyperparameters of the learner (SAC's published defaults). Its `Default` is the one default of
/// these settings: rac-train's settings table takes its learner rows' defaults from it. A key
/// missing where it is read from a file takes the same default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RacConfig {
    /// Discount `gamma`.
    pub gamma: f64,
    /// Polyak coefficient `tau` of the target critics.
    pub tau: f64,
    /// Adam learning rate of actor and critics.
    pub lr: f64,
    /// Hidden sizes of actor and critics.
    pub hidden: Vec<usize>,
    /// Adam's epsilon (PyTorch's and SAC's 1e-8; the paper's Atari runs use 1.5e-3).
    pub adam_eps: f64,
    /// Update the target critics every this many updates (1 = Polyak every step, SAC; the
    /// paper's Atari runs copy them, `tau = 1`, every 10000 steps).
    pub target_update_interval: u64,
    /// How `phi` is evaluated on densities above 1 (continuous actions only; see
    /// `rac_core::regularizer::density`): the tangent extension (default) or the paper's
    /// functions as they are.
    pub density_extension: DensityExtension,
    /// The order of the two halves of an update (see [`UpdateOrder`]).
    pub update_order: UpdateOrder,
    /// The discrete sparse head's logit decay `c` (see `crate::discrete::actor`): the policy
    /// loss gets `c E_s[mean_a z_1(s, a)^2]`; 0 turns it off (the default, 0.01, was measured
    /// on CartPole). Ignored by the softmax head and by continuous actions.
    pub logit_decay: f64,
    /// Where the optimizer, Polyak and the lambda step run (see [`Placement`]).
    pub optimizer: Placement,
    /// With [`Placement::Device`]: the divergence guard reads its flag once every this many
    /// updates (`crate::learner::guard`); 0 is read as 1.
    pub sync_every: u64,
}

/// Where an update's optimizer step, Polyak average and lambda step run, and how often it
/// reads anything back to the host.
///
/// - `host` (the default, the fastest on CPU backends): Adam fused into one pass over each
///   parameter on the host (`crate::optim::adam`); each update reads its losses back (one read) and
///   refuses a non-finite one before it changes anything.
/// - `device`: Adam as device tensor ops (`crate::optim::adam_device`, the same arithmetic: bit for bit
///   equal on flex), lambda kept as a device tensor; an update reads nothing back unless its
///   metrics were asked for (`Agent::request_diagnostics`). A non-finite loss is found at the
///   next periodic check (every `sync_every` updates), which puts the learner back to its state
///   at the last good check (`crate::learner::guard`). Meant for GPU backends, where every read is a
///   synchronization.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Placement {
    /// The fused host Adam, a read and a check per update.
    #[default]
    Host,
    /// Everything on the device, a check every `sync_every` updates.
    Device,
}

impl std::str::FromStr for Placement {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "host" => Ok(Placement::Host),
            "device" => Ok(Placement::Device),
            other => Err(format!(
                "unknown optimizer placement '{other}': use 'host' or 'device' (or 'auto' in rac-train: host on CPU backends, device on GPUs)"
            )),
        }
    }
}

impl std::fmt::Display for Placement {
    fn fmt(&self, out: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        out.write_str(match self {
            Placement::Host => "host",
            Placement::Device => "device",
        })
    }
}

/// The order of an update's two halves.
///
/// - `side-by-side` (the default): the actor loss uses the critics as they were before this
///   update's critic step, so the critic half and the actor half are independent and run at
///   once on two threads (`crate::learner::threads`); the Adam steps follow. This is the order of the
///   SAC authors' reference implementation (softlearning, one graph) and of the paper's
///   Algorithm 1, which computes every gradient from the same parameters.
/// - `critic-first`: the critic steps first, then the actor loss is computed on the stepped
///   critics (Stable-Baselines3's and CleanRL's order); sequential. A non-finite actor loss then
///   leaves the critic step done.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum UpdateOrder {
    /// Both halves on the networks before the update, on two threads.
    #[default]
    SideBySide,
    /// The critic step first, then the actor on the stepped critics.
    CriticFirst,
}

impl std::str::FromStr for UpdateOrder {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "side-by-side" => Ok(UpdateOrder::SideBySide),
            "critic-first" => Ok(UpdateOrder::CriticFirst),
            other => Err(format!(
                "unknown update order '{other}': use 'side-by-side' (the default) or 'critic-first'"
            )),
        }
    }
}

impl std::fmt::Display for UpdateOrder {
    fn fmt(&self, out: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        out.write_str(match self {
            UpdateOrder::SideBySide => "side-by-side",
            UpdateOrder::CriticFirst => "critic-first",
        })
    }
}

impl Default for RacConfig {
    fn default() -> Self {
        RacConfig {
            gamma: 0.99,
            tau: 0.005,
            lr: 3e-4,
            hidden: vec![256, 256],
            adam_eps: 1e-8,
            target_update_interval: 1,
            density_extension: DensityExtension::Tangent,
            update_order: UpdateOrder::SideBySide,
            logit_decay: 0.01,
            optimizer: Placement::Host,
            sync_every: 100,
        }
    }
}
