//! The learner's hyperparameters, shared by the continuous and the discrete learner.

use rac_core::DensityExtension;
use serde::{Deserialize, Serialize};

/// Hyperparameters of the learner (SAC's published defaults).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
    #[serde(default)]
    pub density_extension: DensityExtension,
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
        }
    }
}
