//! Twin Q networks for discrete actions: one output per action (Appendix H.2).

use crate::nets::encoder::Network;
use burn::module::Module;
use burn::tensor::{Device, Tensor};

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
