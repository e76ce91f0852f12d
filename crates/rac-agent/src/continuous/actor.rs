//! The tanh-Gaussian actor (SAC; the paper's Appendix H.3): a state-dependent Gaussian
//! `u ~ N(mu(s), sigma(s)^2)` squashed by `a = tanh(u)`, sampled with the reparameterization
//! `u = mu + sigma * eps`, `eps ~ N(0, I)`.

use crate::nets::mlp::{Mlp, MlpConfig};
use burn::module::Module;
use burn::tensor::activation::softplus;
use burn::tensor::{Device, Distribution, Tensor};
use std::f64::consts::{LN_2, PI};

/// `log sigma` is clamped to `[LOG_STD_MIN, LOG_STD_MAX]` (SAC's published bounds).
pub const LOG_STD_MIN: f64 = -20.0;
/// Upper clamp of `log sigma`.
pub const LOG_STD_MAX: f64 = 2.0;

/// A tanh-Gaussian policy head on an MLP that outputs `[mean, log_std]`.
#[derive(Module, Debug)]
pub struct TanhGaussianActor {
    net: Mlp,
    act_dim: usize,
}

/// One reparameterized sample.
#[derive(Debug, Clone)]
pub struct ActorSample {
    /// `tanh(u)`, `[batch, act_dim]`, in `(-1, 1)`.
    pub action: Tensor<2>,
    /// `log pi(a|s)`, `[batch]`.
    pub log_prob: Tensor<1>,
}

impl TanhGaussianActor {
    /// A freshly initialized actor: an MLP `obs_dim -> hidden -> 2 act_dim` (mean and `log sigma`).
    pub fn new(obs_dim: usize, act_dim: usize, hidden: &[usize], device: &Device) -> Self {
        TanhGaussianActor {
            net: MlpConfig::new(obs_dim, hidden, 2 * act_dim).init(device),
            act_dim,
        }
    }

    /// The actor of an MLP that outputs `[mean, log_std]` (`2 act_dim` outputs).
    pub(crate) fn from_net(net: Mlp, act_dim: usize) -> Self {
        TanhGaussianActor { net, act_dim }
    }

    /// The MLP under the head.
    pub(crate) fn net(&self) -> &Mlp {
        &self.net
    }

    /// `(mean, log_std)`, each `[batch, act_dim]`, `log_std` clamped.
    pub fn distribution(&self, obs: Tensor<2>) -> (Tensor<2>, Tensor<2>) {
        let out = self.net.forward(obs); // [batch, 2 * act_dim]
        let mean = out.clone().narrow(1, 0, self.act_dim);
        let log_std = out
            .narrow(1, self.act_dim, self.act_dim)
            .clamp(LOG_STD_MIN, LOG_STD_MAX);
        (mean, log_std)
    }

    /// A reparameterized sample with noise `eps` (`[batch, act_dim]`, standard normal), so that
    /// gradients flow through the action into the actor's parameters.
    pub fn sample_with(&self, obs: Tensor<2>, eps: Tensor<2>) -> ActorSample {
        let (mean, log_std) = self.distribution(obs);
        let pre = mean.clone() + log_std.clone().exp() * eps;
        let log_prob = tanh_gaussian_log_prob(pre.clone(), mean, log_std);
        ActorSample {
            action: pre.tanh(),
            log_prob,
        }
    }

    /// A reparameterized sample with fresh noise from the device's generator.
    pub fn sample(&self, obs: Tensor<2>) -> ActorSample {
        let [batch, _] = obs.dims();
        let eps = Tensor::random(
            [batch, self.act_dim],
            Distribution::Normal(0.0, 1.0),
            &obs.device(),
        );
        self.sample_with(obs, eps)
    }

    /// The deterministic (evaluation) action `tanh(mean)`.
    pub fn deterministic(&self, obs: Tensor<2>) -> Tensor<2> {
        self.distribution(obs).0.tanh()
    }

    /// [`Self::deterministic`] through a gradient-free copy (`valid()`), for acting.
    pub fn valid_deterministic(&self, obs: Tensor<2>) -> Tensor<2> {
        self.valid().deterministic(obs)
    }

    /// A gradient-free copy for acting (e.g. a whole evaluation).
    pub fn valid_deterministic_module(&self) -> Self {
        self.valid()
    }

    /// A sampled action (`[batch, act_dim]`) through a gradient-free copy, for exploration.
    pub fn valid_sample(&self, obs: Tensor<2>) -> Tensor<2> {
        self.valid().sample(obs).action
    }

    /// Action dimension `dim(A)`.
    pub fn act_dim(&self) -> usize {
        self.act_dim
    }
}

/// The log-density of `a = tanh(u)` for `u ~ N(mean, exp(log_std)^2)`, summed over action
/// dimensions (`[batch, d] -> [batch]`): the Gaussian log-density of `u` minus the log-Jacobian
/// of the squashing, `log(1 - tanh(u)^2) = 2 (ln 2 - u - softplus(-2u))` (the numerically stable
/// form, finite for any `u`).
pub fn tanh_gaussian_log_prob(pre: Tensor<2>, mean: Tensor<2>, log_std: Tensor<2>) -> Tensor<1> {
    let z = (pre.clone() - mean) / log_std.clone().exp();
    let gaussian = z.square().mul_scalar(-0.5) - log_std - 0.5 * (2.0 * PI).ln();
    let log_det =
        (pre.clone().neg().add_scalar(LN_2) - softplus(pre.mul_scalar(-2.0), 1.0)).mul_scalar(2.0);
    (gaussian - log_det).sum_dim(1).squeeze_dim(1)
}
