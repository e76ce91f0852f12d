//! One RAC learner step for continuous actions (Algorithm 1 of the paper, as SAC implements it):
//! a critic step on `L_Q = sum_i E[(Q_i(s, a) - y)^2]`, an actor step on
//! `J_pi = E[-lambda phi(pi(a|s)) - min_i Q_i(s, a)]`, then Polyak averaging of the target critics.
//! The learner lives on an autodiff device; target critics and acting use `valid()` copies.
//! The parts both learners share (the optimizers, the order of an update) are in [`crate::rac`].

use crate::actor::TanhGaussianActor;
use crate::critic::TwinQ;
use crate::losses::{actor_loss, critic_target};
use crate::rac::{ActorHalf, CriticHalf, Rac};
use crate::temperature::LambdaSetting;
use burn::module::Module;
use burn::tensor::{Device, Distribution, Tensor};
use rac_core::{DensityExtension, DensityPhi, SharedRegularizer};
use serde::{Deserialize, Serialize};

pub use crate::rac::NonFinite;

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

/// Counts updates and says when the target critics are due (every `interval` updates).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct UpdateCounter {
    /// Updates done so far.
    pub done: u64,
}

impl UpdateCounter {
    /// Counts one update; true if the target update is due after it.
    pub fn tick(&mut self, interval: u64) -> bool {
        self.done += 1;
        self.done.is_multiple_of(interval.max(1))
    }
}

/// A minibatch on the learner's (autodiff) device. `terminated` is 1 for a terminal transition
/// (no bootstrap) and 0 otherwise, including time-limit truncations.
#[derive(Debug, Clone)]
pub struct Batch {
    pub obs: Tensor<2>,
    pub action: Tensor<2>,
    pub reward: Tensor<1>,
    pub next_obs: Tensor<2>,
    pub terminated: Tensor<1>,
}

/// What one update measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct UpdateMetrics {
    pub critic_loss: f64,
    pub actor_loss: f64,
    pub q_mean: f64,
    pub lambda: f64,
}

/// The first value of a tensor as `f64` (NaN if it cannot be read).
pub(crate) fn scalar(t: Tensor<1>) -> f64 {
    t.into_data()
        .convert::<f64>()
        .try_to_vec::<f64>()
        .ok()
        .and_then(|v| v.first().copied())
        .unwrap_or(f64::NAN)
}

/// The continuous-action RAC learner.
pub type ContinuousRac = Rac<TanhGaussianActor, TwinQ>;

impl ContinuousRac {
    /// Builds the networks on `device` (an autodiff device, e.g. `Device::flex().autodiff()`).
    pub fn new(
        obs_dim: usize,
        act_dim: usize,
        reg: SharedRegularizer,
        lambda: impl Into<LambdaSetting>,
        config: RacConfig,
        device: &Device,
    ) -> Self {
        let actor = TanhGaussianActor::new(obs_dim, act_dim, &config.hidden, device);
        let critic = TwinQ::new(obs_dim, act_dim, &config.hidden, device);
        Rac::assemble(actor, critic, reg, lambda.into(), config, device)
    }

    /// One gradient step of the critics and the actor, then the target update and, if lambda is
    /// learned, its step (see [`crate::rac`]). On a non-finite loss nothing is changed and the
    /// error says which loss.
    pub fn update(&mut self, batch: &Batch) -> Result<UpdateMetrics, NonFinite> {
        let (gamma, lambda) = (self.config.gamma, self.temperature.value());
        let phi = DensityPhi::new(self.reg.clone(), self.config.density_extension);
        let phi = &phi;
        // The noise of both samples is drawn here, in a fixed order, so that a seed gives the
        // same run although the two halves run on two threads.
        let [b, act_dim] = batch.action.dims();
        let plain = batch.obs.device().inner();
        let normal = || Tensor::random([b, act_dim], Distribution::Normal(0.0, 1.0), &plain);
        let (eps_next, eps_pi) = (normal(), normal());
        let critic_half = |critic: &TwinQ, target: &TwinQ, actor: &TanhGaussianActor| {
            // Critic target from the target critics and a fresh a' ~ pi(.|s') (no gradients).
            let next_obs = batch.next_obs.clone().inner();
            let next = actor.valid().sample_with(next_obs.clone(), eps_next);
            let y = critic_target(
                batch.reward.clone().inner(),
                batch.terminated.clone().inner(),
                target.min_q(next_obs, next.action),
                next.log_prob,
                phi,
                lambda,
                gamma,
            );
            let (q1, q2) = critic.forward(batch.obs.clone(), batch.action.clone());
            CriticHalf::new(q1, q2, y, critic)
        };
        let actor_half = |actor: &TanhGaussianActor, critic: &TwinQ| {
            // Actor loss through the current critics as constants.
            let sample = actor.sample_with(batch.obs.clone(), eps_pi.autodiff());
            let q_min = critic
                .valid()
                .min_q(batch.obs.clone().inner(), sample.action.clone());
            let h_phi = scalar(
                phi.phi_from_log_prob_t(sample.log_prob.clone().inner())
                    .mean(),
            );
            let loss_pi = actor_loss(sample.log_prob, q_min, phi, lambda);
            ActorHalf::new(loss_pi, actor, h_phi, None)
        };
        self.update_with(critic_half, actor_half).map(|(m, _)| m)
    }
}
