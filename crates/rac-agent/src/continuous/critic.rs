//! Twin Q networks (TD3 / SAC): two independent critics; the losses take their minimum.

use crate::nets::mlp::{Mlp, MlpConfig};
use burn::module::Module;
use burn::tensor::{Device, Tensor};

/// `Q_1(s, a)` and `Q_2(s, a)` for continuous actions, each an MLP on `[obs, action]`.
#[derive(Module, Debug)]
pub struct TwinQ {
    q1: Mlp,
    q2: Mlp,
}

impl TwinQ {
    /// Two freshly initialized MLPs `obs_dim + act_dim -> hidden -> 1`.
    pub fn new(obs_dim: usize, act_dim: usize, hidden: &[usize], device: &Device) -> Self {
        let config = MlpConfig::new(obs_dim + act_dim, hidden, 1);
        TwinQ {
            q1: config.init(device),
            q2: config.init(device),
        }
    }

    /// The twin critics of two MLPs on `[obs, action]`.
    pub(crate) fn from_heads(q1: Mlp, q2: Mlp) -> Self {
        TwinQ { q1, q2 }
    }

    /// The two MLPs, `Q_1` first.
    pub(crate) fn heads(&self) -> (&Mlp, &Mlp) {
        (&self.q1, &self.q2)
    }

    /// Both heads, each `[batch]`.
    pub fn forward(&self, obs: Tensor<2>, action: Tensor<2>) -> (Tensor<1>, Tensor<1>) {
        let x = Tensor::cat(vec![obs, action], 1); // [batch, obs + act]
        (
            self.q1.forward(x.clone()).squeeze_dim(1),
            self.q2.forward(x).squeeze_dim(1),
        )
    }

    /// `min(Q_1, Q_2)`, `[batch]`.
    pub fn min_q(&self, obs: Tensor<2>, action: Tensor<2>) -> Tensor<1> {
        let (q1, q2) = self.forward(obs, action);
        q1.min_pair(q2)
    }
}
