//! The continuous learner's networks for K members at once: the tanh-Gaussian actor and the
//! twin critics of [`crate::continuous`], each member's MLPs stacked as
//! [`crate::nets::stacked::StackedMlp`] (`[K, batch, in] -> [K, batch, out]`). Member `k` computes
//! what the learner it was stacked from computes, and nothing mixes members.

use crate::continuous::actor::{
    tanh_gaussian_log_prob, TanhGaussianActor, LOG_STD_MAX, LOG_STD_MIN,
};
use crate::continuous::critic::TwinQ;
use crate::nets::stacked::StackedMlp;
use burn::module::Module;
use burn::tensor::Tensor;

/// K tanh-Gaussian actors (the paper's Appendix H.3): per member `u ~ N(mu(s), sigma(s)^2)`,
/// `a = tanh(u)`.
#[derive(Module, Debug)]
pub struct StackedActor {
    net: StackedMlp,
    act_dim: usize,
}

/// K reparameterized samples: actions `[K, batch, act_dim]`, `log pi(a|s)` `[K, batch]`.
pub struct StackedSample {
    /// `tanh(u)`.
    pub action: Tensor<3>,
    /// `log pi(a|s)`.
    pub log_prob: Tensor<2>,
}

impl StackedActor {
    /// The actors of `members` (all of one shape), in order.
    pub fn stack(members: &[&TanhGaussianActor]) -> Self {
        let nets: Vec<_> = members.iter().map(|a| a.net().clone()).collect();
        StackedActor {
            net: StackedMlp::stack(&nets),
            act_dim: members[0].act_dim(),
        }
    }

    /// Members in the stack.
    pub fn member_count(&self) -> usize {
        self.net.members()
    }

    /// Member `k`'s actor (a copy).
    pub fn member(&self, k: usize) -> TanhGaussianActor {
        TanhGaussianActor::from_net(self.net.member(k), self.act_dim)
    }

    /// `(mean, log_std)`, each `[K, batch, act_dim]`, `log_std` clamped to
    /// `[LOG_STD_MIN, LOG_STD_MAX]` as the single actor does.
    pub fn distribution(&self, obs: Tensor<3>) -> (Tensor<3>, Tensor<3>) {
        let out = self.net.forward(obs);
        let mean = out.clone().narrow(2, 0, self.act_dim);
        let log_std = out
            .narrow(2, self.act_dim, self.act_dim)
            .clamp(LOG_STD_MIN, LOG_STD_MAX);
        (mean, log_std)
    }

    /// Per member the reparameterized sample `u = mu + sigma eps`, `a = tanh(u)`, with its
    /// log-density ([`tanh_gaussian_log_prob`]); `eps` is `[K, batch, act_dim]`.
    pub fn sample_with(&self, obs: Tensor<3>, eps: Tensor<3>) -> StackedSample {
        let [k, b, _] = obs.dims();
        let (mean, log_std) = self.distribution(obs);
        let pre = mean.clone() + log_std.clone().exp() * eps;
        let rows = |t: Tensor<3>| t.reshape([(k * b) as i32, self.act_dim as i32]);
        let log_prob =
            tanh_gaussian_log_prob(rows(pre.clone()), rows(mean), rows(log_std)).reshape([k, b]);
        StackedSample {
            action: pre.tanh(),
            log_prob,
        }
    }

    /// The deterministic (evaluation) actions `tanh(mean)`, `[K, batch, act_dim]`.
    pub fn deterministic(&self, obs: Tensor<3>) -> Tensor<3> {
        self.distribution(obs).0.tanh()
    }
}

/// K twin critics `Q_1`, `Q_2` on `[obs, action]`.
#[derive(Module, Debug)]
pub struct StackedTwinQ {
    q1: StackedMlp,
    q2: StackedMlp,
}

impl StackedTwinQ {
    /// The twin critics of `members`, in order.
    pub fn stack(members: &[&TwinQ]) -> Self {
        let (q1, q2): (Vec<_>, Vec<_>) = members
            .iter()
            .map(|c| (c.heads().0.clone(), c.heads().1.clone()))
            .unzip();
        StackedTwinQ {
            q1: StackedMlp::stack(&q1),
            q2: StackedMlp::stack(&q2),
        }
    }

    /// Member `k`'s twin critics (a copy).
    pub fn member(&self, k: usize) -> TwinQ {
        TwinQ::from_heads(self.q1.member(k), self.q2.member(k))
    }

    /// Both heads, each `[K, batch]`.
    pub fn forward(&self, obs: Tensor<3>, action: Tensor<3>) -> (Tensor<2>, Tensor<2>) {
        let [k, b, _] = obs.dims();
        let x = Tensor::cat(vec![obs, action], 2);
        (
            self.q1.forward(x.clone()).reshape([k, b]),
            self.q2.forward(x).reshape([k, b]),
        )
    }

    /// `min(Q_1, Q_2)`, `[K, batch]`.
    pub fn min_q(&self, obs: Tensor<3>, action: Tensor<3>) -> Tensor<2> {
        let (q1, q2) = self.forward(obs, action);
        q1.min_pair(q2)
    }
}
