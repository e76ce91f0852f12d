//! One RAC learner step for continuous actions (Algorithm 1 of the paper, as SAC implements it):
//! a critic step on `L_Q = sum_i E[(Q_i(s, a) - y)^2]`, an actor step on
//! `J_pi = E[-lambda phi(pi(a|s)) - min_i Q_i(s, a)]`, then Polyak averaging of the target critics.
//! The learner lives on an autodiff device; target critics and acting use `valid()` copies.

use crate::actor::TanhGaussianActor;
use crate::critic::TwinQ;
use crate::losses::{actor_loss, critic_loss, critic_target};
use crate::polyak::polyak_update;
use crate::temperature::{LambdaSetting, Temperature};
use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Tensor};
use rac_core::{RegularizerExt, SharedRegularizer};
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
        }
    }
}

impl RacConfig {
    /// Adam with this config's epsilon (Burn's default is 1e-5).
    pub(crate) fn adam(&self) -> ModuleOptimizer {
        AdamConfig::new().with_epsilon(self.adam_eps as f32).init()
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

/// A loss or value that is not finite: training must stop.
#[derive(Debug, thiserror::Error)]
#[error("{what} is not finite ({value}); the last finite parameters are kept")]
pub struct NonFinite {
    pub what: &'static str,
    pub value: f64,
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

/// `value`, or the error naming `what` if it is not finite.
pub(crate) fn finite(what: &'static str, value: f64) -> Result<f64, NonFinite> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(NonFinite { what, value })
    }
}

/// The continuous-action RAC learner.
pub struct ContinuousRac {
    pub actor: TanhGaussianActor,
    pub critic: TwinQ,
    pub critic_target: TwinQ,
    actor_opt: ModuleOptimizer,
    critic_opt: ModuleOptimizer,
    pub reg: SharedRegularizer,
    /// Lambda, fixed or learned.
    pub temperature: Temperature,
    pub config: RacConfig,
    /// Updates done (restored from the loop state on resume).
    pub updates: UpdateCounter,
}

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
        let temperature = Temperature::new(lambda.into(), device);
        let actor = TanhGaussianActor::new(obs_dim, act_dim, &config.hidden, device);
        let critic = TwinQ::new(obs_dim, act_dim, &config.hidden, device);
        let critic_target = critic.valid();
        ContinuousRac {
            actor,
            critic,
            critic_target,
            actor_opt: config.adam(),
            critic_opt: config.adam(),
            reg,
            temperature,
            config,
            updates: UpdateCounter::default(),
        }
    }

    /// One gradient step of the critics and the actor, then the target update and, if lambda is
    /// learned, its step.
    /// On a non-finite loss nothing is changed and the error says which loss.
    pub fn update(&mut self, batch: &Batch) -> Result<UpdateMetrics, NonFinite> {
        let (gamma, lambda, lr) = (self.config.gamma, self.temperature.value(), self.config.lr);
        // Critic target from the target critics and a fresh a' ~ pi(.|s') (no gradients).
        let actor_now = self.actor.valid();
        let next_obs = batch.next_obs.clone().inner();
        let next = actor_now.sample(next_obs.clone());
        let next_q_min = self.critic_target.min_q(next_obs, next.action);
        let y = critic_target(
            batch.reward.clone().inner(),
            batch.terminated.clone().inner(),
            next_q_min,
            next.log_prob,
            self.reg.as_ref(),
            lambda,
            gamma,
        );
        let (q1, q2) = self.critic.forward(batch.obs.clone(), batch.action.clone());
        let q_mean = scalar((q1.clone() + q2.clone()).mean().mul_scalar(0.5).inner());
        let loss_q = critic_loss(q1, q2, y.autodiff());
        let critic_loss_value = finite("critic loss", scalar(loss_q.clone().inner()))?;

        // Actor loss through the current critics as constants.
        let sample = self.actor.sample(batch.obs.clone());
        let q_min = self
            .critic
            .valid()
            .min_q(batch.obs.clone().inner(), sample.action.clone());
        let h_phi = scalar(
            self.reg
                .phi_from_log_prob_t(sample.log_prob.clone().inner())
                .mean(),
        );
        let loss_pi = actor_loss(sample.log_prob, q_min, self.reg.as_ref(), lambda);
        let actor_loss_value = finite("actor loss", scalar(loss_pi.clone().inner()))?;

        let grads = GradientsParams::from_grads(loss_q.backward(), &self.critic);
        self.critic = self.critic_opt.step(lr, self.critic.clone(), grads);
        let grads = GradientsParams::from_grads(loss_pi.backward(), &self.actor);
        self.actor = self.actor_opt.step(lr, self.actor.clone(), grads);
        if self.updates.tick(self.config.target_update_interval) {
            self.critic_target =
                polyak_update(self.critic_target.clone(), &self.critic, self.config.tau);
        }
        self.temperature.update(h_phi, lr);
        Ok(UpdateMetrics {
            critic_loss: critic_loss_value,
            actor_loss: actor_loss_value,
            q_mean,
            lambda,
        })
    }
}

crate::checkpoint::impl_learner_checkpoint!(ContinuousRac);
