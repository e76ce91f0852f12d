//! RAC for discrete actions (the paper's Appendix H.2): twin Q networks with `|A|` outputs, a
//! policy head that can put exact zeros on actions, and losses that take the exact expectation
//! over actions, using `f(x) = x phi(x)` so that `pi = 0` is safe (Assumption 2: `f(0) = 0`).

use crate::config::RacConfig;
use crate::encoder::Network;
use crate::rac::NonFinite;
use crate::rac::{ActorHalf, CriticHalf, Rac};
use crate::temperature::LambdaSetting;
use crate::update::{scalar, UpdateMetrics};
use burn::module::Module;
use burn::tensor::activation::{relu, softmax};
use burn::tensor::{Device, Int, Tensor};
use rac_core::{Regularizer, RegularizerExt, SharedRegularizer};

/// Below this total mass the softmax-times-ReLU product is treated as all-zero.
const ALL_ZERO: f64 = 1e-12;

/// Added to the ReLU branch's pre-activation: the same as starting that layer's bias at 1
/// instead of around 0 (the bias is learned, so the model class is the paper's). With a bias
/// near 0 about half of the actions start switched off in every state, and an action whose
/// ReLU output is 0 gets no gradient, so it can stay off for good before its Q-value is known.
/// Starting at 1 gives a full-support initial policy, which the sparse head then prunes.
pub const RELU_BRANCH_BIAS: f64 = 1.0;

/// The slope of the ReLU branch's backward pass below 0. The forward pass is the plain ReLU
/// (exact zeros, the paper's head), but an action switched off in every state would otherwise
/// never get a gradient again; with the leak the actor loss can switch it back on when its
/// Q-value says so (the run that showed it: docs/design.md, "the ReLU leak").
pub const RELU_BACKWARD_LEAK: f64 = 0.01;

/// `relu(z)` forward; backward slope 1 above 0 and [`RELU_BACKWARD_LEAK`] below.
/// (`n - detach(n)` is exactly 0 in the forward pass and has gradient 1.)
pub fn relu_leaky_backward(z: Tensor<2>) -> Tensor<2> {
    let neg = z.clone().clamp_max(0.0);
    relu(z) + (neg.clone() - neg.detach()).mul_scalar(RELU_BACKWARD_LEAK)
}

/// The policy head. For shannon a softmax (the optimal policy is never sparse, Theorem 2);
/// for every other regularizer the paper's head: `pi ~ softmax(z_1) * relu(z_2)`, rescaled to
/// sum 1, so that exact zeros are possible. If every ReLU output is 0 the softmax is used.
/// The ReLU branch starts at a positive bias ([`RELU_BRANCH_BIAS`]) and lets a small gradient
/// through below 0 ([`RELU_BACKWARD_LEAK`]).
#[derive(Module, Debug)]
pub struct DiscreteActor {
    net: Network,
    n_actions: usize,
    sparse: bool,
}

impl DiscreteActor {
    /// `sparse = false` gives the plain softmax head. `obs_shape` `[H, W, C]` gets the CNN
    /// encoder, any other shape an MLP (see [`Network`]).
    pub fn new(
        obs_shape: &[usize],
        n_actions: usize,
        hidden: &[usize],
        sparse: bool,
        device: &Device,
    ) -> Self {
        let out = if sparse { 2 * n_actions } else { n_actions };
        DiscreteActor {
            net: Network::new(obs_shape, hidden, out, device),
            n_actions,
            sparse,
        }
    }

    /// `pi(.|s)`, `[batch, |A|]`, rows summing to 1.
    pub fn probs(&self, obs: Tensor<2>) -> Tensor<2> {
        let out = self.net.forward(obs);
        if !self.sparse {
            return softmax(out, 1);
        }
        let n = self.n_actions;
        let soft = softmax(out.clone().narrow(1, 0, n), 1);
        let gate = relu_leaky_backward(out.narrow(1, n, n).add_scalar(RELU_BRANCH_BIAS));
        let gated = soft.clone() * gate; // [batch, n]
        let mass = gated.clone().sum_dim(1); // [batch, 1]
        let empty = mass.clone().lower_elem(ALL_ZERO); // [batch, 1]
        let normalized = gated / mass.clamp_min(ALL_ZERO);
        let [batch, _] = normalized.dims();
        normalized.mask_where(empty.expand([batch, n]), soft)
    }

    /// Number of actions `|A|`.
    pub fn n_actions(&self) -> usize {
        self.n_actions
    }

    /// [`Self::probs`] through a gradient-free copy (`valid()`), for acting.
    pub fn valid_probs(&self, obs: Tensor<2>) -> Tensor<2> {
        self.valid().probs(obs)
    }
}

/// Twin Q networks with one output per action.
#[derive(Module, Debug)]
pub struct DiscreteTwinQ {
    q1: Network,
    q2: Network,
}

impl DiscreteTwinQ {
    /// Two independent networks (CNN for `[H, W, C]` observations, MLP otherwise).
    pub fn new(obs_shape: &[usize], n_actions: usize, hidden: &[usize], device: &Device) -> Self {
        DiscreteTwinQ {
            q1: Network::new(obs_shape, hidden, n_actions, device),
            q2: Network::new(obs_shape, hidden, n_actions, device),
        }
    }

    /// Both heads, `[batch, |A|]` each.
    pub fn forward(&self, obs: Tensor<2>) -> (Tensor<2>, Tensor<2>) {
        (self.q1.forward(obs.clone()), self.q2.forward(obs))
    }

    /// `min(Q_1, Q_2)`, `[batch, |A|]`.
    pub fn min_q(&self, obs: Tensor<2>) -> Tensor<2> {
        let (q1, q2) = self.forward(obs);
        q1.min_pair(q2)
    }
}

/// The discrete critic target with the exact expectation over `a'`:
/// `y = r + gamma (1 - terminated) sum_a' pi(a'|s') (min_i Qbar_i(s', a') + lambda phi(pi(a'|s')))`
/// `  = r + gamma (1 - terminated) (sum_a' pi Qbar_min + lambda sum_a' f(pi))`. Detached.
pub fn discrete_critic_target(
    reward: Tensor<1>,
    terminated: Tensor<1>,
    next_probs: Tensor<2>,
    next_q_min: Tensor<2>,
    reg: &dyn Regularizer,
    lambda: f64,
    gamma: f64,
) -> Tensor<1> {
    let expected_q = (next_probs.clone() * next_q_min).sum_dim(1).squeeze_dim(1);
    let bonus = reg
        .f_t(next_probs)
        .sum_dim(1)
        .squeeze_dim(1)
        .mul_scalar(lambda);
    let discount = terminated.neg().add_scalar(1.0).mul_scalar(gamma);
    (reward + discount * (expected_q + bonus)).detach()
}

/// The discrete policy loss, exact over actions:
/// `J_pi = E_s[sum_a pi(a|s) (-lambda phi(pi(a|s)) - min_i Q_i(s, a))]
///       = E_s[-lambda sum_a f(pi) - sum_a pi min_i Q_i]`.
pub fn discrete_actor_loss(
    probs: Tensor<2>,
    q_min: Tensor<2>,
    reg: &dyn Regularizer,
    lambda: f64,
) -> Tensor<1> {
    let expected_q = (probs.clone() * q_min).sum_dim(1);
    let bonus = reg.f_t(probs).sum_dim(1).mul_scalar(lambda);
    (bonus.neg() - expected_q).mean()
}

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

    /// One gradient step of the critics and the actor, then the target update. Also reports the
    /// policy's sparsity on the batch (`UpdateMetrics` has no field for it: returned beside).
    pub fn update(&mut self, batch: &DiscreteBatch) -> Result<(UpdateMetrics, f64), NonFinite> {
        let (gamma, lambda) = (self.config.gamma, self.temperature.value());
        let reg = self.reg.clone();
        let reg = reg.as_ref();
        let critic_half =
            |critic: &DiscreteTwinQ, target: &DiscreteTwinQ, actor: &DiscreteActor| {
                let next_obs = batch.next_obs.clone().inner();
                let y = discrete_critic_target(
                    batch.reward.clone().inner(),
                    batch.terminated.clone().inner(),
                    actor.valid().probs(next_obs.clone()),
                    target.min_q(next_obs),
                    reg,
                    lambda,
                    gamma,
                );
                let (q1_all, q2_all) = critic.forward(batch.obs.clone());
                let [b] = batch.action.dims();
                let idx = batch.action.clone().reshape([b as i32, 1]);
                let q1 = q1_all.gather(1, idx.clone()).squeeze_dim(1);
                let q2 = q2_all.gather(1, idx).squeeze_dim(1);
                CriticHalf::new(q1, q2, y, critic)
            };
        let actor_half = |actor: &DiscreteActor, critic: &DiscreteTwinQ| {
            let probs = actor.probs(batch.obs.clone());
            let sparsity = scalar(probs.clone().inner().equal_elem(0.0).float().mean());
            let q_min = critic.valid().min_q(batch.obs.clone().inner());
            let h_phi = scalar(
                reg.f_t(probs.clone().inner())
                    .sum_dim(1)
                    .squeeze_dim::<1>(1)
                    .mean(),
            );
            let loss_pi = discrete_actor_loss(probs, q_min, reg, lambda);
            ActorHalf::new(loss_pi, actor, h_phi, Some(sparsity))
        };
        let (metrics, sparsity) = self.update_with(critic_half, actor_half)?;
        Ok((metrics, sparsity.unwrap_or(0.0)))
    }
}
