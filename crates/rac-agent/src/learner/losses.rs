//! The losses every learner shares, as pure functions of tensors (rlax's shape): lambda as they
//! take it, the discount of a transition, the soft target of eq. (9), the twin-critic loss and
//! the policy loss of eq. (10). They are generic over the tensor's rank and take the reduction
//! over the batch, so that one learner (`[batch]`, reduced by the mean) and a stacked population
//! (`[K, batch]`, reduced per member) run the same code. Each learner's own `next_value` and
//! bonus are in `continuous::losses` and `discrete::losses`.

use burn::tensor::Tensor;

/// lambda as the losses take it: a number, or a one-element tensor on the learner's plain
/// device (a learned lambda that stays on the device, `crate::learner::config::Placement::Device`).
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

/// The soft target of eq. (9) (SAC's soft Bellman backup, Haarnoja et al. 2018, eq. (3)):
/// `y = r + discount V(s')`, with `next_value = V(s') = E_{a'~pi}[min_i Qbar_i(s', a') + lambda
/// phi(pi(a'|s'))]` as the learner estimates it and `discount = gamma (1 - terminated)`
/// ([`discount`]). Detached: a constant for the critic loss.
pub fn soft_target<const D: usize>(
    reward: Tensor<D>,
    discount: Tensor<D>,
    next_value: Tensor<D>,
) -> Tensor<D> {
    (reward + discount * next_value).detach()
}

/// The twin-critic loss of eq. (9) (SAC's eq. (5) for both critics, as its reference code sums
/// them): `L_Q = reduce((Q_1 - y)^2) + reduce((Q_2 - y)^2)`, `reduce` the batch mean.
pub fn twin_critic_loss<const D: usize, const E: usize>(
    q1: Tensor<D>,
    q2: Tensor<D>,
    target: Tensor<D>,
    reduce: impl Fn(Tensor<D>) -> Tensor<E>,
) -> Tensor<E> {
    reduce((q1 - target.clone()).square()) + reduce((q2 - target).square())
}

/// [`twin_critic_loss`] of one learner: `L_Q = mean((Q_1 - y)^2) + mean((Q_2 - y)^2)`.
pub fn critic_loss(q1: Tensor<1>, q2: Tensor<1>, target: Tensor<1>) -> Tensor<1> {
    twin_critic_loss(q1, q2, target, Tensor::mean)
}

/// The policy loss of eq. (10) (SAC's eq. (7) with `alpha = lambda` for shannon):
/// `J_pi = reduce(-lambda phi(pi) - Q)`, from `neg_bonus = -lambda phi(pi)` and `q`, the
/// critics' value of the policy's action(s), `reduce` the batch mean.
pub fn policy_loss<const D: usize, const E: usize>(
    neg_bonus: Tensor<D>,
    q: Tensor<D>,
    reduce: impl Fn(Tensor<D>) -> Tensor<E>,
) -> Tensor<E> {
    reduce(neg_bonus - q)
}
