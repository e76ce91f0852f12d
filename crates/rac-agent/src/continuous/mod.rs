//! One RAC learner step for continuous actions (Algorithm 1 of the paper, as SAC implements it):
//! a critic step on `L_Q = sum_i E[(Q_i(s, a) - y)^2]`, an actor step on
//! `J_pi = E[-lambda phi(pi(a|s)) - min_i Q_i(s, a)]`, then Polyak averaging of the target critics.
//! The learner lives on an autodiff device; target critics and acting use `valid()` copies.
//! The parts both learners share (the optimizers, the order of an update) are in [`crate::learner::rac`].

use self::actor::TanhGaussianActor;
use self::critic::TwinQ;
use self::losses::{actor_loss, critic_loss, critic_target, discount};
use crate::learner::agent::{
    f32_row, normal, normal_values, obs_row, obs_rows, Action, Learner, Minibatch, Mode, Policy,
};
use crate::learner::diagnostics::Diagnostics;
use crate::learner::rac::{learner_state_methods, ActorHalf, CriticHalf, Rac};
use crate::learner::temperature::LambdaSetting;
use crate::learner::update::{scalar, values};
use burn::module::Module;
use burn::tensor::{Device, Distribution, Tensor};
use rac_core::{DensityPhi, SharedRegularizer};
use rand::RngCore;

pub mod actor;
pub mod critic;
pub mod losses;

pub use crate::learner::config::RacConfig;
pub use crate::learner::rac::NonFinite;
pub use crate::learner::update::{Batch, UpdateCounter, UpdateMetrics};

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
    /// learned, its step (see [`crate::learner::rac`]). On a non-finite loss nothing is changed and the
    /// error says which loss.
    ///
    /// The noise of both reparameterized samples comes from the device's generator; see
    /// [`Self::update_with_noise`] to give it.
    pub fn update(&mut self, batch: &Batch) -> Result<UpdateMetrics, NonFinite> {
        // Both noises are drawn here, in a fixed order, so that a seed gives the same run
        // although the two halves run on two threads.
        let [b, act_dim] = batch.action.dims();
        let plain = batch.obs.device().inner();
        let normal = || Tensor::random([b, act_dim], Distribution::Normal(0.0, 1.0), &plain);
        let (eps_next, eps_pi) = (normal(), normal());
        self.update_with_noise(batch, eps_next, eps_pi)
    }

    /// [`Self::update`] with the standard-normal noise of its two samples given (`[batch,
    /// act_dim]` each, on the plain device): `eps_next` for `a' ~ pi(.|s')` in the critic target,
    /// `eps_pi` for `a ~ pi(.|s)` in the actor loss. A caller that draws them from its own
    /// generator owns every random number of the update (rac-train does, so that a checkpoint
    /// holds the generator and a resumed run continues bit for bit).
    ///
    /// The whole update, in order: Algorithm 1's inner loop (Section 4 of the paper), which is
    /// SAC's (Haarnoja et al. 2018, Algorithm 1) with `alpha = lambda` and `-log pi` replaced by
    /// `phi(pi)`:
    /// 1. the critic half, eq. (9): `a' ~ pi(.|s')`; the target
    ///    `y = r + gamma (1 - d) (min_i Qbar_i(s', a') + lambda phi(pi(a'|s')))`; the loss
    ///    `L_Q = E[(Q_1(s, a) - y)^2] + E[(Q_2(s, a) - y)^2]`;
    /// 2. the actor half, eq. (10) with Appendix H.3's reparameterization:
    ///    `a = tanh(mu(s) + sigma(s) eps)`; `J_pi = E[-lambda phi(pi(a|s)) - min_i Q_i(s, a)]`;
    /// 3. both losses finite: `theta_Q <- Adam(grad L_Q)`, `theta_pi <- Adam(grad J_pi)` and the
    ///    Polyak step `theta_bar <- tau theta_Q + (1 - tau) theta_bar` (`learner::steps`);
    /// 4. a learned lambda: one Adam step on `J(lambda) = lambda (H_phi - target)`
    ///    ([`crate::learner::temperature`]).
    ///
    /// Steps 1 and 2 are written here; `Rac::update_with` runs them (side by side on two
    /// threads, or critic first), checks them and takes steps 3 and 4, the same for every
    /// learner.
    pub fn update_with_noise(
        &mut self,
        batch: &Batch,
        eps_next: Tensor<2>,
        eps_pi: Tensor<2>,
    ) -> Result<UpdateMetrics, NonFinite> {
        let (gamma, lambda) = (self.config.gamma, self.state.temperature.lambda());
        let (diagnose, lambda_ref) = (self.diagnose, &lambda);
        let phi = DensityPhi::new(self.reg.clone(), self.config.density_extension);
        let phi = &phi;
        // Step 1, the critic half (Section 4, eq. (9)).
        let critic_half = |critic: &TwinQ, target: &TwinQ, actor: &TanhGaussianActor| {
            // a' = tanh(mu(s') + sigma(s') eps_next) ~ pi(.|s'), without gradients.
            let next_obs = batch.next_obs.clone().inner();
            let next = actor.valid().sample_with(next_obs.clone(), eps_next);
            // y = r + gamma (1 - d) (min_i Qbar_i(s', a') + lambda phi(pi(a'|s'))).
            let y = critic_target(
                batch.reward.clone().inner(),
                discount(batch.terminated.clone().inner(), gamma),
                target.min_q(next_obs, next.action),
                next.log_prob,
                phi,
                lambda_ref.clone(),
            );
            // L_Q = E[(Q_1(s, a) - y)^2] + E[(Q_2(s, a) - y)^2] and its gradients.
            let (q1, q2) = critic.forward(batch.obs.clone(), batch.action.clone());
            let loss_q = critic_loss(q1.clone(), q2.clone(), y.clone().autodiff());
            CriticHalf::new(loss_q, [q1, q2], y, critic, diagnose)
        };
        // Step 2, the actor half (Section 4, eq. (10); Appendix H.3).
        let actor_half = |actor: &TanhGaussianActor, critic: &TwinQ| {
            // a = tanh(mu(s) + sigma(s) eps_pi), reparameterized: gradients reach the actor.
            let sample = actor.sample_with(batch.obs.clone(), eps_pi.autodiff());
            // min_i Q_i(s, a) through the critics as constants.
            let q_min = critic
                .valid()
                .min_q(batch.obs.clone().inner(), sample.action.clone());
            // H_phi = E[phi(pi(a|s))], the learned lambda's signal (crate::learner::temperature).
            let h_phi = phi
                .phi_from_log_prob_t(sample.log_prob.clone().inner())
                .mean();
            // The entropy estimate E[-ln pi(a|s)] at the samples, when diagnosing.
            let diag = diagnose.then(|| Diagnostics {
                entropy: Some(-scalar(sample.log_prob.clone().inner().mean())),
                ..Diagnostics::default()
            });
            // J_pi = E[-lambda phi(pi(a|s)) - min_i Q_i(s, a)] and its gradients.
            let loss_pi = actor_loss(sample.log_prob, q_min, phi, lambda_ref.clone());
            ActorHalf::new(loss_pi, actor, h_phi, None, diag)
        };
        // Steps 3 and 4 (crate::learner::rac, crate::learner::steps): both halves in the configured order; both
        // finite, the Adam steps, Polyak theta_bar <- tau theta + (1 - tau) theta_bar and the
        // lambda step.
        self.update_with(&lambda, critic_half, actor_half)
    }
}

impl Policy for ContinuousRac {
    fn act(
        &self,
        obs: &[f64],
        mode: Mode,
        dev: &Device,
        rng: &mut dyn RngCore,
    ) -> Result<Action, NonFinite> {
        match mode {
            Mode::Explore => {
                let eps = normal(rng, 1, self.state.actor.act_dim(), dev);
                let action = self
                    .state
                    .actor
                    .valid()
                    .sample_with(obs_row(obs, dev), eps)
                    .action;
                Ok(Action::Continuous(values(action)))
            }
            Mode::Greedy => Ok(self.greedy(&f32_row(obs), 1, dev)?.remove(0)),
        }
    }

    fn greedy(&self, obs: &[f32], rows: usize, dev: &Device) -> Result<Vec<Action>, NonFinite> {
        let action = values(
            self.state
                .actor
                .valid_deterministic(obs_rows(obs, rows, dev)),
        );
        Ok(action
            .chunks(self.state.actor.act_dim())
            .map(|row| Action::Continuous(row.to_vec()))
            .collect())
    }
}

impl Learner for ContinuousRac {
    fn update(
        &mut self,
        batch: Minibatch<'_>,
        dev: &Device,
        rng: &mut dyn RngCore,
    ) -> Result<UpdateMetrics, NonFinite> {
        // Both noises are drawn in a fixed order and go up with the batch, in one transfer.
        let n = batch.len() * self.state.actor.act_dim();
        let (eps_next, eps_pi) = (normal_values(rng, n), normal_values(rng, n));
        let up = batch.on_device(&[&eps_next, &eps_pi], dev);
        let mut noise = up.extra.into_iter().map(Tensor::inner);
        let (eps_next, eps_pi) = (noise.next().expect("two"), noise.next().expect("two"));
        self.update_with_noise(&up.batch, eps_next, eps_pi)
    }

    fn q_values(&self, obs: &[f32], actions: &[f32], dev: &Device) -> Vec<f64> {
        let (act_dim, rows) = (
            self.state.actor.act_dim(),
            actions.len() / self.state.actor.act_dim(),
        );
        if rows == 0 {
            return Vec::new();
        }
        let x = Tensor::<1>::from_floats(obs, dev).reshape([rows as i32, -1]);
        let a = Tensor::<1>::from_floats(actions, dev).reshape([rows as i32, act_dim as i32]);
        values(self.state.critic.valid().min_q(x, a))
    }

    learner_state_methods!();
}
