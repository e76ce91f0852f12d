//! What both learners' losses share, as pure functions of tensors: the discount of a
//! transition and the twin-critic loss. Each learner's own target and policy loss are in
//! `continuous::losses` and `discrete::losses`.

use burn::tensor::Tensor;

/// The discount of each transition, `gamma (1 - terminated)` (`[batch]`): `gamma` where the
/// episode goes on (a time-limit truncation included: it still bootstraps), 0 at a terminal
/// state. The targets take it precomputed, as rlax's losses do.
pub fn discount(terminated: Tensor<1>, gamma: f64) -> Tensor<1> {
    terminated.neg().add_scalar(1.0).mul_scalar(gamma)
}

/// The twin-critic loss `L_Q = mean((Q_1 - y)^2) + mean((Q_2 - y)^2)` (Section 4; SAC's sum of
/// the two MSEs).
pub fn critic_loss(q1: Tensor<1>, q2: Tensor<1>, target: Tensor<1>) -> Tensor<1> {
    (q1 - target.clone()).square().mean() + (q2 - target).square().mean()
}
