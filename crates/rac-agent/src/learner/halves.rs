//! The two halves of an update as the learners hand them to [`crate::learner::rac::Rac::update_with`]:
//! each half's loss, already built by the learner's own update (`continuous::update_with_noise`,
//! `discrete::update`), becomes its gradients and the numbers the metrics report. Both losses
//! are read back together ([`Numbers`]) in one read.

use crate::learner::diagnostics::{grad_norm, Diagnostics};
use crate::learner::losses::Lambda;
use crate::learner::update::{finite, scalar, values, NonFinite, UpdateMetrics};
use burn::module::Module;
use burn::optim::GradientsParams;
use burn::tensor::Tensor;

/// `grads`, leaving empty gradients in their place (the half's other fields are still read).
pub(crate) fn take(grads: &mut GradientsParams) -> GradientsParams {
    std::mem::replace(grads, GradientsParams::new())
}

/// The critic half of an update: the gradients of `L_Q`, its value and the batch's mean Q
/// (`[1]` tensors on the plain device, read back by the caller when it needs them) and, when
/// asked, the critics' diagnostics.
pub(crate) struct CriticHalf {
    pub grads: GradientsParams,
    pub loss: Tensor<1>,
    pub q_mean: Tensor<1>,
    pub diag: Diagnostics,
}

/// The actor half: the gradients of `J_pi`, its value, `H_phi` on the batch (for a learned
/// lambda) and, for discrete actions, the fraction of zero-probability actions (`[1]` tensors
/// on the plain device).
pub(crate) struct ActorHalf {
    pub grads: GradientsParams,
    pub loss: Tensor<1>,
    pub h_phi: Tensor<1>,
    pub sparsity: Option<Tensor<1>>,
    pub diag: Diagnostics,
}

impl CriticHalf {
    /// From `L_Q` (`loss_q`, autodiff, built by the learner from the twin heads and the target
    /// `y`): the critics' gradients, `L_Q`'s value and the mean Q of `q1`, `q2` (`[batch]`,
    /// autodiff); with `diagnose`, also the twin gap, the mean target, the TD error and the
    /// gradient norm.
    pub(crate) fn new<C: Module>(
        loss_q: Tensor<1>,
        [q1, q2]: [Tensor<1>; 2],
        y: Tensor<1>,
        critic: &C,
        diagnose: bool,
    ) -> Self {
        let q_mean = (q1.clone() + q2.clone()).mean().mul_scalar(0.5).inner();
        let mut diag = Diagnostics::default();
        if diagnose {
            let (a, b) = (q1.inner(), q2.inner());
            let mean_abs = |d: Tensor<1>| scalar(d.abs().mean());
            diag.twin_gap = Some(mean_abs(a.clone() - b.clone()));
            diag.target_mean = Some(scalar(y.clone().mean()));
            diag.td_error = Some(0.5 * (mean_abs(a - y.clone()) + mean_abs(b - y)));
        }
        let loss = loss_q.clone().inner();
        let grads = GradientsParams::from_grads(loss_q.backward(), critic);
        if diagnose {
            diag.critic_grad_norm = Some(grad_norm(critic, &grads));
        }
        CriticHalf {
            grads,
            loss,
            q_mean,
            diag,
        }
    }
}

impl ActorHalf {
    /// From the policy loss `loss_pi` (autodiff, through constant critics): the actor's
    /// gradients, with `H_phi` and the sparsity measured by the caller. `diag` is `Some` (the
    /// policy's diagnostics, measured by the caller) when diagnostics are asked for; the
    /// gradient norm is added to it.
    pub(crate) fn new<A: Module>(
        loss_pi: Tensor<1>,
        actor: &A,
        h_phi: Tensor<1>,
        sparsity: Option<Tensor<1>>,
        diag: Option<Diagnostics>,
    ) -> Self {
        let loss = loss_pi.clone().inner();
        let grads = GradientsParams::from_grads(loss_pi.backward(), actor);
        let diag = diag.map_or_else(Diagnostics::default, |d| Diagnostics {
            actor_grad_norm: Some(grad_norm(actor, &grads)),
            ..d
        });
        ActorHalf {
            grads,
            loss,
            h_phi,
            sparsity,
            diag,
        }
    }
}

/// An update's numbers, read back from the device in one read.
pub(crate) struct Numbers {
    pub(crate) critic_loss: f64,
    pub(crate) q_mean: f64,
    pub(crate) actor_loss: f64,
    pub(crate) h_phi: f64,
    pub(crate) sparsity: Option<f64>,
    pub(crate) lambda: f64,
}

impl Numbers {
    /// `L_Q`, the mean Q, `J_pi`, `H_phi`, the sparsity and lambda (from the tensor when it is
    /// one), in one read of their concatenation.
    pub(crate) fn read(c: &CriticHalf, a: &ActorHalf, lambda: &Lambda) -> Self {
        let mut parts = vec![
            c.loss.clone(),
            c.q_mean.clone(),
            a.loss.clone(),
            a.h_phi.clone(),
        ];
        if let Lambda::Tensor(l) = lambda {
            parts.push(l.clone());
        }
        parts.extend(a.sparsity.clone());
        let v = values(Tensor::cat(parts, 0));
        let at = |i: usize| v.get(i).copied().unwrap_or(f64::NAN);
        let (lambda, next) = match lambda {
            Lambda::Value(l) => (*l, 4),
            Lambda::Tensor(_) => (at(4), 5),
        };
        Numbers {
            critic_loss: at(0),
            q_mean: at(1),
            actor_loss: at(2),
            h_phi: at(3),
            sparsity: a.sparsity.as_ref().map(|_| at(next)),
            lambda,
        }
    }

    /// The host check: the critic loss, then the actor loss, must be finite.
    pub(crate) fn check(&self) -> Result<(), NonFinite> {
        finite("critic loss", self.critic_loss)?;
        finite("actor loss", self.actor_loss)?;
        Ok(())
    }

    /// The metrics of an update that measured these numbers.
    pub(crate) fn metrics(&self, diagnostics: Diagnostics) -> UpdateMetrics {
        UpdateMetrics {
            critic_loss: self.critic_loss,
            actor_loss: self.actor_loss,
            q_mean: self.q_mean,
            lambda: self.lambda,
            sparsity: self.sparsity,
            diagnostics,
            measured: true,
        }
    }
}
