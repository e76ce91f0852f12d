//! What an update can measure beyond its losses, to diagnose a learner: the policy's entropy
//! and `H_phi`, how greedy it is, the spread and the disagreement of the critics, the TD error
//! and both gradient norms. The training loop logs them as `diag/*` scalars every 1000 steps
//! (docs/training.md lists them). They are computed only on the updates the loop asks for
//! ([`crate::learner::agent::Learner::request_diagnostics`]): the gradient norms cost a pass over every
//! parameter. Reading them changes nothing in the update (a run is bit for bit the same).

use burn::module::{Module, ModuleVisitor, Param};
use burn::optim::GradientsParams;
use burn::tensor::Tensor;
use serde::Serialize;

/// The diagnostics of one update, each `None` where the learner does not have it (or it was
/// not asked for).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Diagnostics {
    /// The policy's Shannon entropy on the batch: `E_s[-sum_a pi(a|s) ln pi(a|s)]` (discrete,
    /// `0 ln 0 = 0`); the estimate `E[-ln pi(a|s)]` at the actor's samples (continuous).
    pub entropy: Option<f64>,
    /// The regularizer's value `H_phi` on the batch: `E_s[sum_a f(pi(a|s))]` (discrete) or
    /// `E[phi(pi(a|s))]` at the actor's samples (continuous), `f(x) = x phi(x)`.
    pub h_phi: Option<f64>,
    /// Discrete: `E_s[max_a pi(a|s)]`, 1 for a deterministic policy, `1/|A|` for the uniform one.
    pub max_prob: Option<f64>,
    /// Discrete: `E_s[max_a Q(s, a) - min_a Q(s, a)]` with `Q = min_i Q_i`: how much the
    /// critics tell the actions apart.
    pub q_spread: Option<f64>,
    /// `E|Q_1(s, a) - Q_2(s, a)|` at the stored actions: how much the twin critics disagree.
    pub twin_gap: Option<f64>,
    /// The mean critic target `E[y]`.
    pub target_mean: Option<f64>,
    /// The TD error `(E|Q_1(s, a) - y| + E|Q_2(s, a) - y|) / 2`.
    pub td_error: Option<f64>,
    /// The L2 norm of `dL_Q/dtheta` over every critic parameter (before the Adam step).
    pub critic_grad_norm: Option<f64>,
    /// The L2 norm of `dJ_pi/dphi` over every actor parameter (before the Adam step).
    pub actor_grad_norm: Option<f64>,
}

impl Diagnostics {
    /// The measured values as `(tag, value)`, tags `diag/<field>`, in a fixed order.
    pub fn named(&self) -> Vec<(&'static str, f64)> {
        [
            ("diag/entropy", self.entropy),
            ("diag/h_phi", self.h_phi),
            ("diag/max_prob", self.max_prob),
            ("diag/q_spread", self.q_spread),
            ("diag/twin_gap", self.twin_gap),
            ("diag/target_mean", self.target_mean),
            ("diag/td_error", self.td_error),
            ("diag/critic_grad_norm", self.critic_grad_norm),
            ("diag/actor_grad_norm", self.actor_grad_norm),
        ]
        .into_iter()
        .filter_map(|(tag, v)| v.map(|v| (tag, v)))
        .collect()
    }

    /// Every field of `other` that is measured replaces this one's.
    pub fn merge(self, other: Diagnostics) -> Diagnostics {
        Diagnostics {
            entropy: other.entropy.or(self.entropy),
            h_phi: other.h_phi.or(self.h_phi),
            max_prob: other.max_prob.or(self.max_prob),
            q_spread: other.q_spread.or(self.q_spread),
            twin_gap: other.twin_gap.or(self.twin_gap),
            target_mean: other.target_mean.or(self.target_mean),
            td_error: other.td_error.or(self.td_error),
            critic_grad_norm: other.critic_grad_norm.or(self.critic_grad_norm),
            actor_grad_norm: other.actor_grad_norm.or(self.actor_grad_norm),
        }
    }
}

/// Sums the squared gradients of a module's float parameters.
struct SquaredGradients<'a> {
    grads: &'a GradientsParams,
    sum: f64,
}

impl ModuleVisitor for SquaredGradients<'_> {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        if let Some(g) = self.grads.get::<D>(param.id) {
            let square = g.inner().square().sum().into_data().convert::<f64>();
            self.sum += square.as_slice::<f64>().map_or(f64::NAN, |v| v[0]);
        }
    }
}

/// `sqrt(sum_theta |g_theta|^2)`: the global L2 norm of `module`'s gradients in `grads`
/// (parameters without a gradient count 0), accumulated in f64 over the parameter tensors.
pub fn grad_norm<M: Module>(module: &M, grads: &GradientsParams) -> f64 {
    let mut visit = SquaredGradients { grads, sum: 0.0 };
    module.visit(&mut visit);
    visit.sum.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::nn::LinearConfig;
    use burn::tensor::{Device, TensorData};

    #[test]
    fn the_gradient_norm_is_the_closed_form_of_a_linear_layer() {
        // L = sum(W x + b) for x = (1, 2, 3): dL/dW_ij = x_i, dL/db_j = 1 for 2 outputs, so
        // |g|^2 = 2 (1 + 4 + 9) + 2 = 30.
        let dev = Device::default().autodiff();
        let layer = LinearConfig::new(3, 2).init(&dev);
        let x = Tensor::<2>::from_data(TensorData::new(vec![1.0f32, 2.0, 3.0], [1, 3]), &dev);
        let loss = layer.forward(x).sum();
        let grads = GradientsParams::from_grads(loss.backward(), &layer);
        let norm = grad_norm(&layer, &grads);
        assert!((norm - 30f64.sqrt()).abs() < 1e-5, "norm {norm}");
    }

    #[test]
    fn named_lists_only_what_was_measured_and_merge_keeps_the_rest() {
        let a = Diagnostics {
            entropy: Some(0.5),
            td_error: Some(2.0),
            ..Diagnostics::default()
        };
        let b = Diagnostics {
            td_error: Some(3.0),
            actor_grad_norm: Some(1.0),
            ..Diagnostics::default()
        };
        assert_eq!(
            a.merge(b).named(),
            vec![
                ("diag/entropy", 0.5),
                ("diag/td_error", 3.0),
                ("diag/actor_grad_norm", 1.0)
            ]
        );
        assert!(Diagnostics::default().named().is_empty());
    }
}
