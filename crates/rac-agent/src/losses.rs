//! What both learners' losses share, as pure functions of tensors: lambda as they take it, the
//! discount of a transition and the twin-critic loss. Each learner's own target and policy loss are in
//! `continuous::losses` and `discrete::losses`.

use burn::tensor::Tensor;

/// lambda as the losses take it: a number, or a one-element tensor on the learner's plain
/// device (a learned lambda that stays on the device, `crate::config::Placement::Device`).
#[derive(Debug, Clone)]
// The tensor variant is a handle (the values are on the device); boxing it would cost an
// allocation per update for nothing.
#[allow(clippy::large_enum_variant)]
pub enum Lambda {
    /// A number.
    Value(f64),
    /// A `[1]` tensor (a constant for the losses' gradients).
    Tensor(Tensor<1>),
}

impl From<f64> for Lambda {
    fn from(lambda: f64) -> Self {
        Lambda::Value(lambda)
    }
}

impl Lambda {
    /// `lambda * x`, on `x`'s device (autodiff or not; lambda carries no gradient).
    pub fn scale<const D: usize>(&self, x: Tensor<D>) -> Tensor<D> {
        match self {
            Lambda::Value(lambda) => x.mul_scalar(*lambda),
            Lambda::Tensor(lambda) => {
                let l = broadcast(lambda.clone(), x.is_autodiff());
                x * l
            }
        }
    }

    /// `-lambda * x` (the policy loss's sign; one op, as `x.mul_scalar(-lambda)` is).
    pub fn scale_neg<const D: usize>(&self, x: Tensor<D>) -> Tensor<D> {
        match self {
            Lambda::Value(lambda) => x.mul_scalar(-*lambda),
            Lambda::Tensor(lambda) => {
                let l = broadcast(lambda.clone().neg(), x.is_autodiff());
                x * l
            }
        }
    }
}

/// `lambda` (`[1]`) reshaped to `[1; D]` for broadcasting, moved to the autodiff device when
/// the other operand is there.
fn broadcast<const D: usize>(lambda: Tensor<1>, autodiff: bool) -> Tensor<D> {
    let l: Tensor<D> = lambda.reshape([1; D]);
    if autodiff {
        l.autodiff()
    } else {
        l
    }
}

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
