//! The discrete policy head (Appendix H.2): a softmax for regularizers that cannot be sparse,
//! the paper's `softmax(z_1) * relu(z_2)` otherwise, which can put exact zeros on actions.
//!
//! The logit decay (`RacConfig::logit_decay`, `c`): the sparse head is redundant, since the gate
//! alone can express every policy (with `z_1 = 0` the softmax is uniform and `pi ~ relu(z_2)`),
//! so the policy loss can get `c E_s[mean_a z_1(s, a)^2]` without changing which policies are
//! reachable: it only picks, among the parameterizations of a policy, one whose zeros come from
//! the gate (exact, with a leaky backward) rather than from a saturated softmax. Without it, a
//! regularizer whose gradient vanishes at a deterministic policy (tsallis, cos; shannon's
//! `-ln pi` does not) lets Adam push the softmax logits apart without bound, the policy becomes
//! deterministic with `pi(a) ~ 1e-9` on the other actions, its gradient falls below Adam's eps
//! and it cannot come back (measured on CartPole: docs/results.md, "The discrete agent").

use crate::nets::encoder::Network;
use burn::module::Module;
use burn::tensor::activation::{relu, softmax};
use burn::tensor::{Device, Tensor};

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
        self.probs_and_logits(obs).0
    }

    /// `pi(.|s)` and, for the sparse head, the softmax branch's logits `z_1` (`[batch, |A|]`),
    /// which the logit decay penalizes (see the module doc).
    pub fn probs_and_logits(&self, obs: Tensor<2>) -> (Tensor<2>, Option<Tensor<2>>) {
        let out = self.net.forward(obs);
        if !self.sparse {
            return (softmax(out, 1), None);
        }
        let n = self.n_actions;
        let logits = out.clone().narrow(1, 0, n);
        (
            self.gated(logits.clone(), out.narrow(1, n, n)),
            Some(logits),
        )
    }

    /// `softmax(z_1) * relu(z_2 + 1)`, rescaled to sum 1; the softmax where every gate is 0.
    fn gated(&self, logits: Tensor<2>, gate: Tensor<2>) -> Tensor<2> {
        let n = self.n_actions;
        let soft = softmax(logits, 1);
        let gate = relu_leaky_backward(gate.add_scalar(RELU_BRANCH_BIAS));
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
