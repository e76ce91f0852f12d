//! RAC's losses as pure functions of tensors (Section 4 of the paper, with the
//! reparameterization of Appendix H.3). `phi` is evaluated from the log-density on the
//! regularizer's continuous face ([`DensityPhi`]: the paper's `phi` on `(0, 1]`, extended
//! beyond 1 as `rac_core::regularizer::density` documents), since a density can be far above 1.

use burn::tensor::Tensor;
use rac_core::DensityPhi;

/// The critic target (Section 4):
/// `y = r + gamma (1 - terminated) (min_i Qbar_i(s', a') + lambda phi(pi(a'|s')))`, `a' ~ pi(.|s')`.
/// `next_q_min` is `min_i Qbar_i(s', a')` from the target critics and `next_log_prob` is
/// `log pi(a'|s')`; all `[batch]`. The result is detached (a constant for the critic loss).
/// For shannon, `lambda phi(pi) = -lambda log pi`: SAC's soft target with `alpha = lambda`.
pub fn critic_target(
    reward: Tensor<1>,
    terminated: Tensor<1>,
    next_q_min: Tensor<1>,
    next_log_prob: Tensor<1>,
    phi: &DensityPhi,
    lambda: f64,
    gamma: f64,
) -> Tensor<1> {
    let bonus = phi.phi_from_log_prob_t(next_log_prob).mul_scalar(lambda);
    let discount = terminated.neg().add_scalar(1.0).mul_scalar(gamma);
    (reward + discount * (next_q_min + bonus)).detach()
}

/// The twin-critic loss: `mean((Q_1 - y)^2) + mean((Q_2 - y)^2)` (SAC's sum of the two MSEs).
pub fn critic_loss(q1: Tensor<1>, q2: Tensor<1>, target: Tensor<1>) -> Tensor<1> {
    (q1 - target.clone()).square().mean() + (q2 - target).square().mean()
}

/// The policy loss `J_pi = E[-lambda phi(pi(a|s)) - min_i Q_i(s, a)]` with `a` the
/// reparameterized sample (Section 4, Appendix H.3). For shannon: `E[lambda log pi - min Q]`,
/// SAC's actor loss with `alpha = lambda`.
pub fn actor_loss(
    log_prob: Tensor<1>,
    q_min: Tensor<1>,
    phi: &DensityPhi,
    lambda: f64,
) -> Tensor<1> {
    (phi.phi_from_log_prob_t(log_prob).mul_scalar(-lambda) - q_min).mean()
}
