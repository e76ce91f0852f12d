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

use crate::adam::AdamConstants;
use crate::config::{Placement, RacConfig, UpdateOrder};
use crate::diagnostics::{grad_norm, Diagnostics};
use crate::guard::{non_finite, Check, Guard};
use crate::losses::{critic_loss, Lambda};
use crate::optimizer::Optimizer;
use crate::polyak::polyak_update;
use crate::temperature::{LambdaSetting, Temperature};
use crate::threads::side_by_side;
pub use crate::update::NonFinite;
use crate::update::{finite, scalar, values, UpdateCounter, UpdateMetrics};
use burn::module::Module;
use burn::optim::GradientsParams;
use burn::tensor::{Device, Tensor};
use rac_core::SharedRegularizer;

/// `grads`, leaving empty gradients in their place (the half's other fields are still read).
fn take(grads: &mut GradientsParams) -> GradientsParams {
    std::mem::replace(grads, GradientsParams::new())
}

/// A RAC learner: actor `A`, twin critics `C` and their target copy.
pub struct Rac<A, C> {
    /// The policy network `pi`.
    pub actor: A,
    /// The twin critics `Q_1`, `Q_2`.
    pub critic: C,
    /// The target critics (Polyak averages of `critic`).
    pub critic_target: C,
    pub(crate) actor_opt: Optimizer,
    pub(crate) critic_opt: Optimizer,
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
    /// With [`Placement::Device`]: the periodic divergence check and the state that passed it.
    guard: Option<Guard<Snapshot<A, C>>>,
}

/// Everything an update changes: what the device guard keeps and puts back.
#[derive(Clone)]
struct Snapshot<A, C> {
    actor: A,
    critic: C,
    critic_target: C,
    actor_opt: Optimizer,
    critic_opt: Optimizer,
    temperature: Temperature,
    updates: UpdateCounter,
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
    /// From the twin heads `q1`, `q2` (`[batch]`, autodiff) and the target `y` (a constant):
    /// `L_Q` ([`crate::losses::critic_loss`]), the mean Q and the critics' gradients; with
    /// `diagnose`, also the twin gap, the mean target, the TD error and the gradient norm.
    pub(crate) fn new<C: Module>(
        q1: Tensor<1>,
        q2: Tensor<1>,
        y: Tensor<1>,
        critic: &C,
        diagnose: bool,
    ) -> Self {
        let q_mean = (q1.clone() + q2.clone()).mean().mul_scalar(0.5).inner();
        let mut diag = Diagnostics::default();
        if diagnose {
            let (a, b) = (q1.clone().inner(), q2.clone().inner());
            let mean_abs = |d: Tensor<1>| scalar(d.abs().mean());
            diag.twin_gap = Some(mean_abs(a.clone() - b.clone()));
            diag.target_mean = Some(scalar(y.clone().mean()));
            diag.td_error = Some(0.5 * (mean_abs(a - y.clone()) + mean_abs(b - y.clone())));
        }
        let loss_q = critic_loss(q1, q2, y.autodiff());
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
struct Numbers {
    critic_loss: f64,
    q_mean: f64,
    actor_loss: f64,
    h_phi: f64,
    sparsity: Option<f64>,
    lambda: f64,
}

impl Numbers {
    /// `L_Q`, the mean Q, `J_pi`, `H_phi`, the sparsity and lambda (from the tensor when it is
    /// one), in one read of their concatenation.
    fn read(c: &CriticHalf, a: &ActorHalf, lambda: &Lambda) -> Self {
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
    fn check(&self) -> Result<(), NonFinite> {
        finite("critic loss", self.critic_loss)?;
        finite("actor loss", self.actor_loss)?;
        Ok(())
    }

    /// The metrics of an update that measured these numbers.
    fn metrics(&self, diagnostics: Diagnostics) -> UpdateMetrics {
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
            Ok(Box::new(crate::rac::Rac::load(*self, dir)?))
        }

        fn updates(&self) -> u64 {
            self.updates.done
        }

        fn set_updates(&mut self, done: u64) {
            self.updates.done = done;
            self.reset_guard();
        }

        fn sync(&mut self) -> Result<(), crate::update::NonFinite> {
            crate::rac::Rac::sync(self)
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
    opt: &mut Optimizer,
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
fn actor_step<A: Module>(actor: &mut A, opt: &mut Optimizer, grads: GradientsParams, lr: f64) {
    *actor = opt.step(lr, actor.clone(), grads);
}

/// Both steps of an update side by side: the critics' ([`critic_step`], with Polyak when `tau`
/// is given) on one thread and the actor's ([`actor_step`]) on the other.
pub(crate) fn steps_side_by_side<A: Module, C: Module>(
    (actor, actor_opt, actor_grads): (&mut A, &mut Optimizer, GradientsParams),
    (critic, target, critic_opt, critic_grads): (&mut C, &mut C, &mut Optimizer, GradientsParams),
    lr: f64,
    tau: Option<f64>,
) {
    side_by_side(
        || critic_step(critic, target, critic_opt, critic_grads, lr, tau),
        || actor_step(actor, actor_opt, actor_grads, lr),
    );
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
        let place = config.optimizer;
        let mut rac = Rac {
            actor_opt: Optimizer::new(&actor, adam, place, device),
            critic_opt: Optimizer::new(&critic, adam, place, device),
            critic_target: critic.valid(),
            actor,
            critic,
            reg,
            temperature: Temperature::with_placement(lambda, device, place),
            config,
            updates: UpdateCounter::default(),
            diagnose: false,
            guard: None,
        };
        rac.reset_guard();
        rac
    }

    fn snapshot(&self) -> Snapshot<A, C> {
        Snapshot {
            actor: self.actor.clone(),
            critic: self.critic.clone(),
            critic_target: self.critic_target.clone(),
            actor_opt: self.actor_opt.clone(),
            critic_opt: self.critic_opt.clone(),
            temperature: self.temperature.clone(),
            updates: self.updates,
        }
    }

    fn restore(&mut self, s: Snapshot<A, C>) {
        self.actor = s.actor;
        self.critic = s.critic;
        self.critic_target = s.critic_target;
        self.actor_opt = s.actor_opt;
        self.critic_opt = s.critic_opt;
        self.temperature = s.temperature;
        self.updates = s.updates;
    }

    /// With [`Placement::Device`]: a fresh guard whose last good state is the present one
    /// (after building, loading or setting the update count).
    pub(crate) fn reset_guard(&mut self) {
        self.guard = match self.config.optimizer {
            Placement::Host => None,
            Placement::Device => Some(Guard::new(self.config.sync_every, self.snapshot())),
        };
    }

    /// The device guard's check now ([`crate::guard`]): reads the flags of the updates since
    /// the last check; on a failure puts the learner back to the last good state and names the
    /// loss. A no-op on the host path, which checks every update.
    pub fn sync(&mut self) -> Result<(), NonFinite> {
        let Some(mut guard) = self.guard.take() else {
            return Ok(());
        };
        let check = guard.check(|| self.snapshot());
        self.guard = Some(guard);
        match check {
            Check::Good => Ok(()),
            Check::Failed {
                last_good,
                undone,
                counts,
            } => {
                self.restore(last_good);
                let what = if counts.first().is_some_and(|&c| c != 0.0) {
                    "the critic loss of an update since the last check"
                } else {
                    "the actor loss of an update since the last check"
                };
                Err(NonFinite {
                    what,
                    value: f64::NAN,
                    undone,
                })
            }
        }
    }

    /// One update from the two halves, in the configured [`UpdateOrder`] (see the module doc):
    /// `critic_half(critic, target, actor)` gives `L_Q`'s gradients, `actor_half(actor, critic)`
    /// `J_pi`'s. `lambda` is the one the halves used.
    ///
    /// On the host path ([`Placement::Host`]) the losses are read back and checked before any
    /// step. On the device path nothing is read back unless the update was asked to measure
    /// ([`crate::agent::Agent::request_diagnostics`]), which also runs the guard's check, as
    /// does every `sync_every`-th update ([`Self::sync`]).
    pub(crate) fn update_with<FC, FA>(
        &mut self,
        lambda: &Lambda,
        critic_half: FC,
        actor_half: FA,
    ) -> Result<UpdateMetrics, NonFinite>
    where
        FC: FnOnce(&C, &C, &A) -> CriticHalf + Send,
        FA: FnOnce(&A, &C) -> ActorHalf + Send,
    {
        let lr = self.config.lr;
        let host = self.guard.is_none();
        let diagnose = std::mem::take(&mut self.diagnose);
        // Polyak theta_bar <- tau theta + (1 - tau) theta_bar, every target_update_interval.
        let (tau, interval) = (self.config.tau, self.config.target_update_interval);
        let (c, a, read) = match self.config.update_order {
            UpdateOrder::SideBySide => {
                let (critic, critic_target, actor) =
                    (&self.critic, &self.critic_target, &self.actor);
                let (mut c, mut a) = side_by_side(
                    || critic_half(critic, critic_target, actor),
                    || actor_half(actor, critic),
                );
                // The host path reads and checks both losses before any step.
                let read = host.then(|| Numbers::read(&c, &a, lambda));
                if let Some(n) = &read {
                    n.check()?;
                }
                let tau = self.updates.tick(interval).then_some(tau);
                let (critic_grads, actor_grads) = (take(&mut c.grads), take(&mut a.grads));
                steps_side_by_side(
                    (&mut self.actor, &mut self.actor_opt, actor_grads),
                    (
                        &mut self.critic,
                        &mut self.critic_target,
                        &mut self.critic_opt,
                        critic_grads,
                    ),
                    lr,
                    tau,
                );
                (c, a, read)
            }
            UpdateOrder::CriticFirst => {
                let mut c = critic_half(&self.critic, &self.critic_target, &self.actor);
                if host {
                    finite("critic loss", scalar(c.loss.clone()))?;
                }
                let tau = self.updates.tick(interval).then_some(tau);
                let grads = take(&mut c.grads);
                let (critic, target) = (&mut self.critic, &mut self.critic_target);
                critic_step(critic, target, &mut self.critic_opt, grads, lr, tau);
                let mut a = actor_half(&self.actor, &self.critic);
                let read = host.then(|| Numbers::read(&c, &a, lambda));
                if let Some(n) = &read {
                    n.check()?;
                }
                let grads = take(&mut a.grads);
                actor_step(&mut self.actor, &mut self.actor_opt, grads, lr);
                (c, a, read)
            }
        };
        let diagnostics = c.diag.merge(a.diag);
        // The lambda step on J(lambda) = lambda (H_phi - target) (crate::temperature).
        let read = match (read, self.guard.as_mut()) {
            (Some(n), _) => {
                self.temperature.update_tensor(a.h_phi.clone(), lr);
                Some(n)
            }
            (None, Some(guard)) => {
                // The device path: this update's flags, then its lambda step, nothing read.
                guard.record(Tensor::cat(
                    vec![non_finite(c.loss.clone()), non_finite(a.loss.clone())],
                    0,
                ));
                self.temperature.update_tensor(a.h_phi.clone(), lr);
                let read = diagnose.then(|| Numbers::read(&c, &a, lambda));
                if diagnose || self.guard.as_ref().is_some_and(Guard::due) {
                    self.sync()?;
                }
                read
            }
            (None, None) => unreachable!("the host path always reads its numbers"),
        };
        Ok(match read {
            Some(n) => n.metrics(diagnostics.merge(Diagnostics {
                h_phi: diagnose.then_some(n.h_phi),
                ..Diagnostics::default()
            })),
            None => UpdateMetrics::unmeasured(),
        })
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
        // The loaded state is the device guard's last good one (it was checked before saving).
        self.reset_guard();
        Ok(self)
    }
}
