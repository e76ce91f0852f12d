//! The continuous learner's critic target and policy loss as pure functions of tensors
//! (Section 4 of the paper, with the reparameterization of Appendix H.3). `phi` is evaluated
//! from the log-density on the regularizer's continuous face ([`DensityPhi`]: the paper's `phi`
//! on `(0, 1]`, extended beyond 1 as `rac_core::regularizer::density` documents), since a
//! density can be far above 1.

use burn::tensor::Tensor;
use rac_core::DensityPhi;

pub use crate::learner::losses::{critic_loss, discount, Lambda};
use crate::learner::losses::{policy_loss, soft_target};

/// The critic target (Section 4):
/// `y = r + discount (min_i Qbar_i(s', a') + lambda phi(pi(a'|s')))`, `a' ~ pi(.|s')`, with
/// `discount = gamma (1 - terminated)` ([`discount`]). `next_q_min` is `min_i Qbar_i(s', a')`
/// from the target critics and `next_log_prob` is `log pi(a'|s')`; all `[batch]`. The result is
/// detached (a constant for the critic loss). For shannon, `lambda phi(pi) = -lambda log pi`:
/// SAC's soft target with `alpha = lambda`.
pub fn critic_target(
    reward: Tensor<1>,
    discount: Tensor<1>,
    next_q_min: Tensor<1>,
    next_log_prob: Tensor<1>,
    phi: &DensityPhi,
    lambda: impl Into<Lambda>,
) -> Tensor<1> {
    let bonus = lambda.into().scale(phi.phi_from_log_prob_t(next_log_prob));
    soft_target(reward, discount, next_q_min + bonus)
}

/// The policy loss `J_pi = E[-lambda phi(pi(a|s)) - min_i Q_i(s, a)]` with `a` the
/// reparameterized sample (Section 4, Appendix H.3). For shannon: `E[lambda log pi - min Q]`,
/// SAC's actor loss with `alpha = lambda`.
pub fn actor_loss(
    log_prob: Tensor<1>,
    q_min: Tensor<1>,
    phi: &DensityPhi,
    lambda: impl Into<Lambda>,
) -> Tensor<1> {
    let neg_bonus = lambda.into().scale_neg(phi.phi_from_log_prob_t(log_prob));
    policy_loss(neg_bonus, q_min, Tensor::mean)
}
