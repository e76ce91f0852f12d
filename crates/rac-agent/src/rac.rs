//! What the continuous and the discrete RAC learners share: the networks and their optimizers,
//! lambda, the update counter, and the shape of one update (Algorithm 1's inner loop):
//!
//! 1. the critic half (`L_Q = sum_i E[(Q_i(s, a) - y)^2]`, its gradients) and the actor half
//!    (`J_pi`, its gradients through constant critics) computed side by side on two threads
//!    ([`crate::threads::side_by_side`]): both read the networks as they were before the update,
//!    as in SAC's reference implementation, so they are independent;
//! 2. only if both losses are finite: one Adam step of each network (again side by side), the
//!    target critics moved (Polyak, every `target_update_interval` updates), one step of a
//!    learned lambda.
//!
//! On a non-finite loss nothing is changed and the error names the loss. That is the default
//! order, `side-by-side`; `critic-first` ([`UpdateOrder`]) steps the critics before the actor
//! half reads them, as Stable-Baselines3 and CleanRL do (docs/design.md has both measured).

use crate::adam::{AdamConstants, FusedAdam};
use crate::config::{RacConfig, UpdateOrder};
use crate::diagnostics::{grad_norm, Diagnostics};
use crate::losses::critic_loss;
use crate::polyak::polyak_update;
use crate::temperature::{LambdaSetting, Temperature};
use crate::threads::side_by_side;
pub use crate::update::NonFinite;
use crate::update::{finite, scalar, UpdateCounter, UpdateMetrics};
use burn::module::Module;
use burn::optim::GradientsParams;
use burn::tensor::{Device, Tensor};
use rac_core::SharedRegularizer;

/// A RAC learner: actor `A`, twin critics `C` and their target copy.
pub struct Rac<A, C> {
    /// The policy network `pi`.
    pub actor: A,
    /// The twin critics `Q_1`, `Q_2`.
    pub critic: C,
    /// The target critics (Polyak averages of `critic`).
    pub critic_target: C,
    pub(crate) actor_opt: FusedAdam,
    pub(crate) critic_opt: FusedAdam,
    /// The regularizer `phi`.
    pub reg: SharedRegularizer,
    /// Lambda, fixed or learned.
    pub temperature: Temperature,
    /// Hyperparameters.
    pub config: RacConfig,
    /// Updates done (restored from the loop state on resume).
    pub updates: UpdateCounter,
    /// Whether the next update measures its [`Diagnostics`] (cleared by that update).
    pub(crate) diagnose: bool,
}

/// The critic half of an update: the gradients of `L_Q`, its value, the batch's mean Q and,
/// when asked, the critics' diagnostics.
pub(crate) struct CriticHalf {
    pub grads: GradientsParams,
    pub loss: f64,
    pub q_mean: f64,
    pub diag: Diagnostics,
}

/// The actor half: the gradients of `J_pi`, its value, `H_phi` on the batch (for a learned
/// lambda) and, for discrete actions, the fraction of zero-probability actions.
pub(crate) struct ActorHalf {
    pub grads: GradientsParams,
    pub loss: f64,
    pub h_phi: f64,
    pub sparsity: Option<f64>,
    pub diag: Diagnostics,
}

impl CriticHalf {
    /// From the twin heads `q1`, `q2` (`[batch]`, autodiff) and the target `y` (a constant):
    /// `L_Q` ([`crate::losses::critic_loss`]), its value, the mean Q and the critics' gradients;
    /// with `diagnose`, also the twin gap, the mean target, the TD error and the gradient norm.
    pub(crate) fn new<C: Module>(
        q1: Tensor<1>,
        q2: Tensor<1>,
        y: Tensor<1>,
        critic: &C,
        diagnose: bool,
    ) -> Result<Self, NonFinite> {
        let q_mean = scalar((q1.clone() + q2.clone()).mean().mul_scalar(0.5).inner());
        let mut diag = Diagnostics::default();
        if diagnose {
            let (a, b) = (q1.clone().inner(), q2.clone().inner());
            let mean_abs = |d: Tensor<1>| scalar(d.abs().mean());
            diag.twin_gap = Some(mean_abs(a.clone() - b.clone()));
            diag.target_mean = Some(scalar(y.clone().mean()));
            diag.td_error = Some(0.5 * (mean_abs(a - y.clone()) + mean_abs(b - y.clone())));
        }
        let loss_q = critic_loss(q1, q2, y.autodiff());
        let loss = finite("critic loss", scalar(loss_q.clone().inner()))?;
        let grads = GradientsParams::from_grads(loss_q.backward(), critic);
        if diagnose {
            diag.critic_grad_norm = Some(grad_norm(critic, &grads));
        }
        Ok(CriticHalf {
            grads,
            loss,
            q_mean,
            diag,
        })
    }
}

impl ActorHalf {
    /// From the policy loss `loss_pi` (autodiff, through constant critics): its value and the
    /// actor's gradients, with `H_phi` and the sparsity measured by the caller. `diag` is
    /// `Some` (the policy's diagnostics, measured by the caller) when diagnostics are asked
    /// for; `H_phi` and the gradient norm are added to it.
    pub(crate) fn new<A: Module>(
        loss_pi: Tensor<1>,
        actor: &A,
        h_phi: f64,
        sparsity: Option<f64>,
        diag: Option<Diagnostics>,
    ) -> Result<Self, NonFinite> {
        let loss = finite("actor loss", scalar(loss_pi.clone().inner()))?;
        let grads = GradientsParams::from_grads(loss_pi.backward(), actor);
        let diag = diag.map_or_else(Diagnostics::default, |d| Diagnostics {
            h_phi: Some(h_phi),
            actor_grad_norm: Some(grad_norm(actor, &grads)),
            ..d
        });
        Ok(ActorHalf {
            grads,
            loss,
            h_phi,
            sparsity,
            diag,
        })
    }
}

/// The [`crate::agent::Agent`] methods both learners answer from the state they share (save,
/// load, the update count, the finiteness check), for their `impl Agent` blocks.
macro_rules! agent_state_methods {
    () => {
        fn save(&self, dir: &std::path::Path) -> Result<(), crate::checkpoint::CheckpointError> {
            crate::rac::Rac::save(self, dir)
        }

        fn load(
            self: Box<Self>,
            dir: &std::path::Path,
        ) -> Result<Box<dyn crate::agent::Agent>, crate::checkpoint::CheckpointError> {
            Ok(self.load_boxed(dir)?)
        }

        fn updates(&self) -> u64 {
            self.updates.done
        }

        fn set_updates(&mut self, done: u64) {
            self.updates.done = done;
        }

        fn params_finite(&self) -> bool {
            crate::rac::Rac::params_finite(self)
        }

        fn request_diagnostics(&mut self) {
            self.diagnose = true;
        }
    };
}
pub(crate) use agent_state_methods;

/// One Adam step of the critics on `L_Q`'s gradients, then, when `tau` is given, the Polyak
/// update of the target critics.
fn critic_step<C: Module>(
    critic: &mut C,
    target: &mut C,
    opt: &mut FusedAdam,
    grads: GradientsParams,
    lr: f64,
    tau: Option<f64>,
) {
    *critic = opt.step(lr, critic.clone(), grads);
    if let Some(tau) = tau {
        *target = polyak_update(target.clone(), critic, tau);
    }
}

/// One Adam step of the actor on `J_pi`'s gradients.
fn actor_step<A: Module>(actor: &mut A, opt: &mut FusedAdam, grads: GradientsParams, lr: f64) {
    *actor = opt.step(lr, actor.clone(), grads);
}

impl<A: Module + Sync, C: Module + Sync> Rac<A, C> {
    /// A learner from freshly built networks (the target critics start as a copy).
    pub(crate) fn assemble(
        actor: A,
        critic: C,
        reg: SharedRegularizer,
        lambda: LambdaSetting,
        config: RacConfig,
        device: &Device,
    ) -> Self {
        let adam = AdamConstants::new(config.adam_eps);
        Rac {
            actor_opt: FusedAdam::new(&actor, adam),
            critic_opt: FusedAdam::new(&critic, adam),
            critic_target: critic.valid(),
            actor,
            critic,
            reg,
            temperature: Temperature::new(lambda, device),
            config,
            updates: UpdateCounter::default(),
            diagnose: false,
        }
    }

    /// One update from the two halves, in the configured [`UpdateOrder`] (see the module doc):
    /// `critic_half(critic, target, actor)` gives `L_Q`'s gradients, `actor_half(actor, critic)`
    /// `J_pi`'s.
    pub(crate) fn update_with<FC, FA>(
        &mut self,
        critic_half: FC,
        actor_half: FA,
    ) -> Result<UpdateMetrics, NonFinite>
    where
        FC: FnOnce(&C, &C, &A) -> Result<CriticHalf, NonFinite> + Send,
        FA: FnOnce(&A, &C) -> Result<ActorHalf, NonFinite> + Send,
    {
        let lambda = self.temperature.value();
        let lr = self.config.lr;
        self.diagnose = false;
        // Polyak theta_bar <- tau theta + (1 - tau) theta_bar, every target_update_interval.
        let polyak = |due: bool| due.then_some(self.config.tau);
        let (c, a, d) = match self.config.update_order {
            UpdateOrder::SideBySide => {
                let (critic, critic_target, actor) =
                    (&self.critic, &self.critic_target, &self.actor);
                let (c, a) = side_by_side(
                    || critic_half(critic, critic_target, actor),
                    || actor_half(actor, critic),
                );
                let (c, a) = (c?, a?);
                let tau = polyak(self.updates.tick(self.config.target_update_interval));
                let Rac {
                    actor,
                    critic,
                    critic_target,
                    actor_opt,
                    critic_opt,
                    ..
                } = self;
                let (critic_grads, actor_grads) = (c.grads, a.grads);
                side_by_side(
                    || critic_step(critic, critic_target, critic_opt, critic_grads, lr, tau),
                    || actor_step(actor, actor_opt, actor_grads, lr),
                );
                let diag = c.diag.merge(a.diag);
                ((c.loss, c.q_mean), (a.loss, a.h_phi, a.sparsity), diag)
            }
            UpdateOrder::CriticFirst => {
                let c = critic_half(&self.critic, &self.critic_target, &self.actor)?;
                let tau = polyak(self.updates.tick(self.config.target_update_interval));
                let Rac {
                    critic,
                    critic_target,
                    critic_opt,
                    ..
                } = self;
                critic_step(critic, critic_target, critic_opt, c.grads, lr, tau);
                let a = actor_half(&self.actor, &self.critic)?;
                actor_step(&mut self.actor, &mut self.actor_opt, a.grads, lr);
                let diag = c.diag.merge(a.diag);
                ((c.loss, c.q_mean), (a.loss, a.h_phi, a.sparsity), diag)
            }
        };
        let ((critic_loss, q_mean), (actor_loss, h_phi, sparsity), diagnostics) = (c, a, d);
        // The lambda step on J(lambda) = lambda (H_phi - target) (crate::temperature).
        self.temperature.update(h_phi, lr);
        Ok(UpdateMetrics {
            critic_loss,
            actor_loss,
            q_mean,
            lambda,
            sparsity,
            diagnostics,
        })
    }

    /// [`Self::load`] of a boxed learner (what [`crate::agent::Agent::load`] does).
    pub(crate) fn load_boxed(
        self: Box<Self>,
        dir: &std::path::Path,
    ) -> Result<Box<Self>, crate::checkpoint::CheckpointError> {
        Ok(Box::new((*self).load(dir)?))
    }

    /// True if the actor, the critics and the target critics hold only finite parameters.
    pub fn params_finite(&self) -> bool {
        use crate::finite_params::all_finite;
        all_finite(&self.actor) && all_finite(&self.critic) && all_finite(&self.critic_target)
    }

    /// Writes networks, target critics, optimizer states and the temperature into `dir`.
    pub fn save(&self, dir: &std::path::Path) -> Result<(), crate::checkpoint::CheckpointError> {
        use crate::checkpoint::save_module;
        save_module(&self.actor, dir, "actor")?;
        save_module(&self.critic, dir, "critic")?;
        save_module(&self.critic_target, dir, "critic_target")?;
        self.actor_opt.save(dir, "actor_opt")?;
        self.critic_opt.save(dir, "critic_opt")?;
        self.temperature.save(dir)
    }

    /// Loads what [`Self::save`] wrote (the learner must have the same architecture).
    pub fn load(
        mut self,
        dir: &std::path::Path,
    ) -> Result<Self, crate::checkpoint::CheckpointError> {
        use crate::checkpoint::load_module;
        self.actor = load_module(self.actor, dir, "actor")?;
        self.critic = load_module(self.critic, dir, "critic")?;
        self.critic_target = load_module(self.critic_target, dir, "critic_target")?;
        self.actor_opt.load(dir, "actor_opt")?;
        self.critic_opt.load(dir, "critic_opt")?;
        self.temperature = self.temperature.load(dir)?;
        Ok(self)
    }
}
