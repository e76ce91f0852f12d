//! RAC for discrete actions (the paper's Appendix H.2): twin Q networks with `|A|` outputs, a
//! policy head that can put exact zeros on actions, and losses that take the exact expectation
//! over actions, using `f(x) = x phi(x)` so that `pi = 0` is safe (Assumption 2: `f(0) = 0`).

use crate::learner::agent::{f32_row, obs_row, obs_rows, Action, Learner, Minibatch, Mode, Policy};
use crate::learner::config::RacConfig;
use crate::learner::diagnostics::Diagnostics;
use crate::learner::losses::{critic_loss, discount};
use crate::learner::rac::NonFinite;
use crate::learner::rac::{learner_state_methods, ActorHalf, CriticHalf, Rac};
use crate::learner::temperature::LambdaSetting;
use crate::learner::update::{scalar, values, UpdateMetrics};
use burn::module::Module;
use burn::tensor::{Device, Int, Tensor};
use rac_core::{RegularizerExt, SharedRegularizer};
use rand::{Rng, RngCore};

pub mod actor;
pub mod critic;
pub mod losses;

pub use actor::{relu_leaky_backward, DiscreteActor, RELU_BACKWARD_LEAK, RELU_BRANCH_BIAS};
pub use critic::DiscreteTwinQ;
pub use losses::{discrete_actor_loss, discrete_critic_target};

/// A discrete minibatch: `action` holds action indices.
#[derive(Debug, Clone)]
pub struct DiscreteBatch {
    /// Observations `s`, `[batch, obs_dim]` (grids flattened).
    pub obs: Tensor<2>,
    /// Action indices `a`, `[batch]`.
    pub action: Tensor<1, Int>,
    /// Rewards `r`, `[batch]`.
    pub reward: Tensor<1>,
    /// Next observations `s'`, like `obs`.
    pub next_obs: Tensor<2>,
    /// 1 for a terminal transition, else 0, `[batch]`.
    pub terminated: Tensor<1>,
}

/// The discrete-action RAC learner.
pub type DiscreteRac = Rac<DiscreteActor, DiscreteTwinQ>;

impl DiscreteRac {
    /// The head is a softmax for regularizers that cannot be sparse (shannon, mix), the paper's
    /// softmax-times-ReLU head otherwise. `obs_shape` is `[obs_dim]` for vectors, `[H, W, C]`
    /// for grids (MinAtar's CNN).
    pub fn new(
        obs_shape: &[usize],
        n_actions: usize,
        reg: SharedRegularizer,
        lambda: impl Into<LambdaSetting>,
        config: RacConfig,
        device: &Device,
    ) -> Self {
        let actor = DiscreteActor::new(
            obs_shape,
            n_actions,
            &config.hidden,
            reg.can_be_sparse(),
            device,
        );
        let critic = DiscreteTwinQ::new(obs_shape, n_actions, &config.hidden, device);
        Rac::assemble(actor, critic, reg, lambda.into(), config, device)
    }

    /// One update; the metrics hold the policy's sparsity on the batch. In order (Algorithm 1
    /// of the paper with Appendix H.2's exact expectations over actions; SAC's Algorithm 1,
    /// Haarnoja et al. 2018, with `alpha = lambda` and `-log pi` replaced by `phi(pi)`):
    /// 1. the critic half, eq. (9):
    ///    `y = r + gamma (1 - d) sum_a' pi(a'|s') (min_i Qbar_i(s', a') + lambda phi(pi(a'|s')))`,
    ///    `L_Q = E[(Q_1(s, a) - y)^2] + E[(Q_2(s, a) - y)^2]` at the stored actions;
    /// 2. the actor half, eq. (10): `J_pi = E_s[-lambda sum_a f(pi) - sum_a pi min_i Q_i]`
    ///    (`f(x) = x phi(x)`), plus the sparse head's logit decay;
    /// 3. both losses finite: the Adam steps of both networks and the Polyak step of the target
    ///    critics (`learner::steps`);
    /// 4. a learned lambda: one Adam step on `J(lambda) = lambda (H_phi - target)`.
    ///
    /// Steps 1 and 2 are written here; `Rac::update_with` runs them (side by side on two
    /// threads, or critic first), checks them and takes steps 3 and 4.
    pub fn update(&mut self, batch: &DiscreteBatch) -> Result<UpdateMetrics, NonFinite> {
        let (gamma, lambda) = (self.config.gamma, self.state.temperature.lambda());
        let lambda_ref = &lambda;
        let (diagnose, logit_decay) = (self.diagnose, self.config.logit_decay);
        let reg = self.reg.clone();
        let reg = reg.as_ref();
        // Step 1, the critic half (Appendix H.2: the target's expectation over a' is exact).
        let critic_half =
            |critic: &DiscreteTwinQ, target: &DiscreteTwinQ, actor: &DiscreteActor| {
                let next_obs = batch.next_obs.clone().inner();
                // y = r + gamma (1 - d) sum_a' pi(a'|s') (min_i Qbar_i(s', a') + lambda phi(pi)).
                let y = discrete_critic_target(
                    batch.reward.clone().inner(),
                    discount(batch.terminated.clone().inner(), gamma),
                    actor.valid().probs(next_obs.clone()),
                    target.min_q(next_obs),
                    reg,
                    lambda_ref.clone(),
                );
                // L_Q = sum_i E[(Q_i(s, a) - y)^2] at the stored actions, and its gradients.
                let (q1_all, q2_all) = critic.forward(batch.obs.clone());
                let [b] = batch.action.dims();
                let idx = batch.action.clone().reshape([b as i32, 1]);
                let q1 = q1_all.gather(1, idx.clone()).squeeze_dim(1);
                let q2 = q2_all.gather(1, idx).squeeze_dim(1);
                let loss_q = critic_loss(q1.clone(), q2.clone(), y.clone().autodiff());
                CriticHalf::new(loss_q, [q1, q2], y, critic, diagnose)
            };
        // Step 2, the actor half (Appendix H.2: exact over actions, with f(x) = x phi(x)).
        let actor_half = |actor: &DiscreteActor, critic: &DiscreteTwinQ| {
            let (probs, logits) = actor.probs_and_logits(batch.obs.clone());
            // The fraction of actions switched off (pi = 0) on the batch.
            let sparsity = probs.clone().inner().equal_elem(0.0).float().mean();
            let q_min = critic.valid().min_q(batch.obs.clone().inner());
            // H_phi = E_s[sum_a f(pi(a|s))], the learned lambda's signal.
            let h_phi = reg
                .f_t(probs.clone().inner())
                .sum_dim(1)
                .squeeze_dim::<1>(1)
                .mean();
            let diag = diagnose.then(|| policy_diagnostics(probs.clone().inner(), q_min.clone()));
            // J_pi = E_s[-lambda sum_a f(pi) - sum_a pi min_i Q_i] and its gradients.
            let mut loss_pi = discrete_actor_loss(probs, q_min, reg, lambda_ref.clone());
            // + c E_s[mean_a z_1^2], the sparse head's logit decay (crate::discrete::actor).
            if let Some(z_1) = logits.filter(|_| logit_decay > 0.0) {
                loss_pi = loss_pi + z_1.square().mean().mul_scalar(logit_decay);
            }
            ActorHalf::new(loss_pi, actor, h_phi, Some(sparsity), diag)
        };
        // Steps 3 and 4 (crate::learner::rac, crate::learner::steps): both halves in the configured order; both
        // finite, the Adam and Polyak steps and the lambda step.
        self.update_with(&lambda, critic_half, actor_half)
    }
}

/// The policy's and the critics' diagnostics on a batch ([`Diagnostics`]): the Shannon entropy
/// `E_s[-sum_a pi ln pi]` (`0 ln 0 = 0`), `E_s[max_a pi]` and the spread of the actions'
/// values `E_s[max_a Q - min_a Q]`, from `probs` and `q_min = min_i Q_i`, both `[batch, |A|]`.
fn policy_diagnostics(probs: Tensor<2>, q_min: Tensor<2>) -> Diagnostics {
    let p_ln_p = probs.clone() * probs.clone().clamp_min(1e-30).log();
    let spread = q_min.clone().max_dim(1) - q_min.min_dim(1);
    Diagnostics {
        entropy: Some(-scalar(p_ln_p.sum_dim(1).mean())),
        max_prob: Some(scalar(probs.max_dim(1).mean())),
        q_spread: Some(scalar(spread.mean())),
        ..Diagnostics::default()
    }
}

/// An index drawn from `probs` (which sum to 1 up to rounding).
fn categorical(probs: &[f64], rng: &mut dyn RngCore) -> usize {
    let u: f64 = rng.random::<f64>() * probs.iter().sum::<f64>();
    let mut acc = 0.0;
    for (i, p) in probs.iter().enumerate() {
        acc += p;
        if u < acc {
            return i;
        }
    }
    probs.iter().rposition(|&p| p > 0.0).unwrap_or(0)
}

impl DiscreteRac {
    /// `pi(.|s)` of each row of `x` (`[rows, obs_dim]`), `|A|` values per row; a non-finite
    /// probability is an error (a divergence, not action 0).
    fn checked_probs(&self, x: Tensor<2>) -> Result<Vec<f64>, NonFinite> {
        let probs = values(self.state.actor.valid_probs(x));
        match probs.iter().find(|p| !p.is_finite()) {
            Some(&bad) => Err(NonFinite::refused(
                "an action probability of the policy",
                bad,
            )),
            None => Ok(probs),
        }
    }
}

/// The most probable action (the first of equals).
fn argmax(probs: &[f64]) -> usize {
    probs
        .iter()
        .enumerate()
        .fold(0, |best, (i, &p)| if p > probs[best] { i } else { best })
}

impl Policy for DiscreteRac {
    fn act(
        &self,
        obs: &[f64],
        mode: Mode,
        dev: &Device,
        rng: &mut dyn RngCore,
    ) -> Result<Action, NonFinite> {
        match mode {
            Mode::Explore => Ok(Action::Discrete(categorical(
                &self.checked_probs(obs_row(obs, dev))?,
                rng,
            ))),
            Mode::Greedy => Ok(self.greedy(&f32_row(obs), 1, dev)?.remove(0)),
        }
    }

    fn greedy(&self, obs: &[f32], rows: usize, dev: &Device) -> Result<Vec<Action>, NonFinite> {
        let probs = self.checked_probs(obs_rows(obs, rows, dev))?;
        Ok(probs
            .chunks(self.state.actor.n_actions())
            .map(|row| Action::Discrete(argmax(row)))
            .collect())
    }
}

impl Learner for DiscreteRac {
    fn update(
        &mut self,
        batch: Minibatch<'_>,
        dev: &Device,
        _rng: &mut dyn RngCore,
    ) -> Result<UpdateMetrics, NonFinite> {
        // The losses are exact expectations over actions: no noise.
        let up = batch.on_device(&[], dev).batch;
        let tensors = DiscreteBatch {
            obs: up.obs,
            // Indices below 2^24 are exact as f32.
            action: up.action.reshape([batch.len() as i32]).int(),
            reward: up.reward,
            next_obs: up.next_obs,
            terminated: up.terminated,
        };
        DiscreteRac::update(self, &tensors)
    }

    fn q_values(&self, obs: &[f32], actions: &[f32], dev: &Device) -> Vec<f64> {
        let rows = actions.len();
        if rows == 0 {
            return Vec::new();
        }
        let x = Tensor::<1>::from_floats(obs, dev).reshape([rows as i32, -1]);
        let idx: Vec<i64> = actions.iter().map(|&a| a as i64).collect();
        let idx = Tensor::<1, Int>::from_ints(idx.as_slice(), dev).reshape([rows as i32, 1]);
        values(
            self.state
                .critic
                .valid()
                .min_q(x)
                .gather(1, idx)
                .reshape([rows as i32]),
        )
    }

    learner_state_methods!();
}
