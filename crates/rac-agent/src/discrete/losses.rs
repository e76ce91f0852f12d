//! The discrete learner's critic target and policy loss as pure functions of tensors
//! (Appendix H.2): exact expectations over actions, written with `f(x) = x phi(x)` so that
//! `pi = 0` is safe (Assumption 2: `f(0) = 0`).

use burn::tensor::Tensor;
use rac_core::{Regularizer, RegularizerExt};

pub use crate::learner::losses::{critic_loss, discount, Lambda};
use crate::learner::losses::{policy_loss, soft_target};

/// The discrete critic target with the exact expectation over `a'`:
/// `y = r + discount sum_a' pi(a'|s') (min_i Qbar_i(s', a') + lambda phi(pi(a'|s')))`
/// `  = r + discount (sum_a' pi Qbar_min + lambda sum_a' f(pi))`, with
/// `discount = gamma (1 - terminated)` ([`discount`]). Detached.
pub fn discrete_critic_target(
    reward: Tensor<1>,
    discount: Tensor<1>,
    next_probs: Tensor<2>,
    next_q_min: Tensor<2>,
    reg: &dyn Regularizer,
    lambda: impl Into<Lambda>,
) -> Tensor<1> {
    let expected_q = (next_probs.clone() * next_q_min).sum_dim(1).squeeze_dim(1);
    let bonus = lambda
        .into()
        .scale(reg.f_t(next_probs).sum_dim(1).squeeze_dim(1));
    soft_target(reward, discount, expected_q + bonus)
}

/// The discrete policy loss, exact over actions:
/// `J_pi = E_s[sum_a pi(a|s) (-lambda phi(pi(a|s)) - min_i Q_i(s, a))]
///       = E_s[-lambda sum_a f(pi) - sum_a pi min_i Q_i]`.
pub fn discrete_actor_loss(
    probs: Tensor<2>,
    q_min: Tensor<2>,
    reg: &dyn Regularizer,
    lambda: impl Into<Lambda>,
) -> Tensor<1> {
    let expected_q = (probs.clone() * q_min).sum_dim(1);
    let bonus = lambda.into().scale(reg.f_t(probs).sum_dim(1));
    policy_loss(bonus.neg(), expected_q, Tensor::mean)
}
